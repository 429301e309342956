"""Session 52: where the whole pipeline (as `catch` runs it: the shipped brains, the aim correction on) loses its
throws, binned by the hand-over's aim offset (the object's straight path through the palm plane, off the palm centre)
and by how far out of the arm's reach the throw's target lies. One pipeline run per seed (CPU), per throw; prints the
bins and writes them as JSON.

    python reports/gpu-2026-12-25-s52/miss_bins.py --seed 5 --throws 512 --json OUT.json
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def bins(held: np.ndarray, value: np.ndarray, edges: list[float]) -> list[dict]:
    """Throws and held share per bin of value (NaN: its own bin)."""
    out = []
    nan = np.isnan(value)
    if nan.any():
        out.append({"bin": "none", "throws": int(nan.sum()), "held": float(held[nan].mean())})
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = ~nan & (value >= lo) & (value < hi)
        if sel.any():
            out.append({"bin": f"{lo:g}-{hi:g}", "throws": int(sel.sum()), "held": float(held[sel].mean())})
    return out


def main(argv=None) -> int:
    from warp_hand.aim_gain import DEFAULT_AIM_DEADBAND, DEFAULT_AIM_GAIN
    from warp_hand.catching import catching_config
    from warp_hand.envs.timing import TimingEnv
    from warp_hand.handover import measure
    from warp_hand.policies import load_brains

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--throws", type=int, default=512)
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    reactive, proactive, meta = load_brains(None, "soft", "trained", "trained", a.seed, None)
    # with the correction, as `warp-hand handover` runs it
    timing = catching_config(meta, hand="soft", seed=a.seed, aim_gain=DEFAULT_AIM_GAIN,
                             aim_deadband=DEFAULT_AIM_DEADBAND)
    env = TimingEnv(a.throws, reactive, proactive, "cpu", timing)
    re = env.reactive_env
    target = (re.target - re.shoulder).cpu().numpy()  # each throw's point in reach, from the shoulder
    reach_frac = np.linalg.norm(target, axis=1) / re.cfg.reach
    m = measure(env, meta)
    held = m["held"].astype(float)
    out = {"seed": a.seed, "throws": a.throws, "held": float(held.mean()),
           "by_aim_offset_cm": bins(held, 100 * m["aim_offset_m"], [0, 3, 5, 7, 9, 11, 13, 16, 20, 100]),
           "by_reach_fraction": bins(held, reach_frac, [0, 0.5, 0.6, 0.7, 0.8, 0.9, 1.01]),
           "by_target_height_m": bins(held, target[:, 1], [-1, -0.4, -0.2, 0, 0.2, 0.4, 1]),
           "by_target_lateral_m": bins(held, target[:, 0], [-1, -0.4, -0.2, 0, 0.2, 0.4, 1])}
    for k, v in out.items():
        if isinstance(v, list):
            print(k + ": " + ", ".join(f"{b['bin']} {b['throws']} ({b['held']:.0%})" for b in v))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
