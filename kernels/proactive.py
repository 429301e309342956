"""Kernels of the proactive environment (thesis Section 5.3): action processing (Table 5.1),
observations, rewards and terminations, and the randomized reset of finished envs."""
import warp as wp


@wp.kernel
def proactive_actions(
    action_link: wp.array(dtype=int),
    action_add_abs: wp.array(dtype=int),
    action_lo: wp.array(dtype=float),
    action_hi: wp.array(dtype=float),
    action_hi_link: wp.array(dtype=int),
    action_hi_offset: wp.array(dtype=float),
    num_actions: int,
    strength: float,
    actions: wp.array2d(dtype=float),
    q_target_out: wp.array2d(dtype=float),
):
    """Per env: a = clamp(action, -1, 1) * strength [rad]; target += |a| for add_abs DOFs, else += a;
    then clamp to Table 5.1's interval (an upper bound may follow another DOF's new target, for TMC.y)."""
    e = wp.tid()
    for k in range(num_actions):
        l = action_link[k]
        a = wp.clamp(actions[e, k], -1.0, 1.0) * strength
        if action_add_abs[k] != 0:
            a = wp.abs(a)
        hi = action_hi[k]
        if action_hi_link[k] >= 0:
            hi = q_target_out[e, action_hi_link[k]] + action_hi_offset[k]
        q_target_out[e, l] = wp.clamp(q_target_out[e, l] + a, action_lo[k], hi)


@wp.kernel
def proactive_observe(
    num_bones: int,
    num_sensors: int,
    palm_centre: wp.vec3,
    obs_dim: int,
    wrist_pos: wp.array(dtype=wp.vec3),
    wrist_rot: wp.array(dtype=wp.quat),
    wrist_vel: wp.array(dtype=wp.vec3),
    wrist_omega: wp.array(dtype=wp.vec3),
    body_pos: wp.array2d(dtype=wp.vec3),
    body_rot: wp.array2d(dtype=wp.quat),
    body_vel: wp.array2d(dtype=wp.vec3),
    body_omega: wp.array2d(dtype=wp.vec3),
    touch: wp.array2d(dtype=float),
    obj_shape: wp.array(dtype=int),
    obj_pos: wp.array(dtype=wp.vec3),
    obj_rot: wp.array(dtype=wp.quat),
    obj_vel: wp.array(dtype=wp.vec3),
    obj_omega: wp.array(dtype=wp.vec3),
    obs_out: wp.array2d(dtype=float),
):
    """The observations of Section 5.3, in the wrist frame [m, m/s, rad/s], one row per env. Velocities are
    relative to the wrist's frame (its own motion taken out: v - (v_w + w_w x (p - p_w)), w - w_w): the same
    numbers where the wrist stands still, as in the proactive environment, and where the arm carries the hand
    (the whole pipeline) the motion the fingers and the object make relative to the hand, not the arm's."""
    e = wp.tid()
    wq = wrist_rot[e]
    wi = wp.quat_inverse(wq)
    wpos = wrist_pos[e]
    wv = wrist_vel[e]
    ww = wrist_omega[e]
    k = int(0)
    for j in range(4):
        obs_out[e, k + j] = wq[j]
    k += 4
    for b in range(num_bones):
        p = wp.quat_rotate(wi, body_pos[e, b] - wpos)
        r = wi * body_rot[e, b]
        v = wp.quat_rotate(wi, body_vel[e, b] - wv - wp.cross(ww, body_pos[e, b] - wpos))
        w = wp.quat_rotate(wi, body_omega[e, b] - ww)
        for j in range(3):
            obs_out[e, k + j] = p[j]
            obs_out[e, k + 7 + j] = v[j]
            obs_out[e, k + 10 + j] = w[j]
        for j in range(4):
            obs_out[e, k + 3 + j] = r[j]
        k += 13
    for s in range(num_sensors):
        obs_out[e, k + s] = touch[e, s]
    k += num_sensors
    palm = wpos + wp.quat_rotate(wq, palm_centre)
    d = wp.quat_rotate(wi, obj_pos[e] - palm)
    ov = wp.quat_rotate(wi, obj_vel[e] - wv - wp.cross(ww, obj_pos[e] - wpos))
    ow = wp.quat_rotate(wi, obj_omega[e] - ww)
    oq = wi * obj_rot[e]
    for j in range(3):
        obs_out[e, k + j] = d[j]
        obs_out[e, k + 3 + j] = ov[j]
        obs_out[e, k + 10 + j] = ow[j]
    for j in range(4):
        obs_out[e, k + 6 + j] = oq[j]
    k += 13
    obs_out[e, k] = wp.length(d)
    obs_out[e, k + 1] = float(obj_shape[e])
    for j in range(4):
        obs_out[e, k + 2 + j] = 0.0
    obs_out[e, k + 2 + obj_shape[e]] = 1.0


