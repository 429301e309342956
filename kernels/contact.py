"""Bone-object contact detection over (env, bone).

Each bone is a capsule (segment from its joint along local +y, given radius). The nearest point
of the segment to the object is found on the object's signed distance (kernels.geometry), giving
one contact per bone: point, normal n (from the bone into the object, unit), penetration [m]
and the bone's velocity at the contact point. Forces are computed by kernels.object_body.
"""
import warp as wp

from .geometry import segment_closest_t, shape_sdf, shape_sdf_grad


@wp.kernel
def bone_object_contact(
    # model
    body_length: wp.array(dtype=float),
    body_radius: wp.array(dtype=float),
    obj_shape: wp.array(dtype=int),
    obj_size: wp.array(dtype=wp.vec3),
    # state in
    body_pos_in: wp.array2d(dtype=wp.vec3),
    body_rot_in: wp.array2d(dtype=wp.quat),
    body_com_in: wp.array2d(dtype=wp.vec3),
    body_vel_in: wp.array2d(dtype=wp.vec3),
    body_omega_in: wp.array2d(dtype=wp.vec3),
    obj_pos_in: wp.array(dtype=wp.vec3),
    obj_rot_in: wp.array(dtype=wp.quat),
    # out
    contact_point_out: wp.array2d(dtype=wp.vec3),
    contact_normal_out: wp.array2d(dtype=wp.vec3),
    contact_pen_out: wp.array2d(dtype=float),
    contact_bone_vel_out: wp.array2d(dtype=wp.vec3),
):
    e, b = wp.tid()
    shape = obj_shape[e]
    size = obj_size[e]
    op = obj_pos_in[e]
    oq = obj_rot_in[e]
    oq_inv = wp.quat_inverse(oq)
    p = body_pos_in[e, b]
    R = body_rot_in[e, b]
    a_w = p
    b_w = p + wp.quat_rotate(R, wp.vec3(0.0, body_length[b], 0.0))
    a_l = wp.quat_rotate(oq_inv, a_w - op)
    b_l = wp.quat_rotate(oq_inv, b_w - op)
    t = segment_closest_t(shape, size, a_l, b_l)
    s_l = a_l + (b_l - a_l) * t
    d = shape_sdf(shape, size, s_l)
    pen = body_radius[b] - d
    if pen <= 0.0:
        contact_pen_out[e, b] = 0.0
        return
    n_l = -shape_sdf_grad(shape, size, s_l)  # from the bone axis into the object
    n = wp.quat_rotate(oq, n_l)
    s_w = op + wp.quat_rotate(oq, s_l)
    cp = s_w + n * (body_radius[b] - 0.5 * pen)  # midway between the two surfaces
    contact_point_out[e, b] = cp
    contact_normal_out[e, b] = n
    contact_pen_out[e, b] = pen
    contact_bone_vel_out[e, b] = body_vel_in[e, b] + wp.cross(body_omega_in[e, b], cp - body_com_in[e, b])
