"""A hand-written aim for the arm's last ticks before a catch: move the palm within its own plane so that the
object's path meets the palm centre, keeping the palm's orientation and its motion along the normal.

The reactive brain puts the palm in the object's way, but its hits land a median 5 cm off the palm centre and
17% of the pipeline's hand-overs pass the still fingers without touching an inside sensor (TRAINING.md, session
36). This aim acts on top of the brain's arm action, within the same arm-speed limit (action_deg per tick per
DOF): the brain's step is taken first, then the in-plane miss of the object's straight path relative to the
palm (the plane at the object's bounding radius, so where it would touch) is removed by a damped least-squares
step of the 7 arm angles through the palm's 6x7 Jacobian (position and orientation, by finite differences of
the batched arm kinematics), the summed step clamped per DOF.
"""
from __future__ import annotations

import math

import torch
import warp as wp

from .arm import ArmFK


def _vee(M: torch.Tensor) -> torch.Tensor:
    """The rotation vector of a near-identity rotation matrix's skew part (..., 3, 3) -> (..., 3)."""
    return 0.5 * torch.stack([M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0],
                              M[..., 1, 0] - M[..., 0, 1]], -1)


class PalmAim:
    """Aim steps for a ReactiveEnv's arm (its ArmSpec, palm centre and object radii), batched over its envs."""

    def __init__(self, reactive_env, distance: float = 0.4, gain: float = 1.0, rot_weight: float = 0.3,
                 damping: float = 1e-4, eps: float = 1e-3):
        from .envs.reactive import quat_matrix

        self.env, self.distance, self.gain = reactive_env, distance, gain
        self.rot_weight, self.damping, self.eps = rot_weight, damping, eps
        self._quat_matrix = quat_matrix
        n = reactive_env.num_envs
        self._fk = ArmFK(reactive_env.arm, 8 * n, reactive_env.wp_device)
        self._q8 = torch.zeros(8 * n, 7, device=reactive_env.device)
        self._q8_wp = wp.from_torch(self._q8)

    def _palm_poses(self, q: torch.Tensor):
        """Palm centres (8, env, 3) and wrist rotations (8, env, 3, 3) at q (env, 7) and at q + eps along each DOF."""
        n = q.shape[0]
        q8 = self._q8.view(8, n, 7)
        q8[:] = q
        idx = torch.arange(7, device=q.device)
        q8[1 + idx, :, idx] += self.eps
        pos, rot = self._fk(self._q8_wp)
        R = self._quat_matrix(wp.to_torch(rot)).view(8, n, 3, 3)
        palm = wp.to_torch(pos).view(8, n, 3) + (R @ self.env.palm_centre[:, None])[..., 0]
        return palm, R

    def step(self, q: torch.Tensor, palm_before: torch.Tensor, tick: float) -> torch.Tensor:
        """The aim's angle step (env, 7) [rad] at the arm angles q (env, 7) the brain's step has reached, for the
        env's current object; palm_before (env, 3) is the palm centre before the brain's step, so that the
        object's path is taken relative to the moving palm. Zero where the object is farther than `distance`
        from the palm, its path does not come at the palm's front, or it already lies within its radius of it."""
        e = self.env
        palm, R = self._palm_poses(q)
        p0, R0 = palm[0], R[0]
        v_rel = e.obj_vel - (p0 - palm_before) / tick
        local = ((e.obj_pos - p0)[:, None] @ R0)[:, 0]
        vloc = (v_rel[:, None] @ R0)[:, 0]
        radius = e.obj_radius[e.shape]
        t = (local[:, 2] - radius) / (-vloc[:, 2]).clamp(min=1e-6)
        miss = local[:, :2] + vloc[:, :2] * t[:, None]
        active = (vloc[:, 2] < 0) & (local[:, 2] > radius) & ((e.obj_pos - p0).norm(dim=1) < self.distance)
        miss = miss * self.gain  # gain < 1: a share of the miss each tick, so the palm comes to rest on the path
        shift = R0[:, :, 0] * miss[:, :1] + R0[:, :, 1] * miss[:, 1:2]  # the palm moves to where the path meets
        Jp = ((palm[1:] - p0) / self.eps).permute(1, 2, 0)  # (env, 3, 7)
        Jw = (_vee(R[1:] @ R0.transpose(-1, -2)) / self.eps).permute(1, 2, 0)
        A = torch.cat([Jp, self.rot_weight * Jw], 1)  # (env, 6, 7)
        b = torch.cat([shift, torch.zeros_like(shift)], 1)
        AAt = A @ A.transpose(1, 2) + self.damping * torch.eye(6, device=q.device)
        dq = (A.transpose(1, 2) @ torch.linalg.solve(AAt, b[..., None]))[..., 0]
        return dq * active[:, None]


def combined_step(brain_dq: torch.Tensor, aim_dq: torch.Tensor, action_deg: float) -> torch.Tensor:
    """The brain's and the aim's angle steps together, each DOF within the arm's action_deg per tick: the aim's
    step is first scaled down as a whole (so it keeps its direction) to at most action_deg on any DOF."""
    lim = math.radians(action_deg)
    scale = (lim / aim_dq.abs().max(dim=1, keepdim=True).values.clamp(min=1e-12)).clamp(max=1.0)
    return (brain_dq + aim_dq * scale).clamp(-lim, lim)
