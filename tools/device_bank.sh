#!/usr/bin/env bash
# Session 14's GPU call after staging call 1: soft proactive brains trained on the pipeline's recorded hand-overs,
# side by side for MINUTES (ARMS="name:config:init|none ..."; default: train/configs/proactive_bank_lr1e4.json against
# the parametric pipeline throws, proactive_pipeline_lr1e4.json, both at learning rate 1e-4 from the shipped soft
# brain, runs/s14/init_shipped_soft.pt made by tools/checkpoint_from_policy.py: at Table 6.1's 5e-4 the CPU runs from
# it fell within 30 iterations); then each on the held-out bank, every hand-over once,
# and in the whole pipeline (1024 throws, shipped reactive brain, 24 cm heuristic); the CUDA tests first (kernels
# changed since session 7 without a GPU) and issue 9's proactive long run last.
#   carry [".devpkgs/b", "runs/s14/init_shipped_soft.pt"]; command: bash tools/device_bank.sh MINUTES
# Everything comes back in $OUT/all.tgz, rewritten after every stage (a call cut off still returns its results).
set -uo pipefail
FINAL=${OUT:-/tmp/out}; minutes=${1:-4}
export OUT=/tmp/res; mkdir -p $OUT
pack() { tar czf "$FINAL/all.part" -C "$OUT" . && mv "$FINAL/all.part" "$FINAL/all.tgz"; }
source tools/device_env.sh
device_setup; pack
ARMS=${ARMS:-"bank:train/configs/proactive_bank_lr1e4.json:runs/s14/init_shipped_soft.pt ctrl:train/configs/proactive_pipeline_lr1e4.json:runs/s14/init_shipped_soft.pt"}
for arm in $ARMS; do
  IFS=: read -r name cfg init <<< "$arm"
  if [ "$init" = none ]; then start=(); else start=(--init "$init"); fi
  RUN=$name bash tools/device_train.sh "$minutes" proactive --hand soft --num-envs 4096 --seed 0 --config "$cfg" \
    --max-iterations 100000 --curriculum 0,0,0 "${start[@]}" > "$OUT/dt_$name.txt" 2>&1 &
done
wait; pack
held_out='{"handover_bank": "assets/handover/pipeline_shipped_s5.npz", "handover_bank_order": "in_order"}'
for name in $(for arm in $ARMS; do echo "${arm%%:*}"; done); do
  python -m warp_hand.train.evaluate proactive /tmp/runs/$name/policy.pt --device cuda --episodes 510 --num-envs 510 \
    --hand soft --env "$held_out" > "$OUT/eval_bank_$name.json" 2> "$OUT/eval_bank_$name.err"
  echo "held-out bank $name: $(python -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['success'], d['bank'])" "$OUT/eval_bank_$name.json")"
  pipeline_handover $name soft; pack
done
mkdir -p "$OUT/policies"; for name in $(for arm in $ARMS; do echo "${arm%%:*}"; done); do
  cp /tmp/runs/$name/policy.pt "$OUT/policies/$name.pt"; cp /tmp/runs/$name/policy.json "$OUT/policies/$name.json"; done; pack
timeout 60 python -c "import sys; from warp_hand.cli import main; sys.exit(main())" longrun --device cuda \
  --envs proactive --num-envs 4096 --json "$OUT/longrun_proactive.json" --no-progress > "$OUT/longrun_proactive.txt" 2>&1
tail -n 3 "$OUT/longrun_proactive.txt"; pack
