"""Forward kinematics of the kinematic 7-DOF arm (Table 4.2) over env.

The chain is shoulder (3 hinges) -> elbow (2) -> wrist (2); link offsets, axes and the
rotation from the forearm frame to the hand frame come from assets/arm.json. The output is the
pose of the hand (wrist) frame of assets/hand.json in the world.
"""
import warp as wp


@wp.kernel
def arm_fk(
    # model
    shoulder_pos: wp.vec3,
    dof_offset: wp.array(dtype=wp.vec3),
    dof_pre_rot: wp.array(dtype=wp.quat),
    dof_axis: wp.array(dtype=wp.vec3),
    num_dofs: int,
    # state in
    arm_q_in: wp.array2d(dtype=float),
    # out
    wrist_pos_out: wp.array(dtype=wp.vec3),
    wrist_rot_out: wp.array(dtype=wp.quat),
):
    """arm_q_in: joint angles [rad], shape (env, 7); dof_offset: position of the DOF's joint in
    the previous frame [m] (zero within a joint); dof_pre_rot: fixed rotation before the DOF."""
    e = wp.tid()
    p = shoulder_pos
    R = wp.quat_identity()
    for k in range(num_dofs):
        p = p + wp.quat_rotate(R, dof_offset[k])
        R = R * dof_pre_rot[k] * wp.quat_from_axis_angle(dof_axis[k], arm_q_in[e, k])
    wrist_pos_out[e] = p
    wrist_rot_out[e] = R
