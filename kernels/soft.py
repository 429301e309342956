"""The soft muscle layer: point masses on PD springs toward skinned rest positions, over flat (env, point) views.

Each point (1 g) is pulled toward its rest position x_r (linear blend of at most two bones) by
f = kp (x_r - x) + kd (v_r - v) + m g. The spring and damper are implicit, so without contact
    v* = (m v + h kp (x_r - x) + h kd v_r + h m g) / m_eff,   m_eff = m + h kd + h^2 kp,
and a contact force f on the object (-f on the point) gives v' = v* - h f / m_eff. The object's
implicit solve (kernels.object_body) folds this compliance into each point contact, so the force
is the same on both sides and stable for any contact stiffness. Within a policy step soft_predict (pending)
first does the previous substep's soft_integrate for its point, from that substep's start position
(soft_prev_pos_in), predicted velocity and force, so that the points are read and written once per substep;
soft_integrate runs once at the end of the step. soft_count counts the points that
overlap the object in each env, so that the solve skips the points of envs with none (the loop
over points there keeps the sum in a fixed order: deterministic on the GPU too), and soft_bits has one bit per
touching point (32 points a word), so that the solve visits only those, in index order. The solve writes the
force of those points alone, and the integration reads a point's force only where its soft_pen says it touches, so
soft_force is never cleared; nor are the rest positions kept (HandSim.rest_positions skins them on demand): each
was 12 bytes a point and substep written for nothing (session 34).
"""
import warp as wp

from .geometry import shape_bound, shape_sdf, shape_sdf_grad


@wp.func
def bone_point(b: int, local: wp.vec3, body_pos: wp.array(dtype=wp.vec3), body_rot: wp.array(dtype=wp.quat)):
    """World position of a point fixed at `local` in the frame of bone b, its flat (env, bone) index."""
    return body_pos[b] + wp.quat_rotate(body_rot[b], local)


@wp.func
def skin(b0: int, b1: int, w1: float, local0: wp.vec3, local1: wp.vec3, body_pos: wp.array(dtype=wp.vec3),
         body_rot: wp.array(dtype=wp.quat)):
    """Linear blend of a point's positions on its two bones (flat (env, bone) indices)."""
    return bone_point(b0, local0, body_pos, body_rot) * (1.0 - w1) + bone_point(b1, local1, body_pos, body_rot) * w1


@wp.func
def push(pen: float, soft_force: wp.array(dtype=wp.vec3), t: int):
    """Point t's force on the object: the object solve writes it only for the points that touch (soft_pen > 0,
    their bits in soft_bits), so elsewhere it is stale and read as zero; nothing clears it."""
    if pen > 0.0:
        return soft_force[t]
    return wp.vec3()


@wp.func
def integrate_point(x: wp.vec3, vpred: wp.vec3, force: wp.vec3, h: float, m_eff: float):
    """A point's new position and velocity: its predicted velocity less the object's push, x += h v."""
    v = vpred - force * (h / m_eff)
    return x + v * h, v


