"""Long runs of random actions (issue 9): many episodes in each environment, faults counted, energy watched.

Every env draws uniform random actions in [-1, 1] at every decision (never zero actions; in the timing
environment the frozen arm and finger brains act at random too, and a start outside 16-24 cm does not end
the throw) and resets itself when its episode ends, until at least --episodes episodes have ended in each
environment. Counted:
- nonfinite_resets: envs the step found holding NaN or inf and reset (the environments' own check);
- nonfinite_outputs: observations or rewards handed to the learner that were not finite (must stay 0);
- object_speed_max: the fastest object seen at any step [m/s] (thrown below 7.5 m/s, it falls to about 9
  after a miss; above 15 counts as a fault);
- energy_max / energy_p50: kinetic + gravitational + soft-spring energy of the hand and object [J], sampled
  after the first step, every --energy-every steps and after the last, over all envs (HandSim.energy); a
  maximum above 3 times the median counts as a fault (an unstable integrator grows without bound).

    warp-hand longrun [--episodes 10000] [--envs reactive,proactive,timing] [--num-envs 4096] [--hand soft]
                      [--device cuda] [--json FILE] [--seed 0]
Exit code 0 when no fault was found, 1 when one was, 2 on bad arguments.
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch
import warp as wp

from .asset_files import HAND_KINDS

ENVS = ("reactive", "proactive", "timing")


def _uniform(gen: torch.Generator, n: int, k: int, device) -> torch.Tensor:
    return torch.rand(n, k, generator=gen, device=device) * 2.0 - 1.0


def make(name: str, num_envs: int, device: str, hand: str, seed: int):
    """The environment `name` with random actions wherever a frozen brain would act (the timing env)."""
    from .envs.proactive import ProactiveConfig, ProactiveEnv
    from .envs.reactive import ReactiveConfig, ReactiveEnv
    from .envs.timing import TimingConfig, TimingEnv
    from .heuristics import RandomProactive

    if name == "reactive":
        return ReactiveEnv(num_envs, device, ReactiveConfig(seed=seed))
    if name == "proactive":
        return ProactiveEnv(num_envs, device, ProactiveConfig(hand=hand, seed=seed))
    # a random start is nearly always outside 16-24 cm, which would end the episode at once (r_protime); as in
    # `warp-hand catch` the throw goes on, so that random arm and finger actions meet the object
    cfg = TimingConfig(hand=hand, seed=seed, protime_ends_episode=False)  # arm (7) and fingers: uniform random
    return TimingEnv(num_envs, RandomProactive(7, seed=seed + 1), RandomProactive(seed=seed + 2), device, cfg)


def run(env, episodes: int, seed: int = 0, energy_every: int = 25, progress=None) -> dict:
    """Steps `env` with random actions until `episodes` episodes have ended; returns the counts above."""
    dev = env.device
    gen = torch.Generator(device=dev).manual_seed(seed)
    sim = getattr(env, "sim", None)
    ended = steps = nonfinite_out = 0
    resets = 0.0
    speed_max = 0.0
    energies = []
    t0 = time.perf_counter()
    while ended < episodes:
        obs, rew, done, extras = env.step(_uniform(gen, env.num_envs, env.num_actions, dev))
        steps += 1
        bad = ~(torch.isfinite(obs["policy"]).all(dim=1) & torch.isfinite(rew))
        nonfinite_out += int(bad.sum())
        resets += float(extras["log"].get("/episode/nonfinite_resets", 0.0))
        n_done = int(done.sum())
        ended += n_done
        vel = wp.to_torch(sim.state.obj_vel) if sim is not None else env.obj_vel  # the reactive env: torch
        speed_max = max(speed_max, float(torch.linalg.norm(vel, dim=1).max()))
        if sim is not None and (steps == 1 or steps % energy_every == 0):
            energies.append(sim.energy())
        if progress is not None:
            progress(min(n_done, max(episodes - (ended - n_done), 0)))
    wall = time.perf_counter() - t0
    if sim is not None and steps % energy_every != 0:  # and the end, so that a short run has samples too
        energies.append(sim.energy())
    res = {"episodes": ended, "steps": steps, "env_steps": steps * env.num_envs, "num_envs": env.num_envs,
           "wall_s": round(wall, 2), "nonfinite_resets": int(resets), "nonfinite_outputs": nonfinite_out,
           "object_speed_max": round(speed_max, 3)}
    if energies:
        e = np.concatenate(energies)
        finite = np.isfinite(e)
        res.update(energy_samples=int(e.size), energy_nonfinite=int((~finite).sum()),
                   energy_max=round(float(e[finite].max()), 3), energy_p50=round(float(np.median(e[finite])), 3))
    res["ok"] = bool(res["nonfinite_outputs"] == 0 and res["nonfinite_resets"] == 0 and speed_max < 15.0
                     and res.get("energy_nonfinite", 0) == 0
                     and res.get("energy_max", 0.0) <= 3.0 * max(res.get("energy_p50", 1.0), 1.0))
    return res


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="warp-hand longrun", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--episodes", type=int, default=10_000, help="episodes per environment (default 10000)")
    p.add_argument("--envs", default=",".join(ENVS), help="comma-separated, from reactive,proactive,timing")
    p.add_argument("--num-envs", type=int, default=4096, help="parallel envs (default 4096)")
    p.add_argument("--hand", default="soft", choices=HAND_KINDS)
    p.add_argument("--device", default="cpu")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--energy-every", type=int, default=25, help="steps between energy samples (default 25)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the results here")
    p.add_argument("--no-progress", action="store_true")
    a = p.parse_args(argv)
    names = [s.strip() for s in a.envs.split(",") if s.strip()]
    unknown = [s for s in names if s not in ENVS]
    if unknown or not names:
        p.error(f"--envs: unknown environment(s) {', '.join(unknown) or '(none given)'}; choose from {', '.join(ENVS)}")
    if a.episodes < 1 or a.num_envs < 1 or a.energy_every < 1:
        p.error("--episodes, --num-envs and --energy-every must be at least 1")
    from .cli import _device_ok
    from .output_dir import check_writable_file

    err = _device_ok(a.device)
    if err:
        p.error(err)
    if a.json:
        err = check_writable_file(a.json)
        if err:
            p.error(f"--json: {err}")
    results = {"device": a.device, "hand": a.hand, "seed": a.seed, "envs": {}}
    for name in names:
        env = make(name, a.num_envs, a.device, a.hand, a.seed)
        bar = None
        if not a.no_progress:
            from tqdm import tqdm

            bar = tqdm(total=a.episodes, desc=f"longrun {name}", unit="ep", dynamic_ncols=True)
        res = run(env, a.episodes, a.seed, a.energy_every, bar.update if bar is not None else None)
        if bar is not None:
            bar.close()
        results["envs"][name] = res
        print(name, json.dumps(res), flush=True)
        del env
    results["ok"] = all(r["ok"] for r in results["envs"].values())
    if a.json:
        from .output_dir import write_text_atomic

        write_text_atomic(a.json, json.dumps(results, indent=1))
    return 0 if results["ok"] else 1
