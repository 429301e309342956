"""Session 53: the scripted aim correction with a deadband that shrinks for grazing palms. The correction leaves every
path within its deadband (5 cm) of its aim point alone; where the palm is turned along the path, a path 5 cm off in
space crosses the palm plane far off its centre (5 cm / cos(approach)), and half of the arm's misses come more than
70 degrees off head-on (reach_oracle.py). Here the deadband is deadband x max(cos(approach), --floor), the approach
the angle between the palm normal and the object's incoming velocity (-v), so the path is brought nearer where the
palm grazes it, and the brain's orientation is left as it is. The whole pipeline as `catch` runs it (the shipped
brains; CPU); --floor 1 is the correction as shipped.

    python reports/gpu-2026-12-25-s53/graze_deadband.py --seed 5 --throws 512 --floor 0.2 --json OUT.json
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np
import torch
from reach_oracle import catch_pipeline, report


class GrazeDeadband:
    """Stands in for a TimingEnv's AimAssist: its correction (AimAssist.correction's steps) with the deadband scaled
    per env each tick."""

    def __init__(self, env, aim, floor: float):
        self.env, self.aim, self.floor, self.base = env, aim, floor, aim.deadband

    def correction(self, mask: torch.Tensor) -> torch.Tensor:
        from warp_hand.envs.aim_assist import solve_spd

        aim, re = self.aim, self.env.reactive_env
        _, normal = re._palm()
        cos = (-torch.nn.functional.normalize(re.obj_vel, dim=1) * normal).sum(1)
        deadband = self.base * cos.clamp(min=self.floor, max=1.0)[:, None]
        pts = aim.aim_points(re.q)
        err, ahead = aim.path_error(pts[:, 0])
        size = err.norm(dim=1, keepdim=True)
        err = err * (1.0 - deadband / size.clamp(min=1e-9)).clamp(min=0.0)
        J = ((pts[:, 1:] - pts[:, :1]) / aim.eps).transpose(1, 2)
        dq = (J.transpose(1, 2) @ solve_spd(J @ J.transpose(1, 2) + aim.damp, err[..., None]))[..., 0] * aim.gain
        return dq / math.radians(re.cfg.action_deg) * (mask & ahead)[:, None]


def main(argv=None) -> int:
    from warp_hand.handover import measure

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--throws", type=int, default=512)
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--floor", type=float, default=0.2, help="the least share of the deadband kept (1: as shipped)")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    env, _, meta = catch_pipeline(a.throws, a.seed)
    env._aim = GrazeDeadband(env, env._aim, a.floor)
    m = measure(env, meta)
    held = m["held"].astype(bool)
    out = {"seed": a.seed, "throws": a.throws, "floor": a.floor, "deadband_m": env._aim.base,
           "held": float(held.mean()), "held_count": int(held.sum()),
           "approach_over_70_deg": float((m["approach_deg"] > 70).mean()),
           "aim_offset_11_cm_or_none": float(((m["aim_offset_m"] >= 0.11) | np.isnan(m["aim_offset_m"])).mean())}
    return report(out, a.json)


if __name__ == "__main__":
    sys.exit(main())
