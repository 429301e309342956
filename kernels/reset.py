"""Reset of a subset of envs (mask), leaving the others untouched."""
import warp as wp


@wp.kernel
def reset_envs(
    mask: wp.array(dtype=int),
    q0: wp.array2d(dtype=float),
    wrist_pos0: wp.array(dtype=wp.vec3),
    wrist_rot0: wp.array(dtype=wp.quat),
    obj_pos0: wp.array(dtype=wp.vec3),
    obj_rot0: wp.array(dtype=wp.quat),
    obj_vel0: wp.array(dtype=wp.vec3),
    obj_omega0: wp.array(dtype=wp.vec3),
    q_out: wp.array2d(dtype=float),
    qd_out: wp.array2d(dtype=float),
    q_target_out: wp.array2d(dtype=float),
    wrist_pos_out: wp.array(dtype=wp.vec3),
    wrist_rot_out: wp.array(dtype=wp.quat),
    wrist_vel_out: wp.array(dtype=wp.vec3),
    wrist_omega_out: wp.array(dtype=wp.vec3),
    wrist_vel_cmd_out: wp.array(dtype=wp.vec3),
    wrist_omega_cmd_out: wp.array(dtype=wp.vec3),
    obj_pos_out: wp.array(dtype=wp.vec3),
    obj_rot_out: wp.array(dtype=wp.quat),
    obj_vel_out: wp.array(dtype=wp.vec3),
    obj_omega_out: wp.array(dtype=wp.vec3),
    touch_seen_out: wp.array2d(dtype=float),
):
    e, l = wp.tid()
    if mask[e] == 0:
        return
    q_out[e, l] = q0[e, l]
    qd_out[e, l] = 0.0
    q_target_out[e, l] = q0[e, l]
    if l == 0:
        wrist_pos_out[e] = wrist_pos0[e]
        wrist_rot_out[e] = wrist_rot0[e]
        wrist_vel_out[e] = wp.vec3()
        wrist_omega_out[e] = wp.vec3()
        wrist_vel_cmd_out[e] = wp.vec3()
        wrist_omega_cmd_out[e] = wp.vec3()
        obj_pos_out[e] = obj_pos0[e]
        obj_rot_out[e] = obj_rot0[e]
        obj_vel_out[e] = obj_vel0[e]
        obj_omega_out[e] = obj_omega0[e]
        for k in range(touch_seen_out.shape[1]):  # a new episode has touched nothing yet (the sensors' latch)
            touch_seen_out[e, k] = 0.0
