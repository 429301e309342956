"""Free rigid-body step of the thrown object with linearly implicit contact, over env.

Per contact i (normal n_i from the hand into the object, penetration pen_i, lever r_i from the
object's centre of mass, hand-side point velocity w_i) the force on the object is
    f_i = k pen_i n_i - A_i (J_i v' - w_i),  A_i = (h k + d) n n^T + c_t (I - n n^T),
with J_i v' = v' + omega' x r_i the object's new point velocity. This gives the 6x6 system
    (M + h sum J^T A J) v' = M v + h (sum J^T (A w + k pen n) + m g - omega x I omega),
solved by Cholesky. The forces are then evaluated at v', clamped (fn >= 0, |ft| <= mu fn),
stored for the hand (equal and opposite), and applied with the external push obj_force to the
object explicitly, so momentum passes between object and hand exactly. c_t is the friction
damping, capped so that c_t |u_t| <= mu fn at the current slip speed.

Bone contacts use the bone's velocity as w_i. A soft point (kernels.soft) moves under the contact
force itself, v_p' = v_p* - h f / m_eff; putting that into f_i gives the same form with
w_i = v_p*, A_i scaled by 1 / (1 + h a / m_eff) along each axis (a = that axis's entry of A_i) and
k pen n scaled like the normal axis: the point's compliance in series with the contact (the friction cap
applies to the tangential entry after this scaling).

The sums over contacts are shared among the lanes of one block per env (object_step's docstring); on the CPU
one lane walks them all in index order.
"""
import warp as wp

from .geometry import add_block, cholesky_solve, mat66, quat_integrate, skew, vec6, world_inertia


@wp.func
def contact_matrix(n: wp.vec3, normal: float, tangential: float):
    nn = wp.outer(n, n)
    return nn * normal + (wp.identity(n=3, dtype=float) - nn) * tangential


@wp.func
def friction_damping(u: wp.vec3, n: wp.vec3, pen: float, kn: float, dn: float, mu: float, ct_max: float):
    un = wp.dot(u, n)
    fn_est = wp.max(kn * pen - dn * un, 0.0)
    ut = wp.length(u - n * un)
    return wp.min(ct_max, mu * fn_est / wp.max(ut, 1.0e-6))


@wp.func
def clamp_coulomb(f: wp.vec3, n: wp.vec3, mu: float):
    fn = wp.max(wp.dot(f, n), 0.0)
    ft = f - n * wp.dot(f, n)
    ftl = wp.length(ft)
    if ftl > mu * fn:
        ft = ft * (mu * fn / ftl)
    return n * fn + ft


@wp.func
def soft_contact_matrix(u: wp.vec3, n: wp.vec3, pen: float, kn: float, dn: float, mu: float, ct_max: float,
                        h: float, m_eff: float):
    """A_i and the spring force k pen of a soft point contact, each axis in series with the point's
    own compliance h / m_eff. The friction's Coulomb cap (mu f_n / |u_t|) bounds the series value itself: capping
    c_t first and then putting it in series gave 1 / (1 + h c_t / m_eff) of mu f_n, so objects crept and slid on
    the soft points below the friction angle (tests/test_soft_friction.py; fixed in session 10)."""
    a_n = kn * h + dn
    sn = 1.0 / (1.0 + h * a_n / m_eff)
    ct = friction_damping(u, n, pen, kn, dn, mu, ct_max / (1.0 + h * ct_max / m_eff))
    return contact_matrix(n, a_n * sn, ct), kn * pen * sn


