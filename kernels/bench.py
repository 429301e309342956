"""Standalone simulator benchmark: env-substeps per second, time per kernel, memory per env.

    python -m warp_hand.kernels.bench --device cuda --envs 1024,4096,16384 --json bench.json

(also `warp-hand bench`). Needs Warp and NumPy only, not the RL stack. Every env has a thrown
object (random shape, 16-24 cm from the palm at 1-3 m/s), new random PD targets every policy step
(never zero actions) and a moving wrist; envs are re-thrown every 10 policy steps (0.4 s).
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
import warp as wp

SUBSTEPS = 40  # one proactive decision at 25 Hz with 1 kHz physics
RETHROW_EVERY = 10


def _per_env_bytes(sim) -> int:
    total = 0
    for holder in (sim.state, sim._next, sim.control, sim.derived):
        total += sum(a.capacity for a in vars(holder).values() if isinstance(a, wp.array))
    m = sim.model
    total += sum(a.capacity for a in (m.obj_shape, m.obj_size, m.obj_mass, m.obj_inertia))
    return total // m.num_envs


def bench_one(device: str, num_envs: int, substeps: int, steps: int | None, seed: int = 0,
              profile: bool = True, soft: bool = False) -> dict:
    from warp_hand.model import HandBuilder
    from warp_hand.rotations import quat_axis_angle
    from warp_hand.scenarios import random_targets, random_throws
    from warp_hand.sim import HandSim

    dev = wp.get_device(device)
    rng = np.random.default_rng(seed)
    model = HandBuilder("soft" if soft else "skeleton").finalize(num_envs, dev)
    model.set_object_shapes(rng.integers(0, 4, num_envs))
    sim = HandSim(model, substeps=substeps)
    wrist_pos = np.tile([0.0, 1.2, 0.0], (num_envs, 1))
    wrist_rot = np.stack([quat_axis_angle(a, rng.uniform(0, np.pi)) for a in rng.normal(size=(num_envs, 3))])
    throws = random_throws(model, rng, wrist_pos, wrist_rot)

    def arr(x, dtype):
        return wp.array(np.asarray(x, np.float32), dtype=dtype, device=dev)

    reset_args = [wp.array(np.ones(num_envs, np.int32), dtype=int, device=dev),
                  arr(np.zeros((num_envs, model.num_links)), float), arr(wrist_pos, wp.vec3), arr(wrist_rot, wp.quat),
                  arr(throws[0], wp.vec3), arr(throws[2], wp.quat), arr(throws[1], wp.vec3), arr(throws[3], wp.vec3)]
    target_sets = [wp.array(random_targets(model, rng), dtype=float, device=dev) for _ in range(8)]
    wrist_cmds = [arr(rng.normal(0.0, 0.2, (num_envs, 3)), wp.vec3) for _ in range(8)]

    def policy_step(i: int) -> None:
        if i % RETHROW_EVERY == 0:
            sim.reset(*reset_args)
        wp.copy(sim.control.q_target, target_sets[i % 8])
        wp.copy(sim.control.wrist_vel_cmd, wrist_cmds[i % 8])
        sim.step()

    mem0 = wp.get_mempool_used_mem_current(dev) if dev.is_cuda and wp.is_mempool_enabled(dev) else None
    for i in range(2):  # compile, capture the graph
        policy_step(i)
    wp.synchronize_device(dev)
    if steps is None:  # about 1 s of measurement
        t0 = time.perf_counter()
        policy_step(2)
        wp.synchronize_device(dev)
        steps = int(np.clip(1.0 / max(time.perf_counter() - t0, 1e-6), 5, 500))
    t0 = time.perf_counter()
    for i in range(steps):
        policy_step(i)
    wp.synchronize_device(dev)
    elapsed = time.perf_counter() - t0
    row = {"device": dev.alias, "num_envs": num_envs, "substeps": substeps * steps,
           "env_substeps_per_s": num_envs * substeps * steps / elapsed,
           "real_time_factor_per_env": substeps * steps * model.params.dt / elapsed,
           "bytes_per_env": _per_env_bytes(sim)}
    if soft:
        row["soft_points"] = model.num_points
    if mem0 is not None:
        row["mempool_bytes_per_env"] = (wp.get_mempool_used_mem_current(dev) - mem0) // num_envs
    if profile:
        row["kernels"] = profile_kernels(sim, policy_step)
    return row


def profile_kernels(sim, policy_step, steps: int = 2) -> dict[str, float]:
    """Milliseconds per substep of each kernel (CUDA events on GPU, synchronised wall time on CPU)."""
    dev = sim.model.device
    use_graph = sim.use_graph
    sim.use_graph = False
    n_sub = steps * sim.substeps
    if dev.is_cuda:
        wp.timing_begin(cuda_filter=wp.TIMING_KERNEL)
        for i in range(steps):
            policy_step(i + 1)
        results = wp.timing_end()
        out: dict[str, float] = {}
        for r in results:
            name = r.name.split(" ")[-1] if " " in r.name else r.name
            out[name] = out.get(name, 0.0) + r.elapsed
    else:
        sim.timers = {}
        for i in range(steps):
            policy_step(i + 1)
        out = {k: v * 1e3 for k, v in sim.timers.items()}
        sim.timers = None
    sim.use_graph = use_graph
    return {k: round(v / n_sub, 6) for k, v in sorted(out.items())}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="warp-hand bench", description=__doc__.split("\n\n")[0],
                                epilog="Writes nothing unless --json FILE is given; prints one line per env count.")
    p.add_argument("--device", default="cpu", help="cpu or cuda (or cuda:N); default cpu")
    p.add_argument("--envs", default=None, help="comma-separated env counts (default: 1,64 on cpu, "
                                               "1024,4096,8192,16384 on cuda)")
    p.add_argument("--substeps", type=int, default=SUBSTEPS, help="substeps per policy step (default 40)")
    p.add_argument("--steps", type=int, default=None, help="timed policy steps (default: about 1 s)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the rows as a JSON list to FILE")
    p.add_argument("--soft", action="store_true", help="the hand with the soft muscle layer (default: skeleton)")
    p.add_argument("--no-profile", action="store_true", help="skip the per-kernel timing pass")
    a = p.parse_args(argv)
    wp.config.log_level = wp.LOG_WARNING  # no banner or module-load lines
    wp.init()
    try:
        dev = wp.get_device(a.device)
    except (RuntimeError, ValueError) as exc:
        print(f"warp-hand bench: unknown or unavailable device {a.device!r} ({exc}); "
              f"available: {', '.join(d.alias for d in wp.get_devices())}", file=sys.stderr)
        return 2
    default = "1,64" if dev.is_cpu else "1024,4096,8192,16384"
    try:
        envs = [int(x) for x in (a.envs or default).split(",") if x.strip()]
    except ValueError:
        print(f"warp-hand bench: --envs must be comma-separated integers, not {a.envs!r}", file=sys.stderr)
        return 2
    if not envs or min(envs) < 1:
        print("warp-hand bench: --envs needs positive env counts", file=sys.stderr)
        return 2
    rows = []
    for n in envs:
        row = bench_one(dev.alias, n, a.substeps, a.steps, profile=not a.no_profile, soft=a.soft)
        rows.append(row)
        label = f"{n:>6} envs" + (" soft" if a.soft else "")
        print(f"{row['device']:>7} {label}: {row['env_substeps_per_s']:12.0f} env-substeps/s "
              f"({row['real_time_factor_per_env']:.2f}x real time per env), {row['bytes_per_env']} B/env", flush=True)
    if a.json:
        from warp_hand.output_dir import write_text_atomic

        write_text_atomic(a.json, json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
