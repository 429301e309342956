#!/usr/bin/env bash
# Move reports/ out of the checkout for the GPU calls, and back after them. A call carries the tree's files (`git
# ls-files -co --exclude-standard`, those on disk) and its carry under the device's 64 MiB; session 52 found the tree at
# 56 MB (reports/ 29 MB of it), so no staging part (14 MB) went with it. The device scripts need only the checkpoints
# that tools/device_s15.sh and tools/device_env.sh name (their defaults' --init files), and those stay; KEEP="path ..."
# keeps more (e.g. a checkpoint an ARMS= init names).
#
#   bash tools/device_slim.sh out  [HOLD]   # reports/'s other files go to HOLD (default ../device_hold)
#   bash tools/device_slim.sh back [HOLD]   # and come back (before any commit: git sees them deleted meanwhile)
#
# `out` refuses a HOLD that already holds files (an earlier `out` not brought back); `back` refuses to overwrite.
set -euo pipefail
cmd=${1:-}
top=$(git rev-parse --show-toplevel)
hold=$(realpath -m "${2:-$top/../device_hold}")
cd "$top"
case $cmd in
  out)
    if [ -d "$hold" ] && [ -n "$(find "$hold" -type f -print -quit)" ]; then
      echo "device_slim: $hold already holds files: run 'bash tools/device_slim.sh back' first" >&2; exit 2
    fi
    declare -A keep=()
    for f in $(cat tools/device_s15.sh tools/device_env.sh | grep -o 'reports/[A-Za-z0-9_./-]*\.pt' | sort -u) ${KEEP:-}; do
      keep[$f]=1
    done
    moved=0 bytes=0
    while IFS= read -r -d '' f; do
      [ -f "$f" ] || continue
      [ -n "${keep[$f]:-}" ] && continue
      mkdir -p "$hold/$(dirname "$f")"
      bytes=$((bytes + $(stat -c %s "$f"))); mv "$f" "$hold/$f"; moved=$((moved + 1))
    done < <(git ls-files -z -co --exclude-standard reports)
    find reports -depth -type d -empty -delete 2>/dev/null || true
    left=$(git ls-files -z -co --exclude-standard | xargs -0 stat -c %s 2>/dev/null | awk '{s += $1} END {print s + 0}' || true)
    echo "device_slim: moved $moved files ($((bytes / 1000000)) MB) to $hold; the tree sends $((left / 1000000)) MB"
    echo "device_slim: bring them back with 'bash tools/device_slim.sh back' before committing" ;;
  back)
    [ -d "$hold" ] || { echo "device_slim: nothing held in $hold" >&2; exit 2; }
    clash=$(cd "$hold" && find . -type f | sed 's|^\./||' | while read -r f; do if [ -e "$top/$f" ]; then echo "$f"; fi; done)
    [ -z "$clash" ] || { echo "device_slim: these are in the checkout and in $hold, nothing moved:" >&2; echo "$clash" >&2; exit 2; }
    n=$(find "$hold" -type f | wc -l)
    (cd "$hold" && find . -type f -print0 | while IFS= read -r -d '' f; do
       mkdir -p "$top/$(dirname "$f")"; mv "$f" "$top/$f"; done)
    find "$hold" -depth -type d -empty -delete
    echo "device_slim: brought $n files back from $hold" ;;
  *)
    echo "usage: bash tools/device_slim.sh out|back [HOLD]" >&2; exit 2 ;;
esac
