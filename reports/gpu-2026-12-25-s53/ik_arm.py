"""Session 53: the reach oracle's solve as the arm's controller. The whole pipeline (the shipped timing and soft
brains; CPU), where the arm, from the timing brain's start until the first palm hit, tracks each tick a pose that
PalmIK (reach_oracle.py) finds from the last one (on the first tick the oracle's whole solve from its starts): the
aim point (AIM_POINT) on the object's remaining path, and with --orient the palm against its velocity there; the
step is the pose's difference in action units, clamped to 1 a joint as the brain's (action_deg a tick). After the
hit (--until handover: once the proactive brain starts) the reactive brain runs as before (--after still: the arm
stands still); the scripted aim correction is off (the IK takes its place). Prints and writes the held share with
measure's hand-over figures.

    python reports/gpu-2026-12-25-s53/ik_arm.py --seed 5 --throws 512 [--orient] [--iters 4] --json OUT.json
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np
import torch
from reach_oracle import FINGERS_UP_FRAME, PalmIK, catch_pipeline, flight, oracle_starts, report, solve, velocity_frame


class IKArm:
    """Stands in for the reactive brain in a TimingEnv (obs -> (env, 7) actions): the IK's step until the first palm
    hit, the brain's after."""

    def __init__(self, env, brain, point, orient: bool, iters: int, lead: float, horizon: float = 1.5,
                 polish: int = 2, until: str = "hit", after: str = "brain", frame=None):
        self.env, self.brain, self.iters, self.polish, self.point = env, brain, iters, polish, point
        self.until, self.after = until, after
        self.ik = PalmIK(env.reactive_env, env.num_envs, point, orient=orient, frame=frame)
        self.ts = torch.linspace(0.0, horizon, int(round(horizon / 0.02)) + 1)
        self.late = self.ts >= lead  # meet the object no sooner than `lead` s from now
        self.q_goal = None

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        re = self.env.reactive_env
        act = self.brain(obs)
        if self.q_goal is None:  # the first tick: the oracle's whole solve from its starts
            self.q_goal = solve(re, oracle_starts(re, 0), self.point, self.ik.frame)["q"]
        path, vel = flight(re, self.ts)
        self.q_goal = self.ik.steps(self.q_goal, path, vel, self.ts, self.late, self.iters, self.polish)
        step = ((self.q_goal - re.q) / math.radians(re.cfg.action_deg)).clamp(-1.0, 1.0)
        done = self.env.palm_hit if self.until == "hit" else self.env.pro_on
        return torch.where(done[:, None], act if self.after == "brain" else torch.zeros_like(act), step)


def brain_frame(banks: list[str]) -> tuple[torch.Tensor, float]:
    """The held hand-overs' hand axes in velocity_frame of the object's velocity (rel_vel + palm_vel), averaged (the
    rotation nearest the sum), and the median angle [deg] of the hand-overs from it."""
    from warp_hand.envs.reactive import quat_matrix

    rel = []
    for f in banks:
        d = np.load(f)
        h = d["held"]
        v = torch.nn.functional.normalize(torch.tensor(d["rel_vel"][h] + d["palm_vel"][h]), dim=1)
        rel.append(velocity_frame(v).transpose(1, 2) @ quat_matrix(torch.tensor(d["wrist_rot"][h])))
    rel = torch.cat(rel)
    U, _, Vt = torch.linalg.svd(rel.sum(0))
    M = U @ torch.diag(torch.tensor([1.0, 1.0, float(torch.det(U @ Vt))])) @ Vt
    angle = torch.rad2deg(torch.acos(((torch.einsum("nij,ij->n", rel, M) - 1) / 2).clamp(-1, 1)))
    return M, float(angle.median())


def quartiles(x: np.ndarray) -> list[float]:
    x = x[~np.isnan(x)]
    return np.percentile(x, [25, 50, 75]).round(3).tolist() if len(x) else []


def main(argv=None) -> int:
    from warp_hand.envs.aim_assist import AIM_POINT
    from warp_hand.handover import measure

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--throws", type=int, default=512)
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--orient", action="store_true", help="the palm normal against the object's velocity as well")
    p.add_argument("--iters", type=int, default=4, help="IK rounds a tick, warm-started from the last tick's pose")
    p.add_argument("--lead", type=float, default=0.05, help="[s] the soonest meeting time from now")
    p.add_argument("--until", choices=("hit", "handover"), default="hit",
                   help="the IK runs the arm until the first palm hit or until the proactive brain starts")
    p.add_argument("--after", choices=("brain", "still"), default="brain",
                   help="then the reactive brain runs it, or it stands still")
    p.add_argument("--fingers-up", action="store_true", help="with --orient: the finger axis as near up as it can")
    p.add_argument("--brain-frame", nargs="*", default=None, metavar="BANK",
                   help="with --orient: the hand's axes as the held hand-overs of these banks have them against the "
                        "object's velocity, on average (default banks: session 51's four)")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    env, reactive, meta = catch_pipeline(a.throws, a.seed, correction=False)
    frame = FINGERS_UP_FRAME if a.fingers_up else None
    spread = None
    if a.brain_frame is not None:
        banks = a.brain_frame or [f"assets/handover/pipeline_s45_s{s}.npz" for s in (60, 61, 62, 63)]
        frame, spread = brain_frame(banks)
    env.reactive = IKArm(env, reactive, AIM_POINT, a.orient, a.iters, a.lead, until=a.until, after=a.after,
                         frame=frame)
    m = measure(env, meta)
    held = m["held"].astype(bool)
    out = {"seed": a.seed, "throws": a.throws, "orient": a.orient, "iters": a.iters, "lead": a.lead,
           "until": a.until, "after": a.after, "fingers_up": a.fingers_up,
           "brain_frame": frame.tolist() if a.brain_frame is not None else None, "brain_frame_spread_deg": spread,
           "held": float(held.mean()), "held_count": int(held.sum()),
           "held_by_shape": {s: float(held[m["shape"] == i].mean()) for i, s in
                             enumerate(("sphere", "cube", "capsule", "prism"))},
           "no_path": int(np.isnan(m["aim_offset_m"]).sum()),
           "aim_offset_m_quartiles": quartiles(m["aim_offset_m"]),
           "approach_deg_quartiles": quartiles(m["approach_deg"]),
           "rel_speed_m_s_quartiles": quartiles(m["rel_speed_m_s"]),
           "palm_up_quartiles": quartiles(m["palm_up"]), "fingers_up_quartiles": quartiles(m["fingers_up"]),
           "along_palm": {d: float((m["along_palm"] == d).mean()) for d in sorted(set(m["along_palm"]) - {""})}}
    return report(out, a.json)


if __name__ == "__main__":
    sys.exit(main())
