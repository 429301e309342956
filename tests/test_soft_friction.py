"""Friction through the soft layer's points against the analytic block on an incline.

The soft kernels (kernels.soft: soft_predict, soft_integrate) and the object's solve (kernels.object_body) run
alone on the 4 x 9 x 4 cm prism resting on four soft points (1 g each on PD springs, kp = 100 N/m, to fixed
anchors 6 cm apart downhill and 3 cm across); gravity is first straight down, then turns to the incline angle
theta. Each point contact's friction is viscous below the Coulomb cap (c_t <= 200 N s/m, capped at mu f_n,
mu = 0.8), in series with the point's own compliance. In steady creep the points stand still on their
deflected springs, so the block moves at the viscous rate v = m g sin theta / (4 c_t) whatever the points'
compliance (0.38 mm/s at 20 degrees, 0.55 at 30), as on rigid feet (tests/test_friction.py); while the block
slides, each touching point's friction is mu times its normal force.

At rest (no slip, or the slow creep below the cap) the block and its points must also sit where the statics of
that model puts them: each point displaced by its spring from the block's force and its own weight, each
contact's penetration f_n / k_n, the block's forces and moment (taken at the points' centres, where the kernel
applies them) balancing its weight. `rigid_block_statics` solves those equations by Newton's method (numpy, no
kernel); the block's sink (2.3 mm on the level: 2.31 mm of spring, 0.01 mm of penalty), its pitch towards the
slope (0.021 rad at 20 degrees) and the load moved to the downhill points follow from them.

Before session 10 the cap was taken on c_t and then scaled by the point's compliance, so a capped soft contact
gave 1 / (1 + h c_t / m_eff) of mu f_n: the block crept at 2.0 mm/s at 20 degrees and 6.9 mm/s at 30 and slid off
at 36 (1.6 cm/s), below the friction angle atan(0.8) = 38.7 degrees.
"""
import math

import numpy as np
import pytest
import warp as wp
from warp_hand.kernels.object_body import object_step
from warp_hand.kernels.soft import soft_integrate, soft_predict

from warp_hand.model import HandBuilder

PRISM = 3  # assets/objects.json: 4 x 9 x 4 cm, 90 g, its 9 cm axis downhill
ANCHORS = [(-0.015, -0.03), (-0.015, 0.03), (0.015, -0.03), (0.015, 0.03)]
C_T = 200.0  # assets/sim.json contact.tangential_damping [N s/m]
K_P, K_N, POINT_MASS, POINT_RADIUS = 100.0, 20000.0, 0.001, 0.0025  # assets/sim.json soft.kp, contact.stiffness,
# soft.point_mass, soft.point_radius [N/m, N/m, kg, m]