@wp.kernel
def proactive_rewards(
    palm_centre: wp.vec3,
    max_distance: float,
    max_steps: int,
    drop_penalty: float,
    w_inside: float,
    w_thumb: float,
    w_outside: float,
    wrist_pos: wp.array(dtype=wp.vec3),
    wrist_rot: wp.array(dtype=wp.quat),
    obj_pos: wp.array(dtype=wp.vec3),
    touch_count: wp.array2d(dtype=int),
    step_count: wp.array(dtype=int),
    near: wp.array(dtype=int),
    terms_out: wp.array2d(dtype=float),
    reward_out: wp.array(dtype=float),
    terminated_out: wp.array(dtype=int),
    time_out_out: wp.array(dtype=int),
    held_out: wp.array(dtype=int),
):
    """Terms (columns of terms_out): inside, thumb, outside (step), distance, steady (terminal).

    r_inside = (e^(3 n) - 1) / (e^3 - 1), n = clamp(active inside / 14, 0, 1): the thesis prints
    "e^(3 norm - 1)"; its reactive rewards and the stated range 0..1 give this as the intent.
    r_thumb = (active inside-of-thumb - 2) / 2; r_outside = active outside / 7.
    r_distance = -drop_penalty (the thesis: 1) and termination when the object is more than
    max_distance from the palm centre after it has been within it (near[e], set here and at the reset: a throw
    that starts farther away is not dropped before it arrives); r_steady = +1 if an inside sensor is active at
    the episode's last step, else -1 (the step where step_count reaches max_steps is a time-out, reported
    apart)."""
    e = wp.tid()
    n_in = touch_count[e, 0] + touch_count[e, 1]
    n_thumb = touch_count[e, 1]
    n_out = touch_count[e, 2]
    norm = wp.clamp(float(n_in) / 14.0, 0.0, 1.0)
    r_in = (wp.exp(3.0 * norm) - 1.0) / (wp.exp(3.0) - 1.0)
    r_th = (float(n_thumb) - 2.0) / 2.0
    r_out = float(n_out) / 7.0
    palm = wrist_pos[e] + wp.quat_rotate(wrist_rot[e], palm_centre)
    dist = wp.length(obj_pos[e] - palm)
    r_dist = float(0.0)
    term = int(0)
    if dist <= max_distance:
        near[e] = 1
    elif near[e] == 1:
        r_dist = -drop_penalty
        term = 1
    r_steady = float(0.0)
    tout = int(0)
    if step_count[e] >= max_steps and term == 0:
        tout = 1
        if n_in > 0:
            r_steady = 1.0
        else:
            r_steady = -1.0
    terms_out[e, 0] = r_in
    terms_out[e, 1] = r_th
    terms_out[e, 2] = r_out
    terms_out[e, 3] = r_dist
    terms_out[e, 4] = r_steady
    reward_out[e] = w_inside * r_in + w_thumb * r_th + w_outside * r_out + r_dist + r_steady
    terminated_out[e] = term
    time_out_out[e] = tout
    held = int(0)
    if tout == 1 and n_in > 0:
        held = 1
    held_out[e] = held


