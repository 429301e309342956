#!/usr/bin/env bash
# Session 15's (and 16's) GPU calls after staging call 1, in stages (STAGES, default "setup longrun bench profile"):
#   setup    the install, the card and versions, tests/test_cuda.py (kernels changed since session 7 without a GPU);
#            card and tests: its two halves (STAGES="card longrun bench tests": the tests last)
#   bench    `warp-hand bench --soft` at 1024-16384 envs and the skeleton at 8192 (issue 8: re-measured after
#            session 7's three soft-kernel changes)
#   longrun  issue 9's 10,000 episodes in each environment (the proactive one with its energy sampled)
#   profile  issue 8's open gap: tools/profile_rollout.py at 8192 envs untrained and with a trained checkpoint's
#            networks ($INIT, its config $CFG; default the shipped soft brain's own checkpoint on the bank), the
#            latter also with rsl-rl's TensorBoard logger on (session 19: --tensorboard), then
#            `warp-hand train` itself for 20 iterations from it
#   train    soft proactive brains side by side for $MINUTES minutes at $TRAIN_ENVS envs each (default 4096; session 39)
#            (session 40: --init carries a full checkpoint's optimizer state, e.g. OUT/latest.pt's, so the default
#            INIT has it; a checkpoint without it starts Adam afresh, whose first steps cost held catches)
#            (ARMS="name:config:init ...";
#            default: the shipped soft brain's checkpoint ($INIT; session 46's, reports/gpu-2026-12-22-s46/
#            checkpoints/proactive_soft_s46_4096_1025.pt, with its optimizer; sessions 40-45 had gpu-2026-12-22-s40's
#            _613.pt, session 39 gpu-2026-12-21-s39's _1340.pt, sessions 37-38 gpu-2026-12-21-s37's _362_332.pt,
#            sessions 34-36 gpu-2026-12-21-s34's _346.pt, sessions 24-33 gpu-2026-12-20's _230.pt; all but s39's are
#            in git history only, their folders' README), trained further on recorded hand-overs with the wrist on
#            its recorded path at learning rate 1e-4 with no entropy bonus on its own four banks (session 46's
#            recipe, proactive_bank_path_s46.json: the bank stage's seeds 30-33 of the brains shipped before it; a
#            next round records new banks of the brains shipped now first, with other BANK_SEEDS, and names them in
#            a config of its own)), then each
#            evaluated on the 509 held-out hand-overs (pipeline_path_s5.npz, in order, the wrist on its path) and in
#            the whole pipeline (the heuristic meta brain starts it at the far end of its training distances)
#   lanes    session 25: the object solve's lanes (WARP_HAND_OBJECT_LANES, each of $LANES, default "32 64") against
#            the serial solve of commit eabbc1a (runs/base, carried: `git archive eabbc1a kernels warp_hand train tools
#            | tar -x -C runs/base`): tools/profile_rollout.py at 8192 envs with $INIT's networks, and the soft bench
#            at 8192 envs, each in both trees (the lanes first: a call cut short by the device time keeps them);
#            BASES: the older trees, each carried, default runs/base (session 32: "runs/base runs/preflat", the latter
#            `git archive 26063be ...`, before soft_predict's flat views)
#   grasp    session 27: tools/grasp_search.py on $GRASP_COUNT (default 128) hand-overs of each shape of the shipped
#            reactive brain's bank (pipeline_rs5_s22.npz), 64 candidates, 10 rounds, around the shipped soft brain:
#            which of them any finger motion holds (GRASP_SHAPES, GRASP_CANDIDATES: session 29, whose best offsets
#            tools/clone_offsets.py clones; GRASP_EXTRA: more flags, e.g. session 31's
#            "--noise-copies 4 --noise-sigma 0.05", which needs 4x the envs: fewer GRASP_COUNT or GRASP_CANDIDATES)
#   seeds    session 36: the whole pipeline with the trained timing brain (as `catch`), 2048 throws of each of $SEEDS
#            (default 15 16 17), for the shipped soft brain and each run the train stage left on the warm machine
#            (session 49: `handover` runs the scripted aim correction on top of the reactive brain by default,
#            --aim-gain 0.5 --aim-deadband 0.05, as `catch`; SEEDS_AIM=G passes `--aim-gain G` into
#            seeds_NAME_aimG_sSEED.json: SEEDS_AIM=0 is the brains alone, as every GPU seeds figure before session 49,
#            the shipped 4,333; the bank stage records with the default, as `catch` runs it; session 54: SEEDS_PAR=K, K
#            runs side by side)
#   assist   session 50: tools/aim_assist.py's settings of the scripted aim correction swept on $SEEDS at 2048 throws,
#            $ASSIST_PAR (default 4) runs side by side; ASSIST_GRID="name:gain:deadband:horizon:px:py ..."
#   arm      session 42: the reactive brain in the "pipeline" arena (warp_hand/envs/pipeline_arm.py: the arm acts in the
#            whole pipeline with the frozen shipped timing and soft brains, paid for the catch) for $MINUTES minutes at
#            $ARM_ENVS envs (default 4096), config $ARM_CFG (default train/configs/reactive_pipeline_catch_frozen.json:
#            session 43, the actor's observation normalizer kept as the checkpoint brought it), from $ARM_INIT
#            (default the shipped reactive brain's checkpoint, session 54's edges run, 296 iterations on from session
#            47's, with its optimizer state, reports/gpu-2026-12-25-s54/checkpoints/reactive_arena_s54_edges_296.pt;
#            sessions 47-53 had session 47's reports/gpu-2026-12-22-s47/checkpoints/reactive_arena_s47_815.pt (815 GPU
#            iterations); sessions 43-46 had
#            session 43's reports/gpu-2026-12-22-s43/checkpoints/reactive_arena_frozen_199.pt; session 42's start was the CPU run
#            B's reports/cpu-2026-12-22-s42/checkpoints/reactive_arena_B_271.pt; TRAINING.md sessions 42-43; resumed
#            where the warm machine has the run); the frozen soft brain is $ARM_SOFT.pt (default
#            assets/policies/proactive_soft; session 47: e.g. ARM_SOFT=/tmp/runs/r3/policy, a train stage's run of the
#            same session); leaves /tmp/pol_arm (it, with that soft brain) for the seeds stage, which runs it on $SEEDS
#            beside the shipped brains (session 49: ARM_RUNS="name:config ..." trains several side by side, each from
#            $ARM_INIT, and leaves /tmp/pol_NAME for each; e.g. "far:train/configs/reactive_pipeline_far.json
#            aim:train/configs/reactive_pipeline_aim.json")
#   bank     session 45: new hand-over banks of the shipped brains as `catch` runs them (the trained timing brain),
#            $BANK_THROWS (default 2048) throws of each of $BANK_SEEDS (default 26), written to
#            assets/handover/pipeline_s45_sSEED.npz and kept in /tmp/banks (session 46: not in $OUT, whose all.tgz
#            they put over the 16 MiB a returned file may have); every later call on the warm machine copies
#            /tmp/banks back into its checkout first, so a config naming them (e.g. session 46's
#            train/configs/proactive_bank_path_s46.json, or one in reports/ for new seeds) trains there too; it
#            also writes /tmp/banks/round_config.json, $CFG (session 46's recipe) on the banks just recorded
#            ($BANK_KEEP's first: other bank files to keep in), for ARMS="NAME:/tmp/banks/round_config.json:$INIT";
#            (session 51) up to 5 banks also come back as files of their own beside all.tgz (BANK_FETCH=0: not)
#   timing   session 45: the timing brain retrained with the shipped reactive and soft brains (session 48: or
#            $TIMING_REACTIVE.pt/.json and $TIMING_SOFT.pt/.json, e.g. /tmp/runs/arm/policy, /tmp/runs/r3/policy) at
#            $TIMING_ENVS envs (default 4096) for $MINUTES minutes, in the background: a train stage after it in the
#            same call runs beside it and waits for it (so does a seeds stage); leaves /tmp/pol_timing (it, with the
#            reactive and soft brains it trained beside) for the seeds stage (session 48: every retrain so far held
#            fewer, through its start of the arm; TRAINING.md session 48). Config $TIMING_CFG (default timing_catch_ft.json:
#            session 26's recipe at learning rate 1e-4 with the actor's normalizer frozen, paid for the catch: no
#            window penalty, a far start does not end the throw; session 45 ran
#            timing_distance_terminal_late2_ft.json, the same with the thesis's window), from $TIMING_INIT (default
#            the shipped brain's actor with a fresh critic,
#            reports/gpu-2026-12-22-s45/checkpoints/timing_shipped_init.pt; "none": from scratch, with
#            TIMING_CFG=train/configs/timing_distance_terminal_late2.json as session 45 ran it); resumed where the
#            warm machine has the run
#   carry [".devpkgs/w"] after the calls of tools/stage_parts.sh (session 46; [".devpkgs/b"] staged in thirds before;
#   session 16: the checkpoints the stages start from are committed);
#   command: bash tools/device_s15.sh (a later call on the warm machine: STAGES="train" MINUTES=6 bash tools/device_s15.sh)
# Everything comes back in $OUT/all.tgz, rewritten after every stage (a call cut off still returns its results).
set -uo pipefail
FINAL=${OUT:-/tmp/out}
export OUT=${RES_DIR:-/tmp/res}; mkdir -p $OUT  # RES_DIR, BANKS_DIR: other folders (tests)
BANKS=${BANKS_DIR:-/tmp/banks}
pack() { tar czf "$FINAL/all.part" -C "$OUT" . && mv "$FINAL/all.part" "$FINAL/all.tgz"; }
source tools/device_env.sh
restore_banks  # session 46: an earlier call's banks (/tmp/banks) back into this checkout (tools/device_env.sh)
INIT=${INIT:-reports/gpu-2026-12-22-s46/checkpoints/proactive_soft_s46_4096_1025.pt}  # the shipped soft brain's (as tools/profile_rollout.py's SHIPPED_SOFT_INIT)
CFG=${CFG:-train/configs/proactive_bank_path_s46.json}
ARMS=${ARMS:-s46:train/configs/proactive_bank_path_s46.json:$INIT}
HELDOUT='{"handover_bank": "assets/handover/pipeline_path_s5.npz", "handover_bank_order": "in_order", "handover_wrist": "path"}'
WH=(python -c "import sys; from warp_hand.cli import main; sys.exit(main())")  # an array, not a function: timeout runs it
for stage in ${STAGES:-setup longrun bench profile}; do
  case $stage in
  setup)
    device_setup ;;
  card)
    device_card ;;
  tests)
    device_tests ;;
  bench)
    python -c "
