#!/usr/bin/env bash
# The palm-up soft runs in one GPU call after staging call 1 (written in session 8 as device_session8.sh; sessions 9 to 11
# changed its arms). Carry [".devpkgs/b"] and the checkpoints any arm of ARMS starts from (--init; a checkpoint
# without its optimizer state is 1.2 MB, as the full ones put the carry over its 64 MiB beside .devpkgs/b):
# installs, runs tests/test_cuda.py (sessions 7 to 10 changed kernels without a
# GPU), issue 9's proactive long run with its energy, then the soft proactive arms of ARMS side by side for
# MINUTES (tools/device_proactive_ab.sh: trains, evaluates each arm on 1024 new throws of its config), and
# each arm in the whole pipeline (1024 throws, `python -m warp_hand.handover`) on its hand. The default arms
# (session 11), palm-up on the thesis's throws, soft hand, the exploration std capped at 0.1, signed actions
# (ProactiveConfig.signed_actions: at std 0.1 Table 5.1's add-absolute actions' noise closes the fingers about 5
# degrees a decision, and the rollouts of the sphere brain runs/s9_base held no sphere where its mean action holds
# 73%), all from scratch (runs/init8 did not survive into session 11's fresh checkout): every shape from the start
# (palm_signed), spheres first (palm_signed_curr: cube, capsule, prism join at iterations 20, 40, 60; session 9's
# sphere-only brain held 77% of the spheres), and spheres first with gamma 0.97 instead of Table 6.1's 0.9
# (palm_g097_curr: at 0.9 the episode's end, 24 decisions on, where r_steady pays, weighs 0.08 at its start).
#   [ARMS="name:config:init[:hand[:curriculum]] ..."] bash tools/device_palm_up.sh MINUTES
# Everything comes back in $OUT/all.tgz, rewritten after every stage (a call cut off still returns its results).
set -uo pipefail
FINAL=${OUT:-/tmp/out}; minutes=${1:-3}
export OUT=/tmp/res; mkdir -p $OUT
pack() { tar czf "$FINAL/all.part" -C "$OUT" . && mv "$FINAL/all.part" "$FINAL/all.tgz"; }
source tools/device_env.sh
device_setup; pack
timeout 60 python -c "import sys; from warp_hand.cli import main; sys.exit(main())" longrun --device cuda \
  --envs proactive --num-envs 4096 --json "$OUT/longrun_proactive.json" --no-progress > "$OUT/longrun_proactive.txt" 2>&1
tail -n 3 "$OUT/longrun_proactive.txt"; pack
signed=train/configs/proactive_palm_up_signed.json
g097=train/configs/proactive_palm_up_signed_gamma097.json
ARMS=${ARMS:-"palm_signed:$signed:none palm_signed_curr:$signed:none:soft:20,40,60 palm_g097_curr:$g097:none:soft:20,40,60"}
ARMS="$ARMS" bash tools/device_proactive_ab.sh "$minutes" > "$OUT/ab.txt" 2>&1
tail -n 8 "$OUT/ab.txt"; pack
# each arm and the shipped soft brain in the whole pipeline (shipped reactive brain, 24 cm heuristic meta brain)
pipeline_handover shipped; pack
for arm in $ARMS; do IFS=: read -r name cfg init hand curr <<< "$arm"; pipeline_handover $name "${hand:-soft}"; pack; done
