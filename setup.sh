#!/usr/bin/env bash
# Sets up warp-hand in ./.venv on a fresh machine.
#   ./setup.sh        the package with the viewer extras (main job)
#   ./setup.sh dev    the package with the test extras (pytest, mujoco, ruff)
# Where the CPU build torch==2.13.0 is available to pip it is installed first, so that no
# multi-GB CUDA build of torch is pulled in as a dependency.
set -euo pipefail
cd "$(dirname "$0")"
extras=${1:-viz}
case "$extras" in viz|dev) ;; *) echo "usage: ./setup.sh [viz|dev]" >&2; exit 2 ;; esac
python3 -m venv .venv
pip=(.venv/bin/python -m pip -q --disable-pip-version-check)
if ! .venv/bin/python -c "import torch" 2>/dev/null; then
  "${pip[@]}" install torch==2.13.0 2>/dev/null || echo "setup: torch==2.13.0 (CPU build) not available; pip resolves torch itself"
fi
"${pip[@]}" install -e ".[$extras]"
.venv/bin/python -c "import warp_hand, warp; print('setup: warp-hand', warp_hand.__version__, 'with warp', warp.__version__)"