import warp as wp, time
wp.init(); n = 1 << 28; a = wp.zeros(n, dtype=wp.float32, device='cuda'); b = wp.empty_like(a)
for _ in range(3): wp.copy(b, a)
wp.synchronize(); t = time.perf_counter()
for _ in range(20): wp.copy(b, a)
wp.synchronize(); print('copy GB/s', 20 * 2 * 4 * n / (time.perf_counter() - t) / 1e9)" > "$OUT/copy_bw.txt" 2>&1
    tail -n 1 "$OUT/copy_bw.txt"
    timeout 150 "${WH[@]}" bench --device cuda --soft --envs 1024,4096,8192,16384 --json "$OUT/bench_soft.json" \
      > "$OUT/bench_soft.txt" 2>&1; grep -v '^Warp\|^Module' "$OUT/bench_soft.txt" | tail -8
    timeout 60 "${WH[@]}" bench --device cuda --envs 8192 --json "$OUT/bench_skeleton.json" > "$OUT/bench_skeleton.txt" 2>&1
    grep -v '^Warp\|^Module' "$OUT/bench_skeleton.txt" | tail -3 ;;
  longrun)
    timeout 150 "${WH[@]}" longrun --device cuda --num-envs 4096 --energy-every 5 --json "$OUT/longrun.json" --no-progress \
      > "$OUT/longrun.txt" 2>&1; tail -n 5 "$OUT/longrun.txt" ;;
  profile)
    for name in untrained trained trained_tb; do  # trained_tb: with rsl-rl's TensorBoard logger on, as in training
      case $name in untrained) start=() ;; trained) start=(--init "$INIT") ;; *) start=(--init "$INIT" --tensorboard) ;; esac
      timeout 100 python tools/profile_rollout.py --device cuda --num-envs 8192 --config "$CFG" "${start[@]}" \
        --json "$OUT/profile_8192_$name.json" > "$OUT/profile_8192_$name.txt" 2>&1
      echo "$name: $(head -1 "$OUT/profile_8192_$name.txt")"; pack
    done
    timeout 150 "${WH[@]}" train proactive --device cuda --hand soft --num-envs 8192 --max-iterations 20 --init "$INIT" \
      --curriculum 0,0,0 --config "$CFG" --out /tmp/runs/p8192 --no-progress > "$OUT/train_8192.log" 2>&1
    grep -E "Collection time|Learning time|Iteration time" "$OUT/train_8192.log" | tail -4 ;;
  lanes)
    brief() {  # one line of a profile: the training rate, its share of the physics and object_step's time
      python -c "import json, sys; r = json.load(open(sys.argv[1])); k = r['kernels_ms_per_substep']
o = [v for n, v in k.items() if n.startswith('object')][0]
print(f\"{r['env_substeps_per_s_training']:,.0f} env-substeps/s training, object_step {o:.3f} ms of \"
      f\"{sum(k.values()):.3f} ms/substep, {r['envs_with_soft_contact']} envs in contact\")" "$1"; }
    for L in ${LANES:-32 64}; do
      WARP_HAND_OBJECT_LANES=$L timeout 100 python tools/profile_rollout.py --device cuda --num-envs 8192 --config "$CFG" \
        --init "$INIT" --json "$OUT/profile_8192_lanes$L.json" > "$OUT/profile_8192_lanes$L.txt" 2>&1
      echo "lanes $L: $(brief "$OUT/profile_8192_lanes$L.json")"
      WARP_HAND_OBJECT_LANES=$L timeout 60 "${WH[@]}" bench --device cuda --soft --envs 8192 \
        --json "$OUT/bench_soft_lanes$L.json" > "$OUT/bench_soft_lanes$L.txt" 2>&1
      grep -v '^Warp\|^Module' "$OUT/bench_soft_lanes$L.txt" | tail -1; pack
    done
    L0=${LANES:-32 64}; L0=${L0%% *}
    for B in ${BASES:-runs/base}; do  # older trees, carried; each run with the first of $LANES (eabbc1a ignores it)
      [ -d "$B" ] || { echo "no $B"; continue; }
      n=$(basename "$B")
      (cd "$B" && ln -sfn "$PWD/../../assets" assets && ln -sfn "$PWD/../../reports" reports && source tools/device_env.sh
       export WARP_HAND_OBJECT_LANES=$L0
       timeout 100 python tools/profile_rollout.py --device cuda --num-envs 8192 --config "$CFG" --init "$INIT" \
         --json "$OUT/profile_8192_$n.json" > "$OUT/profile_8192_$n.txt" 2>&1
       timeout 60 "${WH[@]}" bench --device cuda --soft --envs 8192 --json "$OUT/bench_soft_$n.json" \
         > "$OUT/bench_soft_$n.txt" 2>&1)
      echo "$n: $(brief "$OUT/profile_8192_$n.json")"; grep -v '^Warp\|^Module' "$OUT/bench_soft_$n.txt" | tail -2
      pack
    done ;;
  grasp)
    for shape in ${GRASP_SHAPES:-sphere cube capsule prism}; do
      timeout 150 python tools/grasp_search.py assets/handover/pipeline_rs5_s22.npz --shape $shape \
        --count "${GRASP_COUNT:-128}" --candidates "${GRASP_CANDIDATES:-64}" --elite 8 --iters 10 \
        --policy assets/policies/proactive_soft.pt --device cuda ${GRASP_EXTRA:-} --json "$OUT/grasp_$shape.json" \
        > "$OUT/grasp_$shape.txt" 2>&1
      grep '^round' "$OUT/grasp_$shape.txt" | tail -n 1; pack
    done ;;
  train)  # ARMS="name:config:init ...", side by side on the card; --resume where the warm machine has the run
    for arm in $ARMS; do
      IFS=: read -r name cfg init <<< "$arm"
      if [ -f /tmp/runs/$name/latest.pt ]; then start=(--resume /tmp/runs/$name/latest.pt); else start=(--init "$init"); fi
      RUN=$name bash tools/device_train.sh "${MINUTES:-6}" proactive --hand soft --num-envs "${TRAIN_ENVS:-4096}" --seed 0 \
        --config "$cfg" --max-iterations 100000 --curriculum 0,0,0 "${start[@]}" > "$OUT/dt_$name.txt" 2>&1 &
    done
    wait; pack
    for arm in $ARMS; do
      name=${arm%%:*}; tail -n 3 "$OUT/dt_$name.txt"
      timeout 100 python -m warp_hand.train.evaluate proactive /tmp/runs/$name/policy.pt --device cuda --episodes 510 \
        --num-envs 510 --seed 1 --hand soft --env "$HELDOUT" > "$OUT/eval_$name.json" 2> "$OUT/eval_$name.err"
      echo "eval $name: $(head -c 300 "$OUT/eval_$name.json")"
      pipeline_handover $name soft; pack
    done ;;
  arm)  # session 42: the reactive brain in the pipeline arena; /tmp/pol_NAME for the seeds stage
    # (session 49: ARM_RUNS="name:config ...", side by side on the card; default "arm:$ARM_CFG")
    soft=${ARM_SOFT:-assets/policies/proactive_soft}  # session 47: the frozen finger brain (.pt/.json), e.g. /tmp/runs/r3/policy
    runs=${ARM_RUNS:-arm:${ARM_CFG:-train/configs/reactive_pipeline_catch_frozen.json}}
    for run in $runs; do
      IFS=: read -r name cfg <<< "$run"
      if [ -f /tmp/runs/$name/latest.pt ]; then start=(--resume /tmp/runs/$name/latest.pt)
      else start=(--init "${ARM_INIT:-reports/gpu-2026-12-25-s54/checkpoints/reactive_arena_s54_edges_296.pt}"); fi
      RUN=$name bash tools/device_train.sh "${MINUTES:-6}" reactive --hand soft --num-envs "${ARM_ENVS:-4096}" --seed 5 \
        --config "$cfg" --max-iterations 100000 "${start[@]}" --proactive-policy "$soft.pt" > "$OUT/dt_$name.txt" 2>&1 &
    done
    wait
    for run in $runs; do
      name=${run%%:*}; tail -n 4 "$OUT/dt_$name.txt"
      pol_dir /tmp/pol_$name reactive=/tmp/runs/$name/policy proactive_soft="$soft"
    done; pack ;;
  bank)  # session 45: banks of the shipped brains' hand-overs (the trained timing brain starts the soft one)
    # (session 46: the banks stay in /tmp/banks, not in $OUT: four of them put all.tgz over the 16 MiB a returned file
    # may have, and nothing came back; session 51: they come back as separate files, below)
    mkdir -p "$OUT/banks" "$BANKS"
    recorded=()
    for s in ${BANK_SEEDS:-26}; do
      f=assets/handover/pipeline_s45_s$s.npz; recorded+=("$f")
      timeout 120 python -m warp_hand.handover --throws "${BANK_THROWS:-2048}" --hand soft --device cuda --meta trained \
        --seed $s --record "$f" > "$OUT/banks/bank_s$s.json" 2> "$OUT/banks/bank_s$s.err"
      echo "bank $s: $(tail -n 1 "$OUT/banks/bank_s$s.err") $(head -c 120 "$OUT/banks/bank_s$s.json")"  # the count: stderr
      cp "$f" "$BANKS/"
    done
    # session 51: the banks also come back as files of their own beside all.tgz (each about 2.6 MB at 2,048 throws; at
    # most 8 files come back, so up to 5 banks; BANK_FETCH=0 leaves them on the machine): a brain trained on them can
    # only be shipped with them committed, and session 51's stayed behind
    if [ "${BANK_FETCH:-1}" != 0 ]; then
      if [ ${#recorded[@]} -le 5 ]; then cp "${recorded[@]}" "$FINAL/"
      else echo "bank: ${#recorded[@]} banks, more than 5: not fetched"; fi
    fi
    # the next round's config: $CFG (the shipped brain's recipe, proactive_bank_path_s46.json) with its banks replaced
    # by those just recorded, after $BANK_KEEP's (e.g. BANK_KEEP="assets/handover/pipeline_s45_s30.npz ..." keeps
    # older ones in), for ARMS="NAME:/tmp/banks/round_config.json:$INIT"; a copy comes back in $OUT/banks
    python - "$CFG" ${BANK_KEEP:-} "${recorded[@]}" <<'PY' > "$BANKS/round_config.json"
import json, sys
cfg = json.load(open(sys.argv[1]))
cfg["env"]["handover_bank"] = ":".join(sys.argv[2:])
print(json.dumps(cfg, indent=2))
PY
    cp "$BANKS/round_config.json" "$OUT/banks/"; echo "round config: $(tr -d '\n' < "$BANKS/round_config.json")" ;;
  timing)  # session 45: in the background; a later train or seeds stage, or the end of the script waits for it
    tr=${TIMING_REACTIVE:-assets/policies/reactive} ts=${TIMING_SOFT:-assets/policies/proactive_soft}  # session 48
    pol_dir /tmp/pol_timing reactive="$tr" proactive_soft="$ts"
    ti=${TIMING_INIT:-reports/gpu-2026-12-22-s45/checkpoints/timing_shipped_init.pt}
    if [ -f /tmp/runs/timing/latest.pt ]; then tstart=(--resume /tmp/runs/timing/latest.pt)
    elif [ "$ti" = none ]; then tstart=(); else tstart=(--init "$ti"); fi
    ( RUN=timing bash tools/device_train.sh "${MINUTES:-6}" timing --hand soft --num-envs "${TIMING_ENVS:-4096}" \
        --seed 0 --config "${TIMING_CFG:-train/configs/timing_catch_ft.json}" --max-iterations 100000 \
        --reactive-policy "$tr.pt" --proactive-policy "$ts.pt" "${tstart[@]}" \
        > "$OUT/dt_timing.txt" 2>&1
      pol_dir /tmp/pol_timing timing=/tmp/runs/timing/policy
    ) &
    continue ;;  # no pack: the run is still going
  seeds)  # session 36: the whole pipeline as `catch` runs it (the trained timing brain), 2048 throws a seed, for the
    # shipped soft brain and each run of $ARMS that the warm machine has (pipeline_handover made its /tmp/pol_NAME)
    # (session 39: SEEDS_SHIPPED=0 leaves the shipped brain out; SEEDS_POLS="/tmp/pol_a ..." picks the runs)
    wait  # a timing stage's run in the background
    if [ "${SEEDS_SHIPPED:-1}" != 0 ]; then
      pol_dir /tmp/pol_shipped reactive=assets/policies/reactive proactive_soft=assets/policies/proactive_soft
    fi
    # (session 54: SEEDS_PAR=K runs K of them side by side, default 1; one run of 2,048 throws leaves the card idle
    # most of the time, its ticks waiting on the host; all.tgz is packed once, after the last run)
    seed_run() {  # POLICY_DIR NAME SEED
      local f="$OUT/seeds_$2${SEEDS_AIM:+_aim$SEEDS_AIM}_s$3"
      timeout $((90 * ${SEEDS_PAR:-1})) python -m warp_hand.handover --throws 2048 --hand soft --device cuda \
        --meta trained --seed $3 --policies "$1" ${SEEDS_AIM:+--aim-gain $SEEDS_AIM} > "$f.json" 2> "$f.err"
      echo "seeds $2 ${SEEDS_AIM:+aim $SEEDS_AIM }$3: $(head -c 120 "$f.json")"
    }
    export -f seed_run; export OUT SEEDS_AIM SEEDS_PAR
    for pol in ${SEEDS_POLS:-/tmp/pol_*}; do
      [ "${SEEDS_SHIPPED:-1}" = 0 ] && [ "$pol" = /tmp/pol_shipped ] && continue  # an earlier call's copy
      [ "$pol" = /tmp/pol_timing ] || pol_dir "$pol" timing=assets/policies/timing; n=${pol##*/pol_}  # pol_timing: its own
      for s in ${SEEDS:-15 16 17}; do echo "$pol $n $s"; done
    done | xargs -P "${SEEDS_PAR:-1}" -L 1 bash -c 'seed_run "$@"' _ ;;
  assist)  # session 50: tools/aim_assist.py's sweep of the scripted aim correction, 2048 throws of each of $SEEDS with
    # the shipped brains, $ASSIST_PAR runs at a time; ASSIST_GRID="name:gain:deadband:horizon:px:py ..." ->
    # assist_NAME_sSEED.json (gain 0: the brains alone)
    grid=${ASSIST_GRID:-"off:0:0.05:0.6:0.01:0.01 p11:0.5:0.05:0.6:0.01:0.01"}
    for g in $grid; do for s in ${SEEDS:-15 16 17}; do echo "$g:$s"; done; done \
      | xargs -P "${ASSIST_PAR:-4}" -I{} bash -c 'IFS=: read -r n g d h x y s <<< "{}"
          timeout 240 python tools/aim_assist.py --throws ${ASSIST_THROWS:-2048} --device ${ASSIST_DEVICE:-cuda} --seed $s --gain $g --deadband $d \
            --horizon $h --point $x $y > "$OUT/assist_${n}_s$s.json" 2> "$OUT/assist_${n}_s$s.err"'
    for g in $grid; do
      n=${g%%:*}
      python - "$n" $OUT/assist_${n}_s*.json <<'PY'
import json, sys
rs = [json.loads(t.splitlines()[-1]) for t in (open(f).read().strip() for f in sys.argv[2:]) if t.endswith("}")]
held = sum(round(r["held"] * r["envs"]) for r in rs)
print(f"assist {sys.argv[1]}: {held} of {sum(r['envs'] for r in rs)} ({len(rs)} seeds)")
PY
    done ;;
  esac
  pack
done
wait; pack  # a timing stage's run, where no train stage waited for it
