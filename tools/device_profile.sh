#!/usr/bin/env bash
# Issue 8's open question (BENCHMARKS.md, session 6): `warp-hand train` ran at 1.7 s per iteration at 4096 soft
# envs where tools/profile_rollout.py's loop, with untrained networks, took 1.1 s. This runs the loop untrained
# and with a trained checkpoint's networks (--init) at 4096 and 8192 envs, then `warp-hand train` itself at 8192
# envs for 20 iterations from the same checkpoint, and issue 9's proactive long run with its energy; one tarball
# back.
# After staging call 1: carry [".devpkgs/b", "runs/s6_soft_thesis"], command `bash tools/device_profile.sh`.
set -uo pipefail
OUT=${OUT:-/tmp/out}
INIT=${INIT:-runs/s6_soft_thesis/latest.pt}
CFG=train/configs/proactive_std01.json  # the thesis's throws, the checkpoint's training config
source tools/device_env.sh
device_install "$OUT/install.txt"
for n in 4096 8192; do
  timeout 100 python tools/profile_rollout.py --device cuda --num-envs $n --config $CFG \
    --json "$OUT/profile_${n}_untrained.json" > "$OUT/profile_${n}_untrained.txt" 2>&1
  timeout 100 python tools/profile_rollout.py --device cuda --num-envs $n --config $CFG --init "$INIT" \
    --json "$OUT/profile_${n}_trained.json" > "$OUT/profile_${n}_trained.txt" 2>&1
done
timeout 200 python -c "import sys; from warp_hand.cli import main; sys.exit(main())" train proactive --device cuda \
  --hand soft --num-envs 8192 --max-iterations 20 --init "$INIT" --curriculum 0,0,0 --config $CFG \
  --out /tmp/runs/p8192 --no-progress > "$OUT/train_8192.log" 2>&1
grep -E "Collection time|Learning time" "$OUT/train_8192.log" | tail -4
# issue 9: the proactive env's energy on the GPU (session 6's run had fewer steps than the sampling interval)
timeout 60 python -c "import sys; from warp_hand.cli import main; sys.exit(main())" longrun --device cuda \
  --envs proactive --num-envs 4096 --json "$OUT/longrun_proactive.json" --no-progress > "$OUT/longrun_proactive.txt" 2>&1
tail -n 2 "$OUT"/profile_*.txt
cd "$OUT" && tar czf /tmp/all.tgz . && rm -rf "${OUT:?}"/* && mv /tmp/all.tgz "$OUT/"
