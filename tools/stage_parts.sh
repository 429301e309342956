#!/usr/bin/env bash
# Re-split the staging of ../shared/device/stage.sh (Warp's archive in halves or thirds, and wheels) into parts small
# enough that each GPU call carries the tree and one part under the device's 64 MiB. Session 46: the tree grew to
# 37 MB (its soft brain's four banks), and a third of Warp (34 MB) with it was refused. Run here after stage.sh (and
# after downloading any extra wheels, e.g. tensorboard's, into .devpkgs/):
#
#   bash tools/stage_parts.sh [CAP_MB]     # CAP_MB: the largest part, default 22 (MB, 10^6 bytes; may be a decimal)
#
# It writes .devpkgs/p1 ... .devpkgs/pK (Warp's archive in K pieces of at most CAP_MB each) and .devpkgs/w (every
# wheel and install.sh), and prints the calls. Then, each at once after the last (the machine goes back 30 s after a
# call):
#   1..K. carry [".devpkgs/pI"]: mkdir -p /tmp/devpkgs && cp .devpkgs/pI/* /tmp/devpkgs/
#   K+1.  carry [".devpkgs/w"]:  bash .devpkgs/w/install.sh && export PYTHONPATH=/tmp/site && ...
#         (tools/device_env.sh's device_install runs it, so a tools/device_s15.sh call carries .devpkgs/w)
# A call's carry (the tree's files, `git ls-files -co --exclude-standard`, and the part) must stay below about
# 64.8 MB: session 45 saw 64.8 MB go and 66.8 MB refused.
set -euo pipefail
cap_mb=${1:-22}
cap=$(awk -v m="$cap_mb" 'BEGIN { c = int(m * 1000000); if (c < 1) exit 1; print c }') \
  || { echo "stage_parts: CAP_MB must be a positive number of MB, not '$cap_mb'" >&2; exit 2; }
top=$(git rev-parse --show-toplevel)
d="$top/.devpkgs"
[ -d "$d" ] || { echo "stage_parts: $d is missing: run ../shared/device/stage.sh first" >&2; exit 2; }
mapfile -t pieces < <(find "$d" -name 'warp.part*' -printf '%f %p\n' | sort | cut -d' ' -f2-)
[ ${#pieces[@]} -gt 0 ] || { echo "stage_parts: no warp.part* under $d: run ../shared/device/stage.sh first" >&2; exit 2; }
tmp=$(mktemp -d "$d/.tmp.XXXX")
trap 'rm -rf "$tmp"' EXIT
cat "${pieces[@]}" > "$tmp/warp.tar.xz"
xz -t "$tmp/warp.tar.xz"  # the joined pieces must be one whole archive before anything is replaced
mkdir "$tmp/w"
find "$d" -path "$tmp" -prune -o -name '*.whl' -exec mv {} "$tmp/w/" \;
size=$(stat -c %s "$tmp/warp.tar.xz")
k=$(( (size + cap - 1) / cap ))
split -n "$k" -d "$tmp/warp.tar.xz" "$tmp/warp.part"
rm "$tmp/warp.tar.xz"
find "$d" -mindepth 1 -maxdepth 1 ! -path "$tmp" -exec rm -rf {} +
for i in $(seq 1 "$k"); do
  mkdir "$d/p$i"
  mv "$tmp/warp.part$(printf %02d $((i - 1)))" "$d/p$i/"
done
mv "$tmp/w" "$d/w"
cat > "$d/w/install.sh" <<EOF
#!/usr/bin/env bash
# Runs on the GPU machine: joins the $k pieces of Warp (tools/stage_parts.sh), which calls 1-$k copied to /tmp/devpkgs,
# and installs Warp and the wheels beside this script into /tmp/site (WARP_HAND_DEVPKGS and WARP_HAND_SITE name other
# folders, as tests/test_stage_parts.py does).
set -euo pipefail
here=\$(cd "\$(dirname "\$0")" && pwd)
devpkgs=\${WARP_HAND_DEVPKGS:-/tmp/devpkgs}
site=\${WARP_HAND_SITE:-/tmp/site}
k=$k
parts=()  # exactly the k pieces, in order (not a glob: a warm machine may hold an older staging's pieces)
for i in \$(seq 0 \$((k - 1))); do
  p=\$devpkgs/warp.part\$(printf %02d \$i)
  if [ ! -s "\$p" ]; then
    echo "stage: \$p is not on this machine: it is fresh; upload .devpkgs/p1 ... p\$k to \$devpkgs/ again, then run this at once" >&2
    exit 3
  fi
  parts+=("\$p")
done
mkdir -p "\$site"
if command -v xz >/dev/null; then
  cat "\${parts[@]}" | xz -dc | tar -C "\$site" -xf -
else
  cat "\${parts[@]}" | python3 -c "import sys, lzma, tarfile; tarfile.open(fileobj=lzma.open(sys.stdin.buffer), mode='r|').extractall(sys.argv[1])" "\$site"
fi
if compgen -G "\$here/*.whl" > /dev/null; then
  python3 -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --upgrade --target "\$site" "\$here"/*.whl
fi
PYTHONPATH=\$site python3 -c "import sys, warp; warp.init(); print('stage: warp', warp.__version__, 'ready in', sys.argv[1])" "\$site"
EOF
chmod +x "$d/w/install.sh"
tree_b=$(cd "$top" && git ls-files -co --exclude-standard -z | xargs -0 stat -c %s 2>/dev/null | awk '{s += $1} END {print s}')
du -sb "$d"/p* "$d/w"
echo "the tree's files: $tree_b bytes; each call carries them and one part"
for i in $(seq 1 "$k"); do echo "call $i: carry [\".devpkgs/p$i\"]: mkdir -p /tmp/devpkgs && cp .devpkgs/p$i/* /tmp/devpkgs/"; done
echo "call $((k + 1)): carry [\".devpkgs/w\"]: bash .devpkgs/w/install.sh && export PYTHONPATH=/tmp/site && ..."
