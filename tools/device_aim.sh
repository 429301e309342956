#!/usr/bin/env bash
# Issue 5's arrival-disc training (session 7): soft proactive arms on train/configs/proactive_pipeline_aim.json
# (the pipeline's throws spread over an 8 cm disc of arrival points), one from the shipped soft brain's GPU run,
# one from the soft brain trained on the thesis's throws, MINUTES each, side by side (tools/device_proactive_ab.sh);
# then each arm and the shipped brain in the whole pipeline (shipped reactive brain, 24 cm heuristic meta brain,
# 1024 throws, `python -m warp_hand.handover`).
# On a warm, installed machine: carry ["runs/proactive_soft_gpu", "runs/s6_soft_thesis"],
# command `[NAMES=aim] bash tools/device_aim.sh MINUTES`.
set -uo pipefail
OUT=${OUT:-/tmp/out}; minutes=${1:-6}
source tools/device_env.sh
names=${NAMES:-"aim aim_thesis"}  # NAMES=aim: the first arm alone, with the card to itself
# aim_thumb (session 8): the aim arm with the thumb's TMC.x action (ProactiveConfig.thumb_x_action)
declare -A init=([aim]=runs/proactive_soft_gpu/latest.pt [aim_thesis]=runs/s6_soft_thesis/latest.pt
                 [aim_thumb]=runs/proactive_soft_gpu/latest.pt)
declare -A cfg=([aim]=train/configs/proactive_pipeline_aim.json [aim_thesis]=train/configs/proactive_pipeline_aim.json
                [aim_thumb]=train/configs/proactive_pipeline_aim_thumb.json)
arms=""; for n in $names; do arms="$arms $n:${cfg[$n]}:${init[$n]}"; done
ARMS="$arms" bash tools/device_proactive_ab.sh "$minutes"
for name in shipped $names; do pipeline_handover $name; done
# few files come back from the machine: the handover results and the eval logs go into one more tarball
cd "$OUT" && tar czf handover.tgz handover_* eval_*.err 2>/dev/null && rm -f handover_* eval_*.err
