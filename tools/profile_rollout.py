"""Where the time of a PPO iteration goes (issue 8: the share of the physics rate reached inside training).

    python tools/profile_rollout.py --device cuda --num-envs 4096 [--hand soft] [--iterations 3] [--json F]
                                    [--config FILE] [--init CHECKPOINT] [--tensorboard]

Builds the proactive learner exactly as `warp-hand train proactive` does (train.run's make_env and Runner),
then runs rsl-rl's rollout loop by hand for --iterations iterations: first untimed (every phase launched
back to back, as in training), then with the device synchronized around each phase to attribute the time:
the policy's act(), the environment step split into the physics (HandSim.step, the policy step's graph), the rest of
the step (actions, rewards, finiteness check, resets, observations, extras), rsl-rl's NaN check, storage,
logging, and the PPO update. The first iteration compiles and captures, so it is left out of both.
Then two policy steps with every kernel timed (kernels.bench.profile_kernels), the brain acting, and how many
envs touch the object. --init loads a trained checkpoint's networks (as `warp-hand train --init`): a brain that
holds the object keeps it in contact with the hand, where an untrained one lets it bounce off, and the physics
does contact work only where there is contact. --tensorboard gives the runner a log folder (a temporary one), as
`warp-hand train` does: rsl-rl's logger then keeps per-step sums of the rewards and episode extras inside the
rollout and writes TensorBoard at the end of each iteration (its own phase, "logger.log"); without it the
logger does nothing. rollout_issue_s is how long the free-running pass's rollout loop takes to return to Python,
the device not waited for: far below the physics' time, the host runs ahead and its launches are hidden; near it,
something in the loop waits for the device (--sync-debug names torch's waits) or CUDA's queue of launches is full
(about a thousand: a few steps' worth), which also paces the host at the device's speed.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import time
from collections import defaultdict

import torch
import warp as wp

from warp_hand.asset_files import HAND_KINDS

SHIPPED_SOFT_INIT = "reports/gpu-2026-12-22-s46/checkpoints/proactive_soft_s46_4096_1025.pt"
"""The shipped soft proactive brain's checkpoint (tools/device_s15.sh's INIT), where the tools acting with it start."""
SHIPPED_SOFT_CONFIG = "train/configs/proactive_bank_path_s46.json"
"""The train config it was trained with (four banks of the brains shipped before it, the wrist on its path; no entropy
bonus)."""


def build(device: str, num_envs: int, hand: str, config: str | None, init: str | None = None,
          log_dir: str | None = None):
    from warp_hand.train.config import default_config, load_overrides
    from warp_hand.train.curriculum import ShapeCurriculum
    from warp_hand.train.run import Runner, make_env

    cfg = load_overrides(default_config("proactive"), config)
    cur = ShapeCurriculum(starts=(0, 0, 0))
    cur.update(0)
    env = make_env("proactive", num_envs, device, 0, hand, cur, {}, cfg.env)
    runner = Runner(env, cfg.rsl_rl(), log_dir=log_dir, device=str(env.device))
    runner.meta, runner.curriculum = {}, cur
    if init:
        runner.load(init, load_cfg={"actor": True, "critic": True}, map_location=str(env.device))
    return env, runner


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--hand", default="soft", choices=HAND_KINDS)
    p.add_argument("--config", default=None, help="a train config file (as `warp-hand train --config`)")
    p.add_argument("--iterations", type=int, default=3)
    p.add_argument("--init", default=None, help="a checkpoint whose networks act (default: untrained ones)")
    p.add_argument("--tensorboard", action="store_true", help="log as `warp-hand train` does (a temporary folder)")
    p.add_argument("--sync-debug", action="store_true",
                   help="CUDA: torch warns at every op that waits for the device, in the free-running pass")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    wp.config.quiet = True
    import tempfile

    log_dir = tempfile.mkdtemp(prefix="profile_rollout_") if a.tensorboard else None
    env, runner = build(a.device, a.num_envs, a.hand, a.config, a.init, log_dir)
    from rsl_rl.utils.utils import find_nonfinite

    dev = torch.device(env.device)
    steps = runner.cfg["num_steps_per_env"]

    def sync():
        wp.synchronize_device(env.wp_device)
        if dev.type == "cuda":
            torch.cuda.synchronize(dev)

    timers: dict[str, float] = defaultdict(float)
    timed = [False]
    sim_step = env.sim.step

    def clock(name, fn, *args):
        if not timed[0]:
            return fn(*args)
        sync()
        t = time.perf_counter()
        out = fn(*args)
        sync()
        timers[name] += time.perf_counter() - t
        return out

    env.sim.step = lambda: clock("physics (HandSim.step)", sim_step)
    alg = runner.alg
    runner.logger.init_logging_writer()
    alg.train_mode()
    obs = env.get_observations().to(runner.device)

    it = [0]
    issued = [0.0]  # wall time of the rollouts' loops in the free-running pass, the device not waited for

    def iteration(obs):
        with torch.inference_mode():
            t0 = time.perf_counter()
            for _ in range(steps):
                actions = clock("policy act", alg.act, obs)
                obs, rew, dones, extras = clock("env step (all)", env.step, actions)
                clock("rsl-rl NaN check", find_nonfinite, obs, rew, dones, extras)
                sd = clock("storage (process_env_step)", alg.process_env_step, obs, rew, dones, extras)
                clock("logger", runner.logger.process_env_step, dones, extras, sd)
            issued[0] += time.perf_counter() - t0
            clock("compute returns", alg.compute_returns, obs)
        loss, stats = clock("PPO update", alg.update)
        it[0] += 1
        with contextlib.redirect_stdout(io.StringIO()):  # its console report (times given as 1 s: not ours)
            clock("logger.log (TensorBoard)", runner.logger.log, it[0], 0, 1 + 2 * a.iterations, 1.0, 1.0, loss, stats)
        return obs

    obs = iteration(obs)  # compile kernels, capture the graph
    sync()
    issued[0] = 0.0
    if a.sync_debug and dev.type == "cuda":
        torch.cuda.set_sync_debug_mode("warn")  # torch warns at each op that waits for the device
    t = time.perf_counter()
    for _ in range(a.iterations):
        obs = iteration(obs)
    sync()
    free_s = (time.perf_counter() - t) / a.iterations
    if a.sync_debug and dev.type == "cuda":
        torch.cuda.set_sync_debug_mode("default")
    rollout_issue_s = issued[0] / a.iterations
    timed[0] = True
    t = time.perf_counter()
    for _ in range(a.iterations):
        obs = iteration(obs)
    timed_s = (time.perf_counter() - t) / a.iterations
    timed[0] = False
    from warp_hand.kernels.bench import profile_kernels

    state = {"obs": obs}

    def policy_step(_i):  # the brain acting, as in the rollout: the kernels see training's contacts
        with torch.inference_mode():
            state["obs"] = env.step(alg.act(state["obs"]))[0]

    kernels = profile_kernels(env.sim, policy_step)
    per_it = {k: v / a.iterations for k, v in timers.items()}
    per_it["env step, not physics"] = per_it["env step (all)"] - per_it["physics (HandSim.step)"]
    substeps = steps * a.num_envs * env.sim.substeps
    res = {"device": str(dev), "num_envs": a.num_envs, "hand": a.hand, "init": a.init, "tensorboard": a.tensorboard,
           "steps_per_iteration": steps,
           "substeps_per_step": env.sim.substeps, "iteration_s": free_s, "iteration_s_synchronized": timed_s,
           "rollout_issue_s": rollout_issue_s, "phases_s": per_it, "kernels_ms_per_substep": kernels,
           "envs_with_soft_contact": int((env.sim.derived.soft_count.numpy() > 0).sum()),
           "env_substeps_per_s_training": substeps / free_s,
           "env_substeps_per_s_physics_only": substeps / per_it["physics (HandSim.step)"]}
    res["share"] = res["env_substeps_per_s_training"] / res["env_substeps_per_s_physics_only"]
    print(f"{a.num_envs} envs on {dev}, {a.hand} hand: {free_s:.3f} s per iteration "
          f"({steps} steps x {env.sim.substeps} substeps), {timed_s:.3f} s with the phases synchronized")
    print(f"  the rollout's {steps} steps returned to Python after {rollout_issue_s:.3f} s unsynchronized, against "
          f"{per_it['physics (HandSim.step)']:.3f} s of physics (on a GPU: far less, the host ran ahead; about as "
          f"much, it waited: see this tool's docstring)")
    for k, v in sorted(per_it.items(), key=lambda kv: -kv[1]):
        if k != "env step (all)":
            print(f"  {k:32s} {v:8.4f} s  {100 * v / timed_s:5.1f}%")
    print("  kernels, ms per substep (each launch timed, the brain acting): "
          + ", ".join(f"{k} {v:.3f}" for k, v in sorted(kernels.items(), key=lambda kv: -kv[1])))
    print(f"  envs with soft contact at the last substep: {res['envs_with_soft_contact']} of {a.num_envs}")
    print(f"training {res['env_substeps_per_s_training']:,.0f} env-substeps/s against the physics' own "
          f"{res['env_substeps_per_s_physics_only']:,.0f}: {100 * res['share']:.0f}%")
    if a.json:
        from warp_hand.output_dir import write_text_atomic

        write_text_atomic(a.json, json.dumps(res, indent=1))
    if log_dir:
        import shutil

        shutil.rmtree(log_dir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