@wp.func
def bone_contact(e: int, b: int, pen: float, contact_point: wp.array2d(dtype=wp.vec3),
                 contact_normal: wp.array2d(dtype=wp.vec3), contact_bone_vel: wp.array2d(dtype=wp.vec3), x: wp.vec3,
                 v: wp.vec3, w: wp.vec3, a_n: float, kn: float, dn: float, mu: float, ct_max: float):
    """Bone b's contact with env e's object at (v, w): its normal, lever from the centre x, the bone's point
    velocity and A_i. The same for the solve's assembly and for the forces after it."""
    n = contact_normal[e, b]
    r = contact_point[e, b] - x
    wb = contact_bone_vel[e, b]
    return n, r, wb, contact_matrix(n, a_n, friction_damping(v + wp.cross(w, r) - wb, n, pen, kn, dn, mu, ct_max))


@wp.func
def soft_contact(e: int, i: int, soft_pos: wp.array2d(dtype=wp.vec3), soft_normal: wp.array2d(dtype=wp.vec3),
                 soft_pen: wp.array2d(dtype=float), soft_vpred: wp.array2d(dtype=wp.vec3), x: wp.vec3, v: wp.vec3,
                 w: wp.vec3, kn: float, dn: float, mu: float, ct_max: float, h: float, m_eff: float):
    """Soft point i's contact with env e's object at (v, w): its normal, lever from the centre x, the point's
    predicted velocity, A_i and the spring force (soft_contact_matrix). The same for assembly and forces."""
    n = soft_normal[e, i]
    r = soft_pos[e, i] - x
    wb = soft_vpred[e, i]
    C, f0 = soft_contact_matrix(v + wp.cross(w, r) - wb, n, soft_pen[e, i], kn, dn, mu, ct_max, h, m_eff)
    return n, r, wb, C, f0


@wp.func
def add_contact(A: mat66, C: wp.mat33, r: wp.vec3, h: float):
    """A += h J^T C J with J = [I, -S(r)]: blocks [[C, -C S], [S C, -S C S]]."""
    S = skew(r)
    A = add_block(A, 0, 0, C * h)
    A = add_block(A, 0, 3, -(C * S) * h)
    A = add_block(A, 3, 0, (S * C) * h)
    A = add_block(A, 3, 3, -(S * C * S) * h)
    return A


MAX_WORDS = wp.constant(64)
"""Words of an env's touching-point bits that object_step loads into its block's shared memory at once (soft_bits has
ceil(num_points / 32) of them: 45 for the 1,424-point layer; at most 2,048 points, HandSim checks)."""


@wp.func
def touch_word(words: wp.tile(dtype=wp.uint32, shape=(1, MAX_WORDS)), pen: wp.array2d(dtype=float), e: int, wi: int,
               use_bits: int, num_points: int):
    """Word wi of env e's touching points, bit j for point wi * 32 + j: soft_bits' word (kernels.soft sets a
    point's bit exactly where its depth is > 0), read from the block's shared copy `words` (object_step loads the
    env's words once: session 38), or without use_bits the same word built from the 32 points' depths (the walk over
    every point, kept to measure the bits against)."""
    if use_bits != 0:
        return wp.tile_extract(words, 0, wi)
    word = wp.uint32(0)
    for j in range(32):
        i = wi * 32 + j
        if i < num_points:
            if pen[e, i] > 0.0:
                word = word | (wp.uint32(1) << wp.uint32(j))
    return word


@wp.func
def nth_bit(word: wp.uint32, n: int):
    """The position of word's n-th set bit (n = 0: the lowest); word has more than n bits set."""
    w = word
    for _k in range(n):
        w = w & (w - wp.uint32(1))  # clear the lowest set bit
    return wp.bit_count(w ^ (w - wp.uint32(1))) - 1  # the bits up to and including the lowest set one, less one


