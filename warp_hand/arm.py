"""The kinematic 7-DOF arm of Table 4.2 (assets/arm.json) and its forward kinematics."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import warp as wp

from warp_hand.kernels.arm import arm_fk

from .asset_files import load_json
from .rotations import quat_axis_angle, quat_from_matrix, quat_mul, quat_to_matrix


@dataclass
class ArmSpec:
    """Arm chain as arrays: one row per DOF (7). Offsets [m], limits [rad]."""

    names: list[str]
    shoulder_pos: np.ndarray
    head_pos: np.ndarray
    dof_offset: np.ndarray  # (7, 3) joint position in the previous frame (zero within a joint)
    dof_pre_rot: np.ndarray  # (7, 4) fixed rotation before the DOF (the forearm -> hand frame at the wrist)
    dof_axis: np.ndarray  # (7, 3) unit axis in the DOF's frame
    qmin: np.ndarray
    qmax: np.ndarray
    lengths: dict[str, float]

    @classmethod
    def load(cls, doc: dict | None = None) -> ArmSpec:
        doc = doc if doc is not None else load_json("arm.json")
        names, offs, pre, axes, lo, hi, lengths = [], [], [], [], [], [], {}
        for joint in doc["joints"]:
            lengths[joint["name"]] = float(joint["length"])
            rot = np.array([0.0, 0.0, 0.0, 1.0])
            if "hand_frame_columns" in joint:
                rot = quat_from_matrix(np.array(joint["hand_frame_columns"], dtype=float).T)
            for k, dof in enumerate(joint["dofs"]):
                names.append(dof["name"])
                offs.append(np.array(joint["pos"], float) if k == 0 else np.zeros(3))
                pre.append(rot if k == 0 else np.array([0.0, 0.0, 0.0, 1.0]))
                a = np.array(dof["axis"], float)
                axes.append(a / np.linalg.norm(a))
                lo.append(math.radians(dof["limit"][0]))
                hi.append(math.radians(dof["limit"][1]))
        if len(names) != 7:
            raise ValueError(f"arm.json must define 7 DOFs, found {len(names)}")
        return cls(names, np.array(doc["shoulder_pos"], float), np.array(doc["head_pos"], float), np.array(offs),
                   np.array(pre), np.array(axes), np.array(lo), np.array(hi), lengths)

    def fk(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Host forward kinematics: wrist (hand frame) position [m] and quaternion for angles q (7,) [rad]."""
        pos, rot = self.joint_frames(q)
        return pos[-1], rot[-1]

    def joint_frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World frames of the shoulder, elbow and wrist joints after their DOFs: positions (3, 3) [m] and
        quaternions (3, 4); the last is the hand frame that fk() returns."""
        p = self.shoulder_pos.copy()
        R = np.array([0.0, 0.0, 0.0, 1.0])
        pos, rot = [], []
        for k in range(7):
            if k > 0 and np.any(self.dof_offset[k]):
                pos.append(p.copy())
                rot.append(R.copy())
            p = p + quat_to_matrix(R) @ self.dof_offset[k]
            R = quat_mul(quat_mul(R, self.dof_pre_rot[k]), quat_axis_angle(self.dof_axis[k], q[k]))
        pos.append(p)
        rot.append(R)
        return np.array(pos), np.array(rot)


class ArmFK:
    """Batched arm forward kinematics on a Warp device: angles (env, 7) [rad] -> wrist pose (env,)."""

    def __init__(self, spec: ArmSpec, num_envs: int, device=None):
        self.spec = spec
        self.device = wp.get_device(device)
        f = np.float32
        self.dof_offset = wp.array(spec.dof_offset.astype(f), dtype=wp.vec3, device=self.device)
        self.dof_pre_rot = wp.array(spec.dof_pre_rot.astype(f), dtype=wp.quat, device=self.device)
        self.dof_axis = wp.array(spec.dof_axis.astype(f), dtype=wp.vec3, device=self.device)
        self.wrist_pos = wp.zeros(num_envs, dtype=wp.vec3, device=self.device)
        self.wrist_rot = wp.zeros(num_envs, dtype=wp.quat, device=self.device)
        self.num_envs = num_envs

    def __call__(self, arm_q: wp.array) -> tuple[wp.array, wp.array]:
        wp.launch(arm_fk, dim=self.num_envs,
                  inputs=[wp.vec3(*self.spec.shoulder_pos), self.dof_offset, self.dof_pre_rot, self.dof_axis, 7, arm_q],
                  outputs=[self.wrist_pos, self.wrist_rot], device=self.device)
        return self.wrist_pos, self.wrist_rot
