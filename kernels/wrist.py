"""The kinematic wrist (hand base) and the processing of PD targets.

The wrist follows the arm: each policy step sets a velocity command that reaches the target
pose at the end of the step (wrist_command); each substep moves the wrist with it (wrist_step).
The change of wrist velocity between substeps is the wrist acceleration that the finger dynamics
feel (kernels.hand_dynamics).
"""
import warp as wp

from .geometry import quat_integrate


@wp.kernel
def wrist_command(
    duration: float,
    wrist_pos_in: wp.array(dtype=wp.vec3),
    wrist_rot_in: wp.array(dtype=wp.quat),
    target_pos: wp.array(dtype=wp.vec3),
    target_rot: wp.array(dtype=wp.quat),
    vel_cmd_out: wp.array(dtype=wp.vec3),
    omega_cmd_out: wp.array(dtype=wp.vec3),
):
    e = wp.tid()
    vel_cmd_out[e] = (target_pos[e] - wrist_pos_in[e]) / duration
    dq = target_rot[e] * wp.quat_inverse(wrist_rot_in[e])
    if dq[3] < 0.0:
        dq = -dq
    xyz = wp.vec3(dq[0], dq[1], dq[2])
    sn = wp.length(xyz)
    if sn < 1.0e-9:
        omega_cmd_out[e] = xyz * (2.0 / duration)
    else:
        omega_cmd_out[e] = xyz * (2.0 * wp.atan2(sn, dq[3]) / (sn * duration))


@wp.kernel
def wrist_step(
    h: float,
    wrist_pos_in: wp.array(dtype=wp.vec3),
    wrist_rot_in: wp.array(dtype=wp.quat),
    vel_cmd: wp.array(dtype=wp.vec3),
    omega_cmd: wp.array(dtype=wp.vec3),
    wrist_pos_out: wp.array(dtype=wp.vec3),
    wrist_rot_out: wp.array(dtype=wp.quat),
    wrist_vel_out: wp.array(dtype=wp.vec3),
    wrist_omega_out: wp.array(dtype=wp.vec3),
):
    e = wp.tid()
    v = vel_cmd[e]
    w = omega_cmd[e]
    wrist_pos_out[e] = wrist_pos_in[e] + v * h
    wrist_rot_out[e] = quat_integrate(wrist_rot_in[e], w, h)
    wrist_vel_out[e] = v
    wrist_omega_out[e] = w


@wp.kernel
def process_targets(
    link_coupled_to: wp.array(dtype=int),
    link_coupling_ratio: wp.array(dtype=float),
    link_qmin: wp.array(dtype=float),
    link_qmax: wp.array(dtype=float),
    target_in: wp.array2d(dtype=float),
    target_out: wp.array2d(dtype=float),
):
    """PD targets [rad], shape (env, dof): DIP = ratio * PIP (Eq. 4.1), then clamped to the limits."""
    e, l = wp.tid()
    t = target_in[e, l]
    src = link_coupled_to[l]
    if src >= 0:
        t = link_coupling_ratio[l] * target_in[e, src]
    target_out[e, l] = wp.clamp(t, link_qmin[l], link_qmax[l])