def on_soft_points(theta_deg: float, settle_s: float, ramp_s: float, hold_s: float) -> dict:
    """The prism set on the points, gravity straight down for settle_s, turned to theta over ramp_s (0: at
    once), then held for hold_s. Returns the block's position, velocity and largest tilt [rad] after the ramp,
    and each point's normal force and friction on the block at the last substep."""
    dev = "cpu"
    model = HandBuilder("skeleton").finalize(1, dev)
    model.set_object_shapes([PRISM])
    p = model.params
    h = p.dt
    n = len(ANCHORS)

    def vec(x, dtype=wp.vec3):
        return wp.array(np.asarray(x, dtype=np.float32)[None], dtype=dtype, device=dev)

    def zeros(dtype=wp.vec3):
        return wp.zeros((1, n), dtype=dtype, device=dev)

    bone = wp.array(np.arange(n, dtype=np.int32), dtype=int, device=dev)  # point i hangs on anchor i alone
    no_weight = wp.zeros(n, dtype=float, device=dev)
    local = wp.zeros(n, dtype=wp.vec3, device=dev)
    anchors = vec([[x, y, 0.0] for x, y in ANCHORS])
    anchor_rot = vec([[0.0, 0.0, 0.0, 1.0]] * n, wp.quat)
    still = zeros()
    points = [wp.clone(anchors), zeros()]
    point_vel = [zeros(), zeros()]
    vpred, normal, force = zeros(), zeros(), zeros()
    pen = zeros(float)
    count = wp.zeros(1, dtype=int, device=dev)
    bits = wp.zeros((1, 1), dtype=wp.uint32, device=dev)
    half = float(model.obj_size.numpy()[0][2])
    pos = [wp.array([[0.0, 0.0, half + p.point_radius]], dtype=wp.vec3, device=dev),
           wp.zeros(1, dtype=wp.vec3, device=dev)]
    rot = [wp.array([[0.0, 0.0, 0.0, 1.0]], dtype=wp.quat, device=dev), wp.zeros(1, dtype=wp.quat, device=dev)]
    vel = [wp.zeros(1, dtype=wp.vec3, device=dev) for _ in range(2)]
    omega = [wp.zeros(1, dtype=wp.vec3, device=dev) for _ in range(2)]
    no_bone_v = wp.zeros((1, 1), dtype=wp.vec3, device=dev)
    no_bone_pen = wp.zeros((1, 1), dtype=float, device=dev)
    push = wp.zeros(1, dtype=wp.vec3, device=dev)
    def f(a):  # the soft kernels take 1-d views of the (env, point) arrays (HandSim.flat)
        return a.flatten()

    settle, ramp, total = (int(round(t / h)) for t in (settle_s, ramp_s, settle_s + ramp_s + hold_s))
    th = math.radians(theta_deg)
    tilt = 0.0
    for k in range(total):
        a, b = k % 2, (k + 1) % 2
        turn = th * min(1.0, max(0.0, (k - settle + 1) / max(ramp, 1)))
        g = wp.vec3(0.0, -9.81 * math.sin(turn), -9.81 * math.cos(turn))
        count.zero_()
        bits.zero_()
        wp.launch(soft_predict, n, device=dev,  # n anchors as bones, one point on each, flat views (HandSim.flat)
                  inputs=[n, n, 1, bone, bone, no_weight, local, local, p.point_radius, p.point_mass, p.soft_kp,
                          p.soft_kd, g, h, model.obj_shape, model.obj_size, f(anchors), f(anchor_rot), f(anchors),
                          f(still), f(still), f(points[a]), f(point_vel[a]), 0, f(points[b]), pos[a], rot[a], f(force)],
                  outputs=[f(points[a]), f(point_vel[a]), f(vpred), f(normal), f(pen), count, f(bits)])
        wp.launch_tiled(object_step, dim=[1], block_dim=1, device=dev,
                  inputs=[0, model.obj_mass, model.obj_inertia, g, p.contact_stiffness, p.contact_damping,
                          p.friction, p.tangential_damping, n, p.soft_m_eff, h, pos[a], rot[a], vel[a], omega[a],
                          no_bone_v, no_bone_v, no_bone_pen, no_bone_v, count, bits, 1, points[a], normal, pen, vpred,
                          push],
                  outputs=[no_bone_v, force, pos[b], rot[b], vel[b], omega[b]])
        wp.launch(soft_integrate, n, device=dev,
                  inputs=[p.point_mass, p.soft_kp, p.soft_kd, h, f(points[a]), f(vpred), f(pen), f(force)],
                  outputs=[f(points[b]), f(point_vel[b])])
        if k >= settle + ramp:
            tilt = max(tilt, 2.0 * math.acos(min(1.0, abs(float(rot[b].numpy()[0][3])))))
    f = np.where(pen.numpy()[0][:, None] > 0.0, force.numpy()[0], 0.0)  # the solve writes the touching points'
    nrm = normal.numpy()[0]
    fn = (f * nrm).sum(axis=1)
    ft = np.linalg.norm(f - nrm * fn[:, None], axis=1)
    last = total % 2
    return {"pos": pos[last].numpy()[0], "vel": vel[last].numpy()[0], "tilt": tilt, "fn": fn, "ft": ft,
            "mass": float(model.obj_mass.numpy()[0]), "rot": rot[last].numpy()[0]}


