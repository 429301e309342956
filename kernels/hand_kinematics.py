"""Forward kinematics of the finger chains over (env, chain).

A chain is a serial list of hinge links (one link per DOF); a multi-DOF joint is several links
at one point, the bone attached to its last link. Joint velocities are relative to the
kinematic wrist, whose origin moves with wrist_vel and turns with wrist_omega.
"""
import warp as wp

from .geometry import world_inertia


@wp.func
def write_body(e: int, b: int, p: wp.vec3, R: wp.quat, v_p: wp.vec3, w: wp.vec3,
               body_com: wp.array(dtype=wp.vec3), body_inertia: wp.array(dtype=wp.vec3),
               body_pos_out: wp.array2d(dtype=wp.vec3), body_rot_out: wp.array2d(dtype=wp.quat),
               body_com_out: wp.array2d(dtype=wp.vec3), body_vel_out: wp.array2d(dtype=wp.vec3),
               body_omega_out: wp.array2d(dtype=wp.vec3), body_inertia_out: wp.array2d(dtype=wp.mat33)):
    com = p + wp.quat_rotate(R, body_com[b])
    body_pos_out[e, b] = p
    body_rot_out[e, b] = R
    body_com_out[e, b] = com
    body_vel_out[e, b] = v_p + wp.cross(w, com - p)
    body_omega_out[e, b] = w
    body_inertia_out[e, b] = world_inertia(R, body_inertia[b])


@wp.kernel
def hand_kinematics(
    # model
    chain_start: wp.array(dtype=int),
    chain_len: wp.array(dtype=int),
    chain_root_body: wp.array(dtype=int),
    link_offset: wp.array(dtype=wp.vec3),
    link_rest_rot: wp.array(dtype=wp.quat),
    link_axis: wp.array(dtype=wp.vec3),
    link_body: wp.array(dtype=int),
    body_fixed_pos: wp.array(dtype=wp.vec3),
    body_fixed_rot: wp.array(dtype=wp.quat),
    body_com: wp.array(dtype=wp.vec3),
    body_inertia: wp.array(dtype=wp.vec3),
    # state in
    q_in: wp.array2d(dtype=float),
    qd_in: wp.array2d(dtype=float),
    wrist_pos_in: wp.array(dtype=wp.vec3),
    wrist_rot_in: wp.array(dtype=wp.quat),
    wrist_vel_in: wp.array(dtype=wp.vec3),
    wrist_omega_in: wp.array(dtype=wp.vec3),
    # out
    link_pos_out: wp.array2d(dtype=wp.vec3),
    link_axis_out: wp.array2d(dtype=wp.vec3),
    link_omega_out: wp.array2d(dtype=wp.vec3),
    body_pos_out: wp.array2d(dtype=wp.vec3),
    body_rot_out: wp.array2d(dtype=wp.quat),
    body_com_out: wp.array2d(dtype=wp.vec3),
    body_vel_out: wp.array2d(dtype=wp.vec3),
    body_omega_out: wp.array2d(dtype=wp.vec3),
    body_inertia_out: wp.array2d(dtype=wp.mat33),
):
    e, c = wp.tid()
    p0 = wrist_pos_in[e]
    p = p0
    R = wrist_rot_in[e]
    w = wrist_omega_in[e]
    v = wrist_vel_in[e]  # velocity of the point p
    rb = chain_root_body[c]
    if rb >= 0:
        p = p0 + wp.quat_rotate(R, body_fixed_pos[rb])
        R = R * body_fixed_rot[rb]
        v = v + wp.cross(w, p - p0)
        write_body(e, rb, p, R, v, w, body_com, body_inertia, body_pos_out, body_rot_out, body_com_out,
                   body_vel_out, body_omega_out, body_inertia_out)
    s = chain_start[c]
    for k in range(chain_len[c]):
        l = s + k
        pk = p + wp.quat_rotate(R, link_offset[l])
        v = v + wp.cross(w, pk - p)
        Rr = R * link_rest_rot[l]
        a = wp.quat_rotate(Rr, link_axis[l])
        R = Rr * wp.quat_from_axis_angle(link_axis[l], q_in[e, l])
        w = w + a * qd_in[e, l]
        p = pk
        link_pos_out[e, l] = p
        link_axis_out[e, l] = a
        link_omega_out[e, l] = w
        b = link_body[l]
        if b >= 0:
            write_body(e, b, p, R, v, w, body_com, body_inertia, body_pos_out, body_rot_out, body_com_out,
                       body_vel_out, body_omega_out, body_inertia_out)
