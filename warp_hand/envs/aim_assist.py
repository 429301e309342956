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
                 damping: float = 0.02, eps: float = 1e-3, deadband: float = 0.0):
        self.env, self.gain, self.horizon, self.eps = env, gain, horizon, eps
        self.deadband = deadband
        """[m]: only the part of the aim error beyond this is corrected (0: all of it)."""
        self.fk = ArmFK(env.arm, env.num_envs * 8, env.wp_device)
        self.local = env.palm_centre + torch.tensor([*point, 0.0], device=env.device)
        self.nudges = torch.cat([torch.zeros(1, 7), torch.eye(7) * eps]).to(env.device)  # (8, 7)
        self.ts = torch.linspace(0.0, horizon, 25, device=env.device)
        self.damp = damping ** 2 * torch.eye(3, device=env.device)  # the damped least squares' damping^2 I

    def aim_points(self, q: torch.Tensor) -> torch.Tensor:
        """The aim point in the world at q and at q + eps along each angle: (env, 8, 3)."""
        n = q.shape[0]
        qs = (q[:, None] + self.nudges).reshape(n * 8, 7).contiguous()
        pos, rot = self.fk(wp.from_torch(qs))
        pos, R = wp.to_torch(pos), quat_matrix(wp.to_torch(rot))
        return (pos + (R @ self.local[:, None])[..., 0]).reshape(n, 8, 3)

    def path_error(self, aim: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """From the aim point (env, 3) to the nearest point of the object's next `horizon` s of flight (env, 3),
        and whether that point lies ahead (env,): not the path's start or end."""
        ts = self.ts
        near, t = nearest_on_segments(self.env.ballistic(ts), aim)
        k = (near - aim[:, None]).norm(dim=-1).argmin(dim=1)
        rows = torch.arange(len(k), device=k.device)
        ahead = (ts[k] + t[rows, k] * (ts[1] - ts[0]) > 1e-3) & (k < len(ts) - 2)
        return near[rows, k] - aim, ahead

    def correction(self, mask: torch.Tensor) -> torch.Tensor:
        pts = self.aim_points(self.env.q)
        err, ahead = self.path_error(pts[:, 0])
        if self.deadband > 0:
            size = err.norm(dim=1, keepdim=True)
            err = err * (1.0 - self.deadband / size.clamp(min=1e-9)).clamp(min=0.0)
        J = ((pts[:, 1:] - pts[:, :1]) / self.eps).transpose(1, 2)  # (env, 3, 7)
        JJt = J @ J.transpose(1, 2) + self.damp
        dq = (J.transpose(1, 2) @ solve_spd(JJt, err[..., None]))[..., 0] * self.gain
        return dq / math.radians(self.env.cfg.action_deg) * (mask & ahead)[:, None]
