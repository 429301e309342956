#!/usr/bin/env bash
# Session 40: one training iteration (64 envs, CPU) from the shipped soft brain's full checkpoint, with a fresh Adam
# (--init, which since d279531 needs --fresh-optimizer for that) against its carried state (--resume), then each
# brain evaluated on its three training banks with the mean action. SEED: the training seed (0 and 1 were run).
# The runs of the session read the same checkpoint from the GPU run's folder, before it was committed here.
set -euo pipefail
C=train/configs/proactive_bank_path_cur_ent0.json
L=reports/gpu-2026-12-22-s40/checkpoints/proactive_soft_ent0_4096_613.pt
B='{"handover_bank": "assets/handover/pipeline_rs5_s22.npz:assets/handover/pipeline_path_s11.npz:assets/handover/pipeline_tips_s11.npz", "handover_wrist": "path"}'
for mode in init resume; do
  extra=(); [ $mode = init ] && extra=(--fresh-optimizer)
  ( OMP_NUM_THREADS=1 warp-hand train proactive --hand soft --num-envs 64 --max-iterations 1 --seed "${SEED:-0}" \
      --config $C --curriculum 0,0,0 --$mode $L "${extra[@]}" --out runs/adam_$mode --no-progress
    OMP_NUM_THREADS=1 python -m warp_hand.train.evaluate proactive runs/adam_$mode/policy.pt --episodes 509 \
      --num-envs 509 --hand soft --env "$B" > runs/adam_${mode}_trainbanks.json ) &
done; wait
