#!/usr/bin/env bash
# Issue 8's open question (BENCHMARKS.md, session 6): `warp-hand train` ran at 1.7 s per iteration at 4096 soft
# envs where tools/profile_rollout.py's loop, with untrained networks, took 1.1 s. First the CUDA tests, then
# issue 9's proactive long run with its energy; then at 8192 envs the loop untrained and with a trained checkpoint's networks (--init),
# `warp-hand train` itself for 20 iterations from the same checkpoint, the trained loop again with the object's
# solve walking every soft point (WARP_HAND_SOFT_WALK=all, the code before session 7's touching-point bits), and
# the soft bench at 8192 envs both ways. $OUT/all.tgz is rewritten after every stage.
# After staging call 1: carry [".devpkgs/b", "runs/s6_soft_thesis"], command `bash tools/device_profile.sh`.
set -uo pipefail
FINAL=${OUT:-/tmp/out}
OUT=/tmp/res; mkdir -p $OUT
pack() { tar czf "$FINAL/all.part" -C "$OUT" . && mv "$FINAL/all.part" "$FINAL/all.tgz"; }  # after every stage:
# a call cut off at its time limit still returns what was done (few files come back, so one tarball)
INIT=${INIT:-runs/s6_soft_thesis/latest.pt}
CFG=train/configs/proactive_std01.json  # the thesis's throws, the checkpoint's training config
N=${N:-8192}
source tools/device_env.sh
device_install "$OUT/install.txt"
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$OUT/gpu.txt" 2>&1
python -c "import warp, torch; print(warp.__version__, torch.__version__)" >> "$OUT/gpu.txt" 2>&1
prof() {  # name, extra args
  local name=$1; shift
  timeout 100 python tools/profile_rollout.py --device cuda --num-envs $N --config $CFG "$@" \
    --json "$OUT/profile_${N}_$name.json" > "$OUT/profile_${N}_$name.txt" 2>&1
  echo "$name: $(head -1 "$OUT/profile_${N}_$name.txt")"; pack
}
# the CUDA tests first (CPU vs CUDA, graph vs eager): session 7 changed three soft kernels without a GPU
timeout 90 python -m pytest -q -p no:cacheprovider tests/test_cuda.py > "$OUT/test_cuda.txt" 2>&1; tail -n 1 "$OUT/test_cuda.txt"; pack
# issue 9: the proactive env's energy on the GPU (session 6's run had fewer steps than the sampling interval)
timeout 60 python -c "import sys; from warp_hand.cli import main; sys.exit(main())" longrun --device cuda \
  --envs proactive --num-envs 4096 --json "$OUT/longrun_proactive.json" --no-progress > "$OUT/longrun_proactive.txt" 2>&1
tail -n 3 "$OUT/longrun_proactive.txt"; pack
prof untrained
prof trained --init "$INIT"
timeout 150 python -c "import sys; from warp_hand.cli import main; sys.exit(main())" train proactive --device cuda \
  --hand soft --num-envs $N --max-iterations 20 --init "$INIT" --curriculum 0,0,0 --config $CFG \
  --out /tmp/runs/p$N --no-progress > "$OUT/train_$N.log" 2>&1
grep -E "Collection time|Learning time" "$OUT/train_$N.log" | tail -4; pack
WARP_HAND_SOFT_WALK=all prof trained_walkall --init "$INIT"
for mode in ${BENCH_MODES:-bits all}; do
  WARP_HAND_SOFT_WALK=$mode timeout 50 python -c "import sys; from warp_hand.cli import main; sys.exit(main())" \
    bench --device cuda --soft --envs $N --json "$OUT/bench_soft_${N}_$mode.json" > "$OUT/bench_soft_$mode.txt" 2>&1
  echo "bench $mode: $(grep -v '^Warp\|^ ' "$OUT/bench_soft_$mode.txt" | tail -2)"; pack
done
