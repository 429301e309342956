#!/usr/bin/env bash
# Re-split the Warp staging of ../shared/device/stage.sh from two halves into three thirds, so that each GPU call
# carries about 35 MB of it instead of 52 MB and the checkout beside it may be up to about 31 MB (64 MiB in all;
# with halves the checkout must stay below about 14.9 MB). Run here after stage.sh (and after moving wheels):
#
#   bash tools/stage_thirds.sh
#
# Then three calls, each at once after the last (the machine goes back 30 s after a call):
#   1. carry [".devpkgs/a"]: mkdir -p /tmp/devpkgs && cp .devpkgs/a/* /tmp/devpkgs/
#   2. carry [".devpkgs/c"]: cp .devpkgs/c/* /tmp/devpkgs/
#   3. carry [".devpkgs/b"]: bash .devpkgs/b/install.sh && export PYTHONPATH=/tmp/site && ...
# Wheels stay where they were (a/ is copied to /tmp/devpkgs, b/wheels are installed by install.sh).
set -euo pipefail
top=$(git rev-parse --show-toplevel)
d="$top/.devpkgs"
if [ -s "$d/c/warp.part01" ] && [ -s "$d/b/warp.part02" ]; then
  echo "already in thirds: $d/a, $d/c, $d/b"; exit 0
fi
for f in "$d/a/warp.part00" "$d/b/warp.part01"; do
  [ -s "$f" ] || { echo "stage_thirds: $f is missing: run ../shared/device/stage.sh first" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat "$d/a/warp.part00" "$d/b/warp.part01" > "$tmp/warp.tar.xz"
xz -t "$tmp/warp.tar.xz"  # the joined halves must be one whole archive before anything is replaced
split -n 3 -d "$tmp/warp.tar.xz" "$tmp/warp.part"
mkdir -p "$d/c"
mv "$tmp/warp.part00" "$d/a/warp.part00"
mv "$tmp/warp.part01" "$d/c/warp.part01"
mv "$tmp/warp.part02" "$d/b/warp.part02"
rm -f "$d/b/warp.part01"
cat > "$d/b/install.sh" <<'EOF'
#!/usr/bin/env bash
# Runs on the GPU machine: joins the three thirds of Warp (tools/stage_thirds.sh) and installs everything into
# /tmp/site. The first two thirds must already be in /tmp/devpkgs (calls 1 and 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
for p in warp.part00 warp.part01; do
  if [ ! -s /tmp/devpkgs/$p ]; then
    echo "stage: /tmp/devpkgs/$p is not on this machine: it is fresh; upload .devpkgs/a, then .devpkgs/c, to /tmp/devpkgs/ again, then run this at once" >&2
    exit 3
  fi
done
mkdir -p /tmp/site
if command -v xz >/dev/null; then
  cat /tmp/devpkgs/warp.part00 /tmp/devpkgs/warp.part01 "$here/warp.part02" | xz -dc | tar -C /tmp/site -xf -
else
  cat /tmp/devpkgs/warp.part00 /tmp/devpkgs/warp.part01 "$here/warp.part02" | python3 -c "import sys, lzma, tarfile; tarfile.open(fileobj=lzma.open(sys.stdin.buffer), mode='r|').extractall('/tmp/site')"
fi
if compgen -G "$here/wheels/*.whl" > /dev/null; then
  python3 -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --upgrade --target /tmp/site "$here"/wheels/*.whl
fi
PYTHONPATH=/tmp/site python3 -c "import warp; warp.init(); print('stage: warp', warp.__version__, 'ready in /tmp/site')"
EOF
chmod +x "$d/b/install.sh"
du -sb "$d/a" "$d/c" "$d/b"
echo "staged in thirds: upload .devpkgs/a, then .devpkgs/c (both copied to /tmp/devpkgs/), then .devpkgs/b (install.sh)"
