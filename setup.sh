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
# offscreen rendering (pyvista/VTK through EGL) needs Mesa's EGL and DRI drivers from Debian
missing=()
for pkg in libegl1 libgl1 libgl1-mesa-dri; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "setup: installing ${missing[*]} for offscreen rendering"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
  else
    echo "setup: ${missing[*]} missing (needed for offscreen rendering); install them with apt-get as root"
  fi
fi
python3 -m venv .venv
pip=(.venv/bin/python -m pip -q --disable-pip-version-check)
if ! .venv/bin/python -c "import torch" 2>/dev/null; then
  "${pip[@]}" install torch==2.13.0 2>/dev/null || echo "setup: torch==2.13.0 (CPU build) not available; pip resolves torch itself"
fi
"${pip[@]}" install -e ".[$extras]"
.venv/bin/python -c "import warp_hand, warp; print('setup: warp-hand', warp_hand.__version__, 'with warp', warp.__version__)"
