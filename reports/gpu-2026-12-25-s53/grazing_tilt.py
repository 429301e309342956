"""Session 53: a tilt for grazing arrivals on top of the scripted aim correction. Half of the arm's misses come more
than 70 degrees off head-on (reach_oracle.py), against 5-6% of the held throws. Each tick until the first palm hit,
where the object's path is ahead (the correction's test), the object within --within s and the palm normal is more
than --max-deg off head-on against the object's velocity, this adds to the correction a step of the arm angles that
turns the normal `gain` of the way to --target-deg off head-on (in the plane of the normal and -v), in the null space
of the aim point's motion (PalmIK's task priority: the aim point stays put to first order). The whole pipeline as
`catch` runs it (the shipped brains, the correction on; CPU).

    python reports/gpu-2026-12-25-s53/grazing_tilt.py --seed 5 --throws 512 --gain 0.5 --json OUT.json
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np
import torch
from reach_oracle import PalmIK, catch_pipeline, pinv_first, report, second_task


class GrazingTilt:
    """Wraps a TimingEnv's AimAssist: correction(mask) -> its step plus the tilt's, in action units."""

    def __init__(self, env, aim, gain: float, max_deg: float, target_deg: float, within: float):
        self.env, self.aim, self.gain, self.within = env, aim, gain, within
        self.max_cos, self.target = math.cos(math.radians(max_deg)), math.radians(target_deg)
        re = env.reactive_env
        self.ik = PalmIK(re, re.num_envs, (0.0, 0.0))
        self.turned = torch.zeros(re.num_envs, dtype=torch.bool)  # ever tilted (for the figures)

    def correction(self, mask: torch.Tensor) -> torch.Tensor:
        re = self.env.reactive_env
        step = self.aim.correction(mask)
        (aim, n0, _), (Jp, Jo, _) = self.ik.jacobians(re.q)
        vhat = torch.nn.functional.normalize(re.obj_vel, dim=1)
        _, ahead = self.aim.path_error(aim)
        cos = (-vhat * n0).sum(1)
        soon = (re.obj_pos - aim).norm(dim=1) / re.obj_vel.norm(dim=1).clamp(min=1e-6) < self.within
        on = mask & ahead & soon & (cos < self.max_cos)
        # the wanted normal: -v turned back towards the present normal, to `target` off head-on
        side = torch.nn.functional.normalize(n0 - cos[:, None] * -vhat, dim=1)
        want = math.cos(self.target) * -vhat + math.sin(self.target) * side
        dq = second_task(Jp, pinv_first(Jp), Jo, (want - n0)[..., None])[..., 0]
        self.turned |= on
        return step + dq * self.gain / math.radians(re.cfg.action_deg) * on[:, None]


def main(argv=None) -> int:
    from warp_hand.handover import measure

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--throws", type=int, default=512)
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--gain", type=float, default=0.5, help="the share of the turn a tick (0: the correction alone)")
    p.add_argument("--max-deg", type=float, default=70.0, help="tilt where the palm is more than this off head-on")
    p.add_argument("--target-deg", type=float, default=50.0, help="towards this angle off head-on")
    p.add_argument("--within", type=float, default=10.0,
                   help="[s] only while the object is at most this far off in time (its distance over its speed)")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    env, _, meta = catch_pipeline(a.throws, a.seed)
    tilt = GrazingTilt(env, env._aim, a.gain, a.max_deg, a.target_deg, a.within)
    env._aim = tilt
    m = measure(env, meta)
    held = m["held"].astype(bool)
    ang = m["approach_deg"][~np.isnan(m["approach_deg"])]
    out = {"seed": a.seed, "throws": a.throws, "gain": a.gain, "max_deg": a.max_deg, "target_deg": a.target_deg,
           "within_s": a.within,
           "held": float(held.mean()), "held_count": int(held.sum()), "tilted_throws": int(tilt.turned.sum()),
           "held_of_tilted": float(held[tilt.turned.numpy()].mean()) if tilt.turned.any() else None,
           "approach_deg_quartiles": np.percentile(ang, [25, 50, 75]).round(1).tolist(),
           "approach_over_70_deg": float((ang > 70).mean())}
    return report(out, a.json)


if __name__ == "__main__":
    sys.exit(main())