def rigid_block_statics(theta_deg: float, y: float, mass: float, half: float = 0.02) -> dict:
    """The equilibrium of the block (centre at downhill position y, from the run: creep moves it) on the four
    points, from the model's equations alone: unknowns the normal force per downhill and per uphill point, the
    friction per point (equal: below the cap all slip alike), the pitch phi about x and the centre's height."""
    m, g = mass, 9.81
    th = math.radians(theta_deg)
    grav = np.array([-g * math.sin(th), -g * math.cos(th)])  # (downhill y, z)
    anchors = np.array([[ANCHORS[0][1], 0.0], [ANCHORS[1][1], 0.0]])  # points 0 and 1: downhill and uphill rows

    def residual(x):
        n_down, n_up, friction, phi, z = x
        normal, tangent = np.array([-math.sin(phi), math.cos(phi)]), np.array([math.cos(phi), math.sin(phi)])
        fn = np.array([n_down, n_up])
        f = fn[:, None] * normal + friction * tangent  # on the block, per point
        points = anchors + (POINT_MASS * grav - f) / K_P
        lever = points - np.array([y, z])
        face = [(lever[i] + half * normal) @ normal + POINT_RADIUS - fn[i] / K_N for i in range(2)]
        return np.array([2 * f[:, 0].sum() + m * grav[0], 2 * f[:, 1].sum() + m * grav[1],
                         2 * (lever[:, 0] * f[:, 1] - lever[:, 1] * f[:, 0]).sum(), *face])

    x = np.array([m * g / 4, m * g / 4, 0.0, 0.0, half + POINT_RADIUS])
    for _ in range(20):
        f0 = residual(x)
        jac = np.stack([(residual(x + d) - f0) / 1e-7 for d in np.eye(5) * 1e-7], axis=1)
        x = x - np.linalg.solve(jac, f0)
    return {"fn": x[:2], "friction": x[2], "phi": x[3], "z": x[4]}


@pytest.mark.parametrize("theta", [0.0, 20.0])
def test_block_on_soft_points_rests_where_the_statics_put_it(theta):
    """Level and on a 20 degree incline: the block's height (to 2 um of its 2.3 mm sink), pitch (2%) and the
    normal force of the downhill and uphill points (1%) are the analytic statics' (rigid_block_statics)."""
    r = on_soft_points(theta, 0.3, 0.3, 0.4)
    s = rigid_block_statics(theta, float(r["pos"][1]), r["mass"])
    phi = 2.0 * math.asin(float(r["rot"][0]))  # a turn about x alone
    assert r["pos"][2] == pytest.approx(s["z"], abs=2e-6)
    assert phi == pytest.approx(s["phi"], rel=0.02, abs=1e-6)
    assert r["fn"][[0, 1]] == pytest.approx(s["fn"], rel=0.01)
    assert np.allclose(r["fn"], r["fn"][[0, 1, 0, 1]], rtol=1e-4)  # the two points of a row alike
    if theta == 0.0:  # the sink: the springs' (m g / 4 + m_p g) / k_p and the contact's (m g / 4) / k_n
        quarter = r["mass"] * 9.81 / 4
        sink = (quarter + POINT_MASS * 9.81) / K_P + quarter / K_N
        assert 0.02 + POINT_RADIUS - r["pos"][2] == pytest.approx(sink, rel=1e-3)


@pytest.mark.parametrize("theta", [20.0, 30.0])
def test_block_on_soft_points_creeps_at_the_viscous_rate(theta):
    """Below the friction angle the block holds on the points' springs and creeps at m g sin(theta) / (4 c_t),
    the rate on rigid feet (within 20%), tilting by its springs' compliance only (under 0.05 rad)."""
    r = on_soft_points(theta, 0.3, 0.3, 0.4)
    creep = r["mass"] * 9.81 * math.sin(math.radians(theta)) / (len(ANCHORS) * C_T)
    assert -r["vel"][1] == pytest.approx(creep, rel=0.2)
    assert abs(r["vel"][0]) < 1e-5 and r["tilt"] < 0.05 and np.all(r["fn"] > 0.0)


def test_sliding_block_gets_coulomb_friction_at_every_soft_point():
    """Tilted to 45 degrees at once, above atan(0.8): 40 ms later (the first 20-30 ms the dragged points'
    springs take up the load) the block slides downhill and each touching point's friction is mu f_n (to 0.5%)."""
    r = on_soft_points(45.0, 0.3, 0.0, 0.04)
    touching = r["fn"] > 1e-3
    assert touching.sum() >= 2 and r["vel"][1] < -0.05
    assert np.allclose(r["ft"][touching], 0.8 * r["fn"][touching], rtol=5e-3)
