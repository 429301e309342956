"""A scripted aim correction on top of the reactive brain (session 49; TimingConfig.aim_gain and aim_deadband, off by
default there; `warp-hand catch` and `warp-hand handover` run it, warp_hand.aim_gain's defaults).

The recorded hand-overs of the shipped brains are held most (85%) where the object's path crosses the palm 4-6 cm
from its centre, and 11-43% where it crosses 10 cm or more away (14% of them; TRAINING.md session 49). Each tick,
while the object is still coming, AimAssist adds to the reactive brain's actions a damped least-squares step of the 7
arm angles that moves a palm point (AIM_POINT) `gain` of the way to the object's predicted path (its closest approach
over the next `horizon` seconds of ballistic flight, the palm held still), or with a deadband `gain` of the part of
the miss beyond it: without one, small misses, where the soft brain expects its hand-overs, are moved too, and at gain
0.3 that holds fewer. With the 5 cm deadband the correction leaves every path within 5 cm of the point alone and
moves the others towards that ball's edge, so the point is its centre: session 49 took (+3, +3) cm, where the hand-overs
are held most; session 50's GPU sweep found (+1, +1) cm holds more (+0.95 points on 12 held-out seeds, each ahead;
TRAINING.md session 50): a path within 5 cm of it passes within 6.4 cm of the palm centre. The Jacobian
is by finite differences through the arm's forward kinematics (the angles and 7 nudges of them, one batched FK launch
of 8 x envs).
"""
from __future__ import annotations

import math

import torch
import warp as wp

from ..arm import ArmFK
from .reactive import ReactiveEnv, nearest_on_segments, quat_matrix

AIM_POINT = (0.01, 0.01)
"""The palm point [m] (x across the palm, y towards the fingers, from its centre) the correction brings to the path
(session 50; (0.03, 0.03) in session 49)."""