@wp.kernel
def soft_predict(
    # sizes
    num_points: int,
    num_bones: int,
    num_words: int,
    # model
    point_bone0: wp.array(dtype=int),
    point_bone1: wp.array(dtype=int),
    point_weight1: wp.array(dtype=float),
    point_local0: wp.array(dtype=wp.vec3),
    point_local1: wp.array(dtype=wp.vec3),
    point_radius: float,
    point_mass: float,
    kp: float,
    kd: float,
    gravity: wp.vec3,
    h: float,
    obj_shape: wp.array(dtype=int),
    obj_size: wp.array(dtype=wp.vec3),
    # state in, flat: (env, bone) at env * num_bones + bone, (env, point) at env * num_points + point
    body_pos_in: wp.array(dtype=wp.vec3),
    body_rot_in: wp.array(dtype=wp.quat),
    body_com_in: wp.array(dtype=wp.vec3),
    body_vel_in: wp.array(dtype=wp.vec3),
    body_omega_in: wp.array(dtype=wp.vec3),
    soft_pos_in: wp.array(dtype=wp.vec3),
    soft_vel_in: wp.array(dtype=wp.vec3),
    pending: int,
    soft_prev_pos_in: wp.array(dtype=wp.vec3),
    obj_pos_in: wp.array(dtype=wp.vec3),
    obj_rot_in: wp.array(dtype=wp.quat),
    soft_force_in: wp.array(dtype=wp.vec3),
    # out, flat as above; soft_bits (env, word) at env * num_words + word
    soft_pos_out: wp.array(dtype=wp.vec3),
    soft_vel_out: wp.array(dtype=wp.vec3),
    soft_vpred_out: wp.array(dtype=wp.vec3),
    soft_normal_out: wp.array(dtype=wp.vec3),
    soft_pen_out: wp.array(dtype=float),
    soft_count_out: wp.array(dtype=int),
    soft_bits_out: wp.array(dtype=wp.uint32),
):
    """One thread per (env, point) of a 1-d launch over num_envs * num_points, on flat views of the per-env
    arrays (HandSim.flat): on the CPU a 2-d array access costs several ns more than a 1-d one, and flat this
    kernel took 19% less time at one env and 38% less at 16 (BENCHMARKS.md, session 32); the arithmetic is the
    same, bit for bit."""
    t = wp.tid()
    e = t / num_points
    i = t - e * num_points
    b0 = e * num_bones + point_bone0[i]
    w1 = point_weight1[i]
    x0 = bone_point(b0, point_local0[i], body_pos_in, body_rot_in)
    xr = x0
    vr = body_vel_in[b0] + wp.cross(body_omega_in[b0], x0 - body_com_in[b0])
    if w1 != 0.0:  # on two bones (489 of the 1,424 points; the others skip the second bone)
        b1 = e * num_bones + point_bone1[i]
        x1 = bone_point(b1, point_local1[i], body_pos_in, body_rot_in)
        v1 = body_vel_in[b1] + wp.cross(body_omega_in[b1], x1 - body_com_in[b1])
        xr = x0 * (1.0 - w1) + x1 * w1
        vr = vr * (1.0 - w1) + v1 * w1
    m_eff = point_mass + h * kd + h * h * kp
    x = soft_pos_in[t]
    v = soft_vel_in[t]
    if pending != 0:  # the previous substep's soft_integrate, folded in here (its soft_pen before it is rewritten)
        x, v = integrate_point(soft_prev_pos_in[t], soft_vpred_out[t], push(soft_pen_out[t], soft_force_in, t), h,
                               m_eff)
        soft_pos_out[t] = x
        soft_vel_out[t] = v
    soft_vpred_out[t] = (v * point_mass + (xr - x) * (h * kp) + vr * (h * kd) + gravity * (h * point_mass)) / m_eff
    rel = x - obj_pos_in[e]
    reach = shape_bound(obj_shape[e], obj_size[e]) + point_radius + 0.001  # 1 mm beyond any contact
    if wp.dot(rel, rel) > reach * reach:  # far from the object: no contact, skip the shape's distance
        soft_pen_out[t] = 0.0
        return
    oq = obj_rot_in[e]
    xl = wp.quat_rotate(wp.quat_inverse(oq), rel)
    pen = point_radius - shape_sdf(obj_shape[e], obj_size[e], xl)
    soft_pen_out[t] = wp.max(pen, 0.0)
    if pen > 0.0:
        soft_normal_out[t] = -wp.quat_rotate(oq, shape_sdf_grad(obj_shape[e], obj_size[e], xl))
        wp.atomic_add(soft_count_out, e, 1)
        wp.atomic_or(soft_bits_out, e * num_words + (i >> 5), wp.uint32(1) << wp.uint32(i & 31))


@wp.kernel
def soft_integrate(
    point_mass: float,
    kp: float,
    kd: float,
    h: float,
    soft_pos_in: wp.array(dtype=wp.vec3),
    soft_vpred_in: wp.array(dtype=wp.vec3),
    soft_pen_in: wp.array(dtype=float),
    soft_force_in: wp.array(dtype=wp.vec3),
    soft_pos_out: wp.array(dtype=wp.vec3),
    soft_vel_out: wp.array(dtype=wp.vec3),
):
    """Over flat (env, point) views, as soft_predict. soft_force_in: force of each point on the object [N], read
    only where soft_pen_in > 0 (see push)."""
    t = wp.tid()
    m_eff = point_mass + h * kd + h * h * kp
    x, v = integrate_point(soft_pos_in[t], soft_vpred_in[t], push(soft_pen_in[t], soft_force_in, t), h, m_eff)
    soft_pos_out[t] = x
    soft_vel_out[t] = v


@wp.kernel
def soft_reset(
    num_points: int,
    num_bones: int,
    mask: wp.array(dtype=int),
    point_bone0: wp.array(dtype=int),
    point_bone1: wp.array(dtype=int),
    point_weight1: wp.array(dtype=float),
    point_local0: wp.array(dtype=wp.vec3),
    point_local1: wp.array(dtype=wp.vec3),
    body_pos_in: wp.array(dtype=wp.vec3),
    body_rot_in: wp.array(dtype=wp.quat),
    soft_pos_out: wp.array(dtype=wp.vec3),
    soft_vel_out: wp.array(dtype=wp.vec3),
):
    """Put the points of the masked envs at rest on their (already reset) bones; over flat views, as soft_predict."""
    t = wp.tid()
    e = t / num_points
    i = t - e * num_points
    if mask[e] == 0:
        return
    base = e * num_bones
    soft_pos_out[t] = skin(base + point_bone0[i], base + point_bone1[i], point_weight1[i], point_local0[i],
                           point_local1[i], body_pos_in, body_rot_in)
    soft_vel_out[t] = wp.vec3()
