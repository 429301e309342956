"""Session 53: could the arm have met the throws the pipeline misses? An inverse-kinematics oracle beside one run of
the whole pipeline (as `catch` runs it: the shipped brains, the aim correction on; CPU), per throw.

For each throw's whole ballistic path (from its start, 2 s, 10 ms apart) a damped least-squares solve over the 7 arm
angles, inside their limits, from 4 starts (the throw's start pose, the limits' middle, 2 random poses), brings the
correction's aim point (AIM_POINT on the palm) onto the path and the palm's normal against the object's velocity
there (residual: the aim point to the path's nearest point [m], and 0.1 x (-v_hat - normal)). A throw is met by the
oracle where a solution puts the point within 3 cm of the path with the palm at most 45 degrees off head-on (the
recorded hand-overs are held 81-82% at 25-45 degrees, 34% at 65-90: TRAINING.md session 51) at a point the object
reaches 0.15 s or more after the throw starts; in time where, besides, the arm at action_deg a tick per joint gets
there from its start pose by then. The pipeline's outcome per throw is warp_hand.handover.measure's, so the script
splits its misses into those the oracle meets and those it cannot, and checks itself on the held throws (the oracle
must meet nearly all of them).

    python reports/gpu-2026-12-25-s53/reach_oracle.py --seed 5 --throws 512 --json OUT.json
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np
import torch
import warp as wp

POS_TOL, ANGLE_TOL, MIN_T = 0.03, 60.0, 0.15
RANDOM_STARTS = 6
DAMPING, ORIENT_DAMPING, ITERS, POLISH, EPS = 0.02, 0.1, 80, 20, 1e-3
FINGERS_UP_FRAME = torch.tensor([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
"""PalmIK's frame for the palm normal against the velocity and the finger axis as near world up as that allows
(velocity_frame's first two axes)."""


def second_task(Jp: torch.Tensor, Jp_inv: torch.Tensor, Jo: torch.Tensor, r: torch.Tensor) -> torch.Tensor:
    """The damped least-squares step (m, 7, 1) towards residual r (m, k, 1) of task Jo (m, k, 7) in the null space
    of the first task Jp (m, 3, 7; Jp_inv its damped pseudo-inverse)."""
    JoN = Jo @ (torch.eye(7) - Jp_inv @ Jp)
    return JoN.transpose(1, 2) @ torch.linalg.solve(
        JoN @ JoN.transpose(1, 2) + ORIENT_DAMPING ** 2 * torch.eye(Jo.shape[1]), r)


def pinv_first(Jp: torch.Tensor) -> torch.Tensor:
    """The damped pseudo-inverse (m, 7, 3) of the aim point's Jacobian Jp (m, 3, 7)."""
    return Jp.transpose(1, 2) @ torch.linalg.inv(Jp @ Jp.transpose(1, 2) + DAMPING ** 2 * torch.eye(3))


class PalmIK:
    """Batched task-priority IK of the arm for m rows: the aim point (AIM_POINT on the palm) onto a sampled path
    (m, T, 3; velocities vel, sample times ts (T,), usable samples `late` (T,)), the palm normal against the
    velocity there in what that leaves free (orient=False: the aim point alone; frame, a (3, 3) rotation: the hand's
    axes as that rotation of velocity_frame's, normal and finger axis both, e.g. FINGERS_UP_FRAME, as the brain's
    hand-overs mostly come: fingers up, the object moving towards the wrist)."""

    def __init__(self, re, m: int, point, orient: bool = True, frame=None):
        from warp_hand.arm import ArmFK

        self.re, self.m, self.orient, self.frame = re, m, orient, frame
        self.fk = ArmFK(re.arm, m * 8, re.wp_device)
        self.local = re.palm_centre + torch.tensor([*point, 0.0])
        self.nudges = torch.cat([torch.zeros(1, 7), torch.eye(7) * EPS])
        self.rows = torch.arange(m)

    def pose(self, q: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """The aim point, palm normal and finger axis at q and at q + EPS along each angle: (m, 8, 3) each."""
        from warp_hand.envs.reactive import quat_matrix

        m = self.m
        qs = (q[:, None] + self.nudges).reshape(m * 8, 7).contiguous()
        pos, rot = self.fk(wp.from_torch(qs))
        R = quat_matrix(wp.to_torch(rot))
        aim = wp.to_torch(pos) + (R @ self.local[:, None])[..., 0]
        return aim.reshape(m, 8, 3), R[:, :, 2].reshape(m, 8, 3), R[:, :, 1].reshape(m, 8, 3)

    def jacobians(self, q: torch.Tensor):
        """At q: the aim point, palm normal and finger axis (m, 3) and their Jacobians (m, 3, 7), by pose's nudges."""
        axes = self.pose(q)
        return [x[:, 0] for x in axes], [((x[:, 1:] - x[:, :1]) / EPS).transpose(1, 2) for x in axes]

    def meet(self, aim, path, vel, ts, late):
        """The path's point nearest the aim point (m, 3) among the usable samples, the unit velocity there and its
        time from the path's start."""
        from warp_hand.envs.reactive import nearest_on_segments

        near, t = nearest_on_segments(path, aim)
        d = (near - aim[:, None]).norm(dim=-1)
        d = torch.where(late[1:][None], d, torch.inf)
        k = d.argmin(dim=1)
        vhat = torch.nn.functional.normalize(vel[self.rows, k], dim=1)
        return near[self.rows, k], vhat, ts[k] + t[self.rows, k] * (ts[1] - ts[0])

    def steps(self, q, path, vel, ts, late, iters: int, polish: int = 0) -> torch.Tensor:
        """iters task-priority rounds from q (m, 7), then `polish` rounds of the aim point alone (a joint limit can
        leave the two tasks in a tug); the angles, clamped to the limits each round."""
        re = self.re
        for i in range(iters + polish):
            (aim, nrm, fing), (Jp, Jo, Jf) = self.jacobians(q)
            near, vhat, _ = self.meet(aim, path, vel, ts, late)
            rp, ro = (near - aim)[..., None], (-vhat - nrm)[..., None]
            if self.frame is not None:  # the normal and the finger axis of velocity_frame(vhat) @ frame
                want = velocity_frame(vhat) @ self.frame
                ro = torch.cat([(want[:, :, 2] - nrm)[..., None], (want[:, :, 1] - fing)[..., None]], 1)
                Jo = torch.cat([Jo, Jf], dim=1)
            Jp_inv = pinv_first(Jp)
            dq = Jp_inv @ rp
            if self.orient and i < iters:
                dq = dq + second_task(Jp, Jp_inv, Jo, ro - Jo @ dq)
            q = torch.minimum(torch.maximum(q + dq[..., 0].clamp(-0.2, 0.2), re.qmin), re.qmax)
        return q

    def judge(self, q, path, vel, ts, late):
        """At q: the aim point's distance to the path [m], the palm's angle off head-on there [deg], the time."""
        aim, nrm, _ = self.pose(q)
        near, vhat, t_meet = self.meet(aim[:, 0], path, vel, ts, late)
        angle = torch.rad2deg(torch.acos((-vhat * nrm[:, 0]).sum(1).clamp(-1, 1)))
        return (near - aim[:, 0]).norm(dim=1), angle, t_meet


def velocity_frame(vhat: torch.Tensor) -> torch.Tensor:
    """(n, 3, 3): columns -vhat (towards where the object comes from), world up made normal to it, their cross."""
    e1 = -vhat
    up = torch.tensor([0.0, 1.0, 0.0]).expand_as(e1)
    e2 = torch.nn.functional.normalize(up - (up * e1).sum(1, keepdim=True) * e1, dim=1)
    return torch.stack([e1, e2, torch.cross(e1, e2, dim=1)], dim=2)


def flight(re, ts: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """The object's positions (ReactiveEnv.ballistic) and velocities (n, T, 3) at times ts (T,) from now."""
    return re.ballistic(ts), re.obj_vel[:, None] + re.g * ts[:, None]


def oracle_starts(re, seed: int) -> torch.Tensor:
    """The solve's starts (S, n, 7): the arm's angles now, the limits' middle and RANDOM_STARTS random poses."""
    n = re.num_envs
    g = torch.Generator().manual_seed(seed)
    rand = re.qmin + (re.qmax - re.qmin) * torch.rand(RANDOM_STARTS, n, 7, generator=g)
    return torch.cat([re.q[None], ((re.qmin + re.qmax) / 2).expand(1, n, 7), rand])


def solve(re, q_starts: torch.Tensor, point, frame=None) -> dict[str, torch.Tensor]:
    """The oracle's solve for the n throws of re from where their objects are now, from S starts each (q_starts:
    (S, n, 7)): per throw the best start's aim error [m], angle off head-on [deg], meeting time [s] and angles."""
    S, n, _ = q_starts.shape
    ts = torch.linspace(0.0, 2.0, 201)
    path, vel = flight(re, ts)
    path, vel = path.repeat(S, 1, 1), vel.repeat(S, 1, 1)
    late = ts >= MIN_T  # the meeting point: not the throw's first MIN_T s
    ik = PalmIK(re, S * n, point, frame=frame)
    q = ik.steps(q_starts.reshape(S * n, 7).clone(), path, vel, ts, late, ITERS, POLISH)
    err, angle, t_meet = ik.judge(q, path, vel, ts, late)
    ticks = ((q - q_starts[0].repeat(S, 1)).abs().max(dim=1).values / math.radians(re.cfg.action_deg)).ceil()
    ok = (err <= POS_TOL) & (angle <= ANGLE_TOL)
    score = torch.where(ok, ticks, 1e6 + err / POS_TOL + angle / ANGLE_TOL)  # met: the one the arm reaches soonest
    best = score.reshape(S, n).argmin(dim=0)
    pick = lambda x: x.reshape(S, n, *x.shape[1:])[best, torch.arange(n)]  # noqa: E731
    return {"err": pick(err), "angle": pick(angle), "t_meet": pick(t_meet), "ticks": pick(ticks), "q": pick(q)}


def catch_pipeline(throws: int, seed: int, correction: bool = True):
    """The whole pipeline as `catch` runs it on the CPU (the shipped brains; the scripted aim correction on, or off):
    (TimingEnv, its reactive brain, its meta brain)."""
    from warp_hand.aim_gain import DEFAULT_AIM_DEADBAND, DEFAULT_AIM_GAIN
    from warp_hand.catching import catching_config
    from warp_hand.envs.timing import TimingEnv
    from warp_hand.policies import load_brains

    reactive, proactive, meta = load_brains(None, "soft", "trained", "trained", seed, None)
    timing = catching_config(meta, hand="soft", seed=seed, aim_gain=DEFAULT_AIM_GAIN if correction else 0.0,
                             aim_deadband=DEFAULT_AIM_DEADBAND)
    return TimingEnv(throws, reactive, proactive, "cpu", timing), reactive, meta


def report(out: dict, path: str | None) -> int:
    """Prints the figures a line each and writes them as JSON to path (None: not); 0, main's exit status."""
    for k, v in out.items():
        print(f"{k}: {v}")
    if path:
        with open(path, "w") as f:
            json.dump(out, f, indent=1)
    return 0


def share(mask: np.ndarray, of: np.ndarray) -> dict:
    return {"throws": int(of.sum()), "share": float(mask[of].mean()) if of.any() else None}


def main(argv=None) -> int:
    from warp_hand.envs.aim_assist import AIM_POINT
    from warp_hand.handover import measure

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--throws", type=int, default=512)
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    env, _, meta = catch_pipeline(a.throws, a.seed)
    o = solve(env.reactive_env, oracle_starts(env.reactive_env, a.seed), AIM_POINT)  # before measure moves them
    m = measure(env, meta)
    held = m["held"].astype(bool)
    off = m["aim_offset_m"]
    met = ((o["err"] <= POS_TOL) & (o["angle"] <= ANGLE_TOL)).numpy()
    in_time = met & (o["ticks"] * env.tick <= o["t_meet"]).numpy()
    pos_only = (o["err"] <= POS_TOL).numpy()
    arm_miss = ~held & (np.isnan(off) | (off >= 0.11))
    out = {"seed": a.seed, "throws": a.throws, "held": float(held.mean()), "tick_s": env.tick,
           "oracle_met": float(met.mean()), "oracle_in_time": float(in_time.mean()),
           "oracle_position_only": float(pos_only.mean()),
           "held_throws_met": share(met, held), "held_throws_in_time": share(in_time, held),
           "arm_misses_met": share(met, arm_miss), "arm_misses_in_time": share(in_time, arm_miss),
           "arm_misses_position_only": share(pos_only, arm_miss),
           "other_misses_met": share(met, ~held & ~arm_miss),
           "unmet_throws_held": share(held, ~met),
           "err_cm_quartiles_unmet": np.percentile(100 * o["err"].numpy()[~met], [25, 50, 75]).round(1).tolist()
           if (~met).any() else None,
           "angle_deg_quartiles_unmet": np.percentile(o["angle"].numpy()[~met], [25, 50, 75]).round(1).tolist()
           if (~met).any() else None}
    # the hand-over's approach (measure's: against the velocity relative to the palm) of the held throws and of the
    # arm's misses: are those misses grazing arrivals (a path near the palm but along its plane)?
    for name, sel in (("held", held), ("arm_misses", arm_miss)):
        ang = m["approach_deg"][sel]
        ang = ang[~np.isnan(ang)]
        out[f"approach_deg_quartiles_{name}"] = np.percentile(ang, [25, 50, 75]).round(1).tolist() if len(ang) else None
        out[f"approach_over_70_deg_{name}"] = float((ang > 70).mean()) if len(ang) else None
    return report(out, a.json)


if __name__ == "__main__":
    sys.exit(main())
