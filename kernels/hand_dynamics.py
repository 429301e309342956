"""Articulated PD integration of the finger chains over (env, chain), reduced coordinates.

For a serial chain of n <= 6 hinges with world axes a_k through points p_k (from
hand_kinematics), the mass matrix comes from unit joint accelerations (composite rigid bodies)
    M_ij = a_i . sum_{b >= j} [ I_b a_j + (c_b - p_i) x m_b (a_j x (c_b - p_j)) ],  i <= j,
and the bias c(q, qd) from a world-frame Newton-Euler pass with the wrist's acceleration and
gravity (moving-base terms included), minus the contact forces on the bones. The PD torque
    tau = Kp (q* - q) - Kd qd
is integrated by the scheme of pd_mode (sim.json):
    0 explicit          M qdd = tau - c
    1 implicit_damping  (M + h Kd) qdd = tau - c                      (MuJoCo implicitfast)
    2 implicit          (M + h Kd + h^2 Kp) qdd = Kp (q* - q - h qd) - Kd qd - c   (stable PD)
Joint limits add a one-sided spring-damper treated the same way; then qd' = qd + h qdd and
q' = q + h qd' (semi-implicit Euler, as MuJoCo).
"""
import warp as wp

from .geometry import cholesky_solve, mat63, mat66, vec6

PD_EXPLICIT = wp.constant(0)
PD_IMPLICIT_DAMPING = wp.constant(1)
PD_IMPLICIT = wp.constant(2)


@wp.kernel
def hand_dynamics(
    # model
    chain_start: wp.array(dtype=int),
    chain_len: wp.array(dtype=int),
    link_body: wp.array(dtype=int),
    link_kp: wp.array(dtype=float),
    link_kd: wp.array(dtype=float),
    link_qmin: wp.array(dtype=float),
    link_qmax: wp.array(dtype=float),
    limit_k_per_kp: float,
    limit_d_per_kd: float,
    body_mass: wp.array(dtype=float),
    gravity: wp.vec3,
    pd_mode: int,
    h: float,
    # state in
    q_in: wp.array2d(dtype=float),
    qd_in: wp.array2d(dtype=float),
    wrist_pos_in: wp.array(dtype=wp.vec3),
    wrist_vel_in: wp.array(dtype=wp.vec3),
    wrist_omega_in: wp.array(dtype=wp.vec3),
    link_pos_in: wp.array2d(dtype=wp.vec3),
    link_axis_in: wp.array2d(dtype=wp.vec3),
    link_omega_in: wp.array2d(dtype=wp.vec3),
    body_com_in: wp.array2d(dtype=wp.vec3),
    body_inertia_in: wp.array2d(dtype=wp.mat33),
    contact_point_in: wp.array2d(dtype=wp.vec3),
    contact_pen_in: wp.array2d(dtype=float),
    contact_force_in: wp.array2d(dtype=wp.vec3),
    # control
    q_target: wp.array2d(dtype=float),
    wrist_vel_cmd: wp.array(dtype=wp.vec3),
    wrist_omega_cmd: wp.array(dtype=wp.vec3),
    # out
    q_out: wp.array2d(dtype=float),
    qd_out: wp.array2d(dtype=float),
):
    e, c = wp.tid()
    n = chain_len[c]
    s = chain_start[c]
    o = wrist_pos_in[e]
    # accelerations of the wrist origin and frame over this substep (kinematic wrist)
    acc_prev = (wrist_vel_cmd[e] - wrist_vel_in[e]) / h
    alpha_prev = (wrist_omega_cmd[e] - wrist_omega_in[e]) / h
    w_prev = wrist_omega_in[e]
    p_prev = o

    # forward pass: velocity-product accelerations (qdd = 0), body wrenches about o
    F = mat63()
    N = mat63()
    for k in range(n):
        l = s + k
        pk = link_pos_in[e, l]
        a = link_axis_in[e, l]
        wk = link_omega_in[e, l]
        r = pk - p_prev
        acc_k = acc_prev + wp.cross(alpha_prev, r) + wp.cross(w_prev, wp.cross(w_prev, r))
        alpha_k = alpha_prev + wp.cross(w_prev, a) * qd_in[e, l]
        b = link_body[l]
        if b >= 0:
            com = body_com_in[e, b]
            rc = com - pk
            a_com = acc_k + wp.cross(alpha_k, rc) + wp.cross(wk, wp.cross(wk, rc))
            Iw = body_inertia_in[e, b]
            f = (a_com - gravity) * body_mass[b]
            nb = Iw * alpha_k + wp.cross(wk, Iw * wk) + wp.cross(com - o, f)
            if contact_pen_in[e, b] > 0.0:
                fc = -contact_force_in[e, b]  # force on the bone
                f = f - fc
                nb = nb - wp.cross(contact_point_in[e, b] - o, fc)
            F[k] = f
            N[k] = nb
        p_prev = pk
        acc_prev = acc_k
        alpha_prev = alpha_k
        w_prev = wk

    # backward pass: bias forces c (gravity, moving base, velocity products, minus contacts)
    bias = vec6()
    Ft = wp.vec3()
    Nt = wp.vec3()
    for kk in range(n):
        k = n - 1 - kk
        Ft += F[k]
        Nt += N[k]
        l = s + k
        bias[k] = wp.dot(link_axis_in[e, l], Nt - wp.cross(link_pos_in[e, l] - o, Ft))

    # mass matrix from unit accelerations of each joint j
    M = mat66()
    for j in range(n):
        lj = s + j
        aj = link_axis_in[e, lj]
        pj = link_pos_in[e, lj]
        Fj = wp.vec3()
        Nj = wp.vec3()
        for k in range(j, n):
            b = link_body[s + k]
            if b >= 0:
                com = body_com_in[e, b]
                f = wp.cross(aj, com - pj) * body_mass[b]
                Fj += f
                Nj += body_inertia_in[e, b] * aj + wp.cross(com - o, f)
        for i in range(j + 1):
            li = s + i
            mij = wp.dot(link_axis_in[e, li], Nj - wp.cross(link_pos_in[e, li] - o, Fj))
            M[i, j] = mij
            M[j, i] = mij

    # PD, limits and the integration scheme
    rhs = vec6()
    for k in range(n):
        l = s + k
        q = q_in[e, l]
        qd = qd_in[e, l]
        kp = link_kp[l]
        kd = link_kd[l]
        err = q_target[e, l] - q
        lim_err = float(0.0)
        if q > link_qmax[l]:
            lim_err = link_qmax[l] - q
        if q < link_qmin[l]:
            lim_err = link_qmin[l] - q
        kl = float(0.0)
        dl = float(0.0)
        if lim_err != 0.0:
            kl = limit_k_per_kp * kp
            dl = limit_d_per_kd * kd
        stiff = kp + kl
        damp = kd + dl
        tau = kp * err + kl * lim_err - damp * qd
        if pd_mode == PD_IMPLICIT:
            tau -= stiff * h * qd
            M[k, k] = M[k, k] + h * damp + h * h * stiff
        elif pd_mode == PD_IMPLICIT_DAMPING:
            M[k, k] = M[k, k] + h * damp
        rhs[k] = tau - bias[k]
    qdd = cholesky_solve(M, rhs, n)
    for k in range(n):
        l = s + k
        qd1 = qd_in[e, l] + h * qdd[k]
        qd_out[e, l] = qd1
        q_out[e, l] = q_in[e, l] + h * qd1