def solve_spd(A: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """A^-1 b for a batch of symmetric positive definite A (J J^T + damping^2 I is one): torch.linalg.solve_ex
    without its error check, which on CUDA would read the solver's status back to the host every tick (session 50)."""
    return torch.linalg.solve_ex(A, b, check_errors=False)[0]


class AimAssist:
    """correction(mask) -> (env, 7): the step of the reactive environment's arm angles, in action units
    (ReactiveConfig.action_deg a unit), that moves the aim point `gain` of the way to the path; 0 where mask is
    off or the path's closest approach is not ahead."""

    def __init__(self, env: ReactiveEnv, gain: float, horizon: float = 0.6, point: tuple[float, float] = AIM_POINT,
                 damping: float = 0.02, eps: float = 1e-3, deadband: float = 0.0, tilt_gain: float = 0.0,
                 tilt_deadband_deg: float = 40.0, tilt_weight: float = 0.1, tilt_window: float = 10.0,
                 tilt_max_deg: float = 180.0, max_step: float = 0.0):
        self.env, self.gain, self.horizon, self.eps = env, gain, horizon, eps
        self.deadband = deadband
        """[m]: only the part of the aim error beyond this is corrected (0: all of it)."""
        self.tilt_gain, self.tilt_weight = tilt_gain, tilt_weight
        """Session 51 (0: off): the share of the tilt error (the angle between the palm normal and the object's
        incoming direction at its closest approach, beyond tilt_deadband_deg) removed a tick, together with the aim
        error in one damped least-squares step; tilt_weight [m/rad] weighs a radian of it against a metre of aim."""
        self.tilt_deadband = math.radians(tilt_deadband_deg)
        self.max_step = max_step
        """Session 51 (0: off): the step scaled down as a whole where its largest joint exceeds this many action
        units (the pipeline clamps each joint to 1 unit a tick, which would turn the step's direction)."""
        self.tilt_window, self.tilt_max = tilt_window, math.radians(tilt_max_deg)
        """The tilt acts only while the closest approach is under tilt_window s away, by at most tilt_max a tick."""
        self.fk = ArmFK(env.arm, env.num_envs * 8, env.wp_device)
        self.local = env.palm_centre + torch.tensor([*point, 0.0], device=env.device)
        self.nudges = torch.cat([torch.zeros(1, 7), torch.eye(7) * eps]).to(env.device)  # (8, 7)
        self.ts = torch.linspace(0.0, horizon, 25, device=env.device)
        self.damp = damping ** 2 * torch.eye(6 if tilt_gain > 0 else 3, device=env.device)  # damping^2 I

    def frames(self, q: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The aim point and the palm normal in the world at q and at q + eps along each angle: (env, 8, 3) each."""
        n = q.shape[0]
        qs = (q[:, None] + self.nudges).reshape(n * 8, 7).contiguous()
        pos, rot = self.fk(wp.from_torch(qs))
        pos, R = wp.to_torch(pos), quat_matrix(wp.to_torch(rot))
        return (pos + (R @ self.local[:, None])[..., 0]).reshape(n, 8, 3), R[:, :, 2].reshape(n, 8, 3)

    def aim_points(self, q: torch.Tensor) -> torch.Tensor:
        """The aim point in the world at q and at q + eps along each angle: (env, 8, 3)."""
        return self.frames(q)[0]

    def path_error(self, aim: torch.Tensor, with_time: bool = False):
        """From the aim point (env, 3) to the nearest point of the object's next `horizon` s of flight (env, 3),
        and whether that point lies ahead (env,): not the path's start or end; with_time also its time [s] (env,)."""
        ts = self.ts
        near, t = nearest_on_segments(self.env.ballistic(ts), aim)
        k = (near - aim[:, None]).norm(dim=-1).argmin(dim=1)
        rows = torch.arange(len(k), device=k.device)
        when = ts[k] + t[rows, k] * (ts[1] - ts[0])
        ahead = (when > 1e-3) & (k < len(ts) - 2)
        return (near[rows, k] - aim, ahead, when) if with_time else (near[rows, k] - aim, ahead)

    def tilt_error(self, normal: torch.Tensor, when: torch.Tensor) -> torch.Tensor:
        """The change of the palm normal (env, 3) that turns it tilt_gain of the way past tilt_deadband towards
        head-on: against the object's velocity `when` s from now (its closest approach), to first order."""
        v = self.env.obj_vel + self.env.g * when[:, None]
        want = -v / v.norm(dim=1, keepdim=True).clamp(min=1e-9)
        angle = torch.acos((normal * want).sum(1).clamp(-1.0, 1.0))
        axis = torch.linalg.cross(normal, want)
        axis = axis / axis.norm(dim=1, keepdim=True).clamp(min=1e-9)
        turn = ((angle - self.tilt_deadband).clamp(min=0.0) * self.tilt_gain).clamp(max=self.tilt_max)
        turn = turn * (when < self.tilt_window)
        return torch.linalg.cross(axis, normal) * turn[:, None]

    def correction(self, mask: torch.Tensor) -> torch.Tensor:
        pts, normals = self.frames(self.env.q)
        err, ahead, when = self.path_error(pts[:, 0], with_time=True)
        if self.deadband > 0:
            size = err.norm(dim=1, keepdim=True)
            err = err * (1.0 - self.deadband / size.clamp(min=1e-9)).clamp(min=0.0)
        J = ((pts[:, 1:] - pts[:, :1]) / self.eps).transpose(1, 2)  # (env, 3, 7)
        if self.tilt_gain > 0:  # the aim step and the tilt step in one (session 51)
            w = self.tilt_weight
            Jn = ((normals[:, 1:] - normals[:, :1]) / self.eps).transpose(1, 2)
            J = torch.cat([J, w * Jn], dim=1)  # (env, 6, 7)
            err = torch.cat([err * self.gain, w * self.tilt_error(normals[:, 0], when)], dim=1)
            gain = 1.0
        else:
            gain = self.gain
        JJt = J @ J.transpose(1, 2) + self.damp
        dq = (J.transpose(1, 2) @ solve_spd(JJt, err[..., None]))[..., 0] * gain
        dq = dq / math.radians(self.env.cfg.action_deg)
        if self.max_step > 0:
            dq = dq * (self.max_step / dq.abs().amax(dim=1, keepdim=True).clamp(min=1e-9)).clamp(max=1.0)
        return dq * (mask & ahead)[:, None]