@wp.func
def next_touching(words: wp.tile(dtype=wp.uint32, shape=(1, MAX_WORDS)), pen: wp.array2d(dtype=float), e: int,
                  rank: int, wi: int, before: int, n_words: int, use_bits: int, num_points: int):
    """Env e's touching soft point of the given rank (0: the first in index order), searched from word wi, which
    has `before` touching points in the words before it: (that point's word, the touching points before that word,
    the point's index), the index -1 past the last. Lane k of a block takes ranks k, k + lanes, k + 2 lanes, ...
    (one lane: every point in index order), so that a block's lanes work on as many distinct points at once:
    session 25's walk gave lane k bit k of every word, and a warp then ran the contact once per word with any bit set
    (10.9 words for 81 points on average in training, tools/touch_words.py) where this takes ceil(81 / 32) = 3
    rounds. The search itself only counts bits (a word with none is passed whole)."""
    while wi < n_words:
        word = touch_word(words, pen, e, wi, use_bits, num_points)
        c = wp.bit_count(word)
        if rank < before + c:
            return wi, before, wi * 32 + nth_bit(word, rank - before)
        before += c
        wi += 1
    return wi, before, -1


@wp.kernel
def object_step(
    # model
    num_bones: int,
    obj_mass: wp.array(dtype=float),
    obj_inertia: wp.array(dtype=wp.vec3),
    gravity: wp.vec3,
    kn: float,
    dn: float,
    mu: float,
    ct_max: float,
    num_points: int,
    soft_m_eff: float,
    h: float,
    # state in
    obj_pos_in: wp.array(dtype=wp.vec3),
    obj_rot_in: wp.array(dtype=wp.quat),
    obj_vel_in: wp.array(dtype=wp.vec3),
    obj_omega_in: wp.array(dtype=wp.vec3),
    contact_point_in: wp.array2d(dtype=wp.vec3),
    contact_normal_in: wp.array2d(dtype=wp.vec3),
    contact_pen_in: wp.array2d(dtype=float),
    contact_bone_vel_in: wp.array2d(dtype=wp.vec3),
    soft_count_in: wp.array(dtype=int),
    soft_bits_in: wp.array2d(dtype=wp.uint32),
    use_bits: int,
    soft_pos_in: wp.array2d(dtype=wp.vec3),
    soft_normal_in: wp.array2d(dtype=wp.vec3),
    soft_pen_in: wp.array2d(dtype=float),
    soft_vpred_in: wp.array2d(dtype=wp.vec3),
    # control
    obj_force: wp.array(dtype=wp.vec3),
    # out
    contact_force_out: wp.array2d(dtype=wp.vec3),
    soft_force_out: wp.array2d(dtype=wp.vec3),
    obj_pos_out: wp.array(dtype=wp.vec3),
    obj_rot_out: wp.array(dtype=wp.quat),
    obj_vel_out: wp.array(dtype=wp.vec3),
    obj_omega_out: wp.array(dtype=wp.vec3),
):
    """One block per env (wp.launch_tiled, dim = [num_envs]); its lanes share the env's contacts (bones lane,
    lane + lanes, ...; the touching soft points of rank lane, lane + lanes, ..., next_touching) and sum the 6x6
    system, its right-hand side and then the forces with tile reductions (a fixed order: deterministic). With one
    lane (the CPU) this is the serial walk over bones, then soft points, in index order."""
    e, lane = wp.tid()
    lanes = wp.block_dim()
    m = obj_mass[e]
    x = obj_pos_in[e]
    rot = obj_rot_in[e]
    v = obj_vel_in[e]
    w = obj_omega_in[e]
    Iw = world_inertia(rot, obj_inertia[e])
    Iw_inv = world_inertia(rot, wp.cw_div(wp.vec3(1.0), obj_inertia[e]))
    gyro = wp.cross(w, Iw * w)
    a_n = kn * h + dn
    n_words = (num_points + 31) // 32
    if soft_count_in[e] == 0:
        n_words = 0
    f_ext = obj_force[e]
    # the env's touching-point words in shared memory, loaded by all lanes at once (words past n_words read 0): the
    # walks below then search them without a global load per word
    words = wp.tile_load(soft_bits_in, shape=(1, MAX_WORDS), offset=(e, 0), storage="shared")

    A = mat66()
    lin = wp.vec3()
    ang = wp.vec3()
    if lane == 0:
        A = add_block(A, 0, 0, wp.identity(n=3, dtype=float) * m)
        A = add_block(A, 3, 3, Iw)
        lin = v * m + (gravity * m + f_ext) * h
        ang = Iw * w - gyro * h
    for b in range(lane, num_bones, lanes):
        pen = contact_pen_in[e, b]
        if pen > 0.0:
            n, r, wb, C = bone_contact(e, b, pen, contact_point_in, contact_normal_in, contact_bone_vel_in, x, v, w,
                                       a_n, kn, dn, mu, ct_max)
            A = add_contact(A, C, r, h)
            g = C * wb + n * (kn * pen)
            lin += g * h
            ang += wp.cross(r, g) * h
    rank = lane
    wi, before, i = next_touching(words, soft_pen_in, e, rank, 0, 0, n_words, use_bits, num_points)
    while i >= 0:
        n, r, wb, C, f0 = soft_contact(e, i, soft_pos_in, soft_normal_in, soft_pen_in, soft_vpred_in, x, v, w, kn, dn,
                                       mu, ct_max, h, soft_m_eff)
        A = add_contact(A, C, r, h)
        g = C * wb + n * f0
        lin += g * h
        ang += wp.cross(r, g) * h
        rank += lanes
        wi, before, i = next_touching(words, soft_pen_in, e, rank, wi, before, n_words, use_bits,
                                      num_points)
    A_sum = wp.tile_sum(wp.tile(A, preserve_type=True))
    b_sum = wp.tile_sum(wp.tile(vec6(lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]), preserve_type=True))
    sol = cholesky_solve(A_sum[0], b_sum[0], 6)
    v1 = wp.vec3(sol[0], sol[1], sol[2])
    w1 = wp.vec3(sol[3], sol[4], sol[5])

    force = wp.vec3()
    torque = wp.vec3()
    for b in range(lane, num_bones, lanes):
        pen = contact_pen_in[e, b]
        f = wp.vec3()
        if pen > 0.0:
            n, r, wb, C = bone_contact(e, b, pen, contact_point_in, contact_normal_in, contact_bone_vel_in, x, v, w,
                                       a_n, kn, dn, mu, ct_max)
            f = clamp_coulomb(n * (kn * pen) - C * (v1 + wp.cross(w1, r) - wb), n, mu)
            force += f
            torque += wp.cross(r, f)
        contact_force_out[e, b] = f
    rank = lane
    wi, before, i = next_touching(words, soft_pen_in, e, rank, 0, 0, n_words, use_bits, num_points)
    while i >= 0:
        n, r, wb, C, f0 = soft_contact(e, i, soft_pos_in, soft_normal_in, soft_pen_in, soft_vpred_in, x, v, w, kn, dn,
                                       mu, ct_max, h, soft_m_eff)
        f = clamp_coulomb(n * f0 - C * (v1 + wp.cross(w1, r) - wb), n, mu)
        force += f
        torque += wp.cross(r, f)
        soft_force_out[e, i] = f
        rank += lanes
        wi, before, i = next_touching(words, soft_pen_in, e, rank, wi, before, n_words, use_bits,
                                      num_points)
    ft_sum = wp.tile_sum(wp.tile(vec6(force[0], force[1], force[2], torque[0], torque[1], torque[2]),
                                 preserve_type=True))
    if lane == 0:
        ft = ft_sum[0]
        force = wp.vec3(ft[0], ft[1], ft[2])
        torque = wp.vec3(ft[3], ft[4], ft[5])
        v_new = v + ((force + f_ext) / m + gravity) * h
        w_new = w + Iw_inv * (torque - gyro) * h
        obj_vel_out[e] = v_new
        obj_omega_out[e] = w_new
        obj_pos_out[e] = x + v_new * h
        obj_rot_out[e] = quat_integrate(rot, w_new, h)