@wp.kernel
def proactive_sample(
    seed: int,
    episode: wp.array(dtype=int),
    done: wp.array(dtype=int),
    allowed_shapes: wp.array(dtype=int),
    num_allowed: int,
    shape_size: wp.array(dtype=wp.vec3),
    shape_mass: wp.array(dtype=float),
    shape_inertia: wp.array(dtype=wp.vec3),
    base_pos: wp.vec3,
    palm_centre: wp.vec3,
    dist_lo: float,
    dist_hi: float,
    speed_lo: float,
    speed_hi: float,
    base_rot: wp.quat,
    rot_z: float,
    rot_x: float,
    rot_x_mid: float,
    approach: float,
    aim: float,
    gravity: wp.vec3,
    # out: reset buffers and the env's object
    mask_out: wp.array(dtype=int),
    wrist_pos_out: wp.array(dtype=wp.vec3),
    wrist_rot_out: wp.array(dtype=wp.quat),
    obj_pos_out: wp.array(dtype=wp.vec3),
    obj_rot_out: wp.array(dtype=wp.quat),
    obj_vel_out: wp.array(dtype=wp.vec3),
    obj_omega_out: wp.array(dtype=wp.vec3),
    obj_shape_out: wp.array(dtype=int),
    obj_size_out: wp.array(dtype=wp.vec3),
    obj_mass_out: wp.array(dtype=float),
    obj_inertia_out: wp.array(dtype=wp.vec3),
):
    """For each done env: a new shape from the allowed list, the hand turned about its z axis by
    U(-rot_z, rot_z) and its x axis by rot_x_mid + U(-rot_x, rot_x) from the catching pose base_rot (identity:
    fingers up, palm facing +z), the object dist_lo..dist_hi from the palm centre, on the unrotated palm normal
    (approach 0) or on a direction drawn uniformly from the cone of half-angle `approach` [rad] about it, thrown at
    speed_lo..speed_hi m/s on the ballistic path that reaches the palm centre, or with aim > 0 a point drawn
    uniformly from the disc of radius aim [m] about it in the palm's plane."""
    e = wp.tid()
    mask_out[e] = done[e]
    if done[e] == 0:
        return
    episode[e] = episode[e] + 1
    state = wp.rand_init(seed, e * 7919 + episode[e])
    s = allowed_shapes[wp.min(int(wp.randf(state) * float(num_allowed)), num_allowed - 1)]
    obj_shape_out[e] = s
    obj_size_out[e] = shape_size[s]
    obj_mass_out[e] = shape_mass[s]
    obj_inertia_out[e] = shape_inertia[s]
    az = (2.0 * wp.randf(state) - 1.0) * rot_z
    ax = rot_x_mid + (2.0 * wp.randf(state) - 1.0) * rot_x
    q = base_rot * wp.quat_from_axis_angle(wp.vec3(0.0, 0.0, 1.0), az) * wp.quat_from_axis_angle(
        wp.vec3(1.0, 0.0, 0.0), ax)
    palm = base_pos + palm_centre  # the palm centre stays put: the hand turns about it
    wrist_pos_out[e] = palm - wp.quat_rotate(q, palm_centre)
    wrist_rot_out[e] = q
    d = dist_lo + (dist_hi - dist_lo) * wp.randf(state)
    speed = speed_lo + (speed_hi - speed_lo) * wp.randf(state)
    direction = wp.vec3(0.0, 0.0, 1.0)
    if approach > 0.0:  # (drawn only then, so that approach 0 keeps the thesis setting's random stream)
        cos_t = 1.0 - (1.0 - wp.cos(approach)) * wp.randf(state)  # uniform over the cone's solid angle
        sin_t = wp.sqrt(wp.max(1.0 - cos_t * cos_t, 0.0))
        phi = 6.2831853 * wp.randf(state)
        direction = wp.vec3(sin_t * wp.cos(phi), sin_t * wp.sin(phi), cos_t)
    start = palm + wp.quat_rotate(base_rot, direction) * d
    t = d / speed
    obj_pos_out[e] = start
    obj_vel_out[e] = (palm - start) / t - gravity * (0.5 * t)
    axis = wp.normalize(wp.vec3(wp.randf(state) - 0.5, wp.randf(state) - 0.5, wp.randf(state) - 0.5) + wp.vec3(1e-3))
    obj_rot_out[e] = wp.quat_from_axis_angle(axis, 6.2831853 * wp.randf(state))
    obj_omega_out[e] = wp.vec3(wp.randf(state) - 0.5, wp.randf(state) - 0.5, wp.randf(state) - 0.5) * 4.0
    if aim > 0.0:  # (drawn last, so that aim 0 keeps the random stream of the throws above)
        r = aim * wp.sqrt(wp.randf(state))
        phi_aim = 6.2831853 * wp.randf(state)
        target = palm + wp.quat_rotate(q, wp.vec3(r * wp.cos(phi_aim), r * wp.sin(phi_aim), 0.0))
        obj_vel_out[e] = (target - start) / t - gravity * (0.5 * t)


@wp.kernel
def flag_nonfinite_hand(
    q: wp.array2d(dtype=float),
    qd: wp.array2d(dtype=float),
    obj_pos: wp.array(dtype=wp.vec3),
    obj_vel: wp.array(dtype=wp.vec3),
    bad_out: wp.array(dtype=int),
):
    """bad_out[e] = 1 where a joint or the object holds NaN or inf (bad_out zeroed before the launch)."""
    e, l = wp.tid()
    ok = wp.isfinite(q[e, l]) and wp.isfinite(qd[e, l])
    if l == 0:
        ok = ok and wp.isfinite(obj_pos[e]) and wp.isfinite(obj_vel[e])
    if not ok:
        bad_out[e] = 1


@wp.kernel
def flag_nonfinite_points(soft_pos: wp.array2d(dtype=wp.vec3), soft_vel: wp.array2d(dtype=wp.vec3),
                          bad_out: wp.array(dtype=int)):
    e, i = wp.tid()
    if not (wp.isfinite(soft_pos[e, i]) and wp.isfinite(soft_vel[e, i])):
        bad_out[e] = 1
