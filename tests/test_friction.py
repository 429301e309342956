"""Friction of the object-bone contact against the analytic block on an incline.

The object's contact kernels (kernels.contact, kernels.object_body) run alone on a block resting on four
fixed spherical feet (zero-length bones); the incline is the gravity vector turned by theta. Coulomb
friction with mu = 0.8 (assets/sim.json) holds the block below atan(mu) = 38.7 degrees and lets it slide
above with a = g (sin theta - mu cos theta). Our friction is viscous below the cap (c_t <= 200 N s/m per
contact, capped at mu f_n), so a held block creeps at m g sin theta / (4 c_t), under 1 mm/s here. A block
whose feet are close together tips over the downhill feet instead, above atan(d / h) (d the feet's
half-spacing, h the centre's height over the feet's tops).
"""
import math

import numpy as np
import pytest
import warp as wp
from warp_hand.kernels.contact import bone_object_contact
from warp_hand.kernels.object_body import object_step

from warp_hand.model import HandBuilder

FOOT_RADIUS = 0.005
PRISM, CUBE = 3, 1  # assets/objects.json: the prism lies with its 9 cm axis downhill, 4 cm high; the cube is 5 cm


def feet(dx: float, dy: float) -> list[tuple[float, float]]:
    return [(-dx, -dy), (-dx, dy), (dx, -dy), (dx, dy)]


def slide_on_incline(theta_deg: float, seconds: float, shape: int = PRISM,
                     where=feet(0.015, 0.04)) -> tuple[np.ndarray, np.ndarray, float]:
    """A block on four feet, gravity turned by theta about x (downhill -y). Returns the block's position and
    velocity after `seconds`, and its largest rotation angle [rad] on the way."""
    model = HandBuilder("skeleton").finalize(1, "cpu")
    model.set_object_shapes([shape])
    p = model.params
    h = p.dt
    half = float(model.obj_size.numpy()[0][2])
    th = math.radians(theta_deg)
    g = 9.81 * np.array([0.0, -math.sin(th), -math.cos(th)])
    nb = len(where)

    def arr(x, dtype, shape=None):
        return wp.array(np.asarray(x, dtype=np.float32).reshape(shape) if shape else x, dtype=dtype, device="cpu")

    body_length = wp.zeros(nb, dtype=float, device="cpu")
    body_radius = wp.full(nb, FOOT_RADIUS, dtype=float, device="cpu")
    body_pos = arr([[x, y, 0.0] for x, y in where], wp.vec3, (1, nb, 3))
    body_rot = arr([[0.0, 0.0, 0.0, 1.0]] * nb, wp.quat, (1, nb, 4))
    zeros_b = wp.zeros((1, nb), dtype=wp.vec3, device="cpu")
    # resting on the feet at the static penetration of four springs
    z0 = half + FOOT_RADIUS - float(model.obj_mass.numpy()[0]) * 9.81 * math.cos(th) / (nb * p.contact_stiffness)
    pos = [arr([[0.0, 0.0, z0]], wp.vec3, (1, 3)), wp.zeros(1, dtype=wp.vec3, device="cpu")]
    rot = [arr([[0.0, 0.0, 0.0, 1.0]], wp.quat, (1, 4)), wp.zeros(1, dtype=wp.quat, device="cpu")]
    vel = [wp.zeros(1, dtype=wp.vec3, device="cpu") for _ in range(2)]
    omega = [wp.zeros(1, dtype=wp.vec3, device="cpu") for _ in range(2)]
    cpoint, cnormal, cvel = (wp.zeros((1, nb), dtype=wp.vec3, device="cpu") for _ in range(3))
    cpen = wp.zeros((1, nb), dtype=float, device="cpu")
    cforce = wp.zeros((1, nb), dtype=wp.vec3, device="cpu")
    no_count = wp.zeros(1, dtype=int, device="cpu")
    no_bits = wp.zeros((1, 1), dtype=wp.uint32, device="cpu")
    no_vec = wp.zeros((1, 1), dtype=wp.vec3, device="cpu")
    no_pen = wp.zeros((1, 1), dtype=float, device="cpu")
    push = wp.zeros(1, dtype=wp.vec3, device="cpu")
    max_angle = 0.0
    for k in range(int(round(seconds / h))):
        a, b = k % 2, (k + 1) % 2
        wp.launch(bone_object_contact, (1, nb), device="cpu",
                  inputs=[body_length, body_radius, model.obj_shape, model.obj_size, body_pos, body_rot, body_pos,
                          zeros_b, zeros_b, pos[a], rot[a]],
                  outputs=[cpoint, cnormal, cpen, cvel])
        wp.launch_tiled(object_step, dim=[1], block_dim=1, device="cpu",
                  inputs=[nb, model.obj_mass, model.obj_inertia, wp.vec3(*g), p.contact_stiffness, p.contact_damping,
                          p.friction, p.tangential_damping, 0, p.soft_m_eff, h, pos[a], rot[a], vel[a], omega[a],
                          cpoint, cnormal, cpen, cvel, no_count, no_bits, 1, no_vec, no_vec, no_pen, no_vec, push],
                  outputs=[cforce, no_vec, pos[b], rot[b], vel[b], omega[b]])
        q = rot[b].numpy()[0]
        max_angle = max(max_angle, 2.0 * math.acos(min(1.0, abs(float(q[3])))))
    last = int(round(seconds / h)) % 2
    return pos[last].numpy()[0], vel[last].numpy()[0], max_angle


@pytest.mark.parametrize("theta", [20.0, 36.0])
def test_block_holds_below_the_friction_angle(theta):
    """Below atan(0.8) the prism stays put (to the creep of the viscous friction, under 1 mm in 0.5 s)."""
    x, v, angle = slide_on_incline(theta, 0.5)
    assert abs(x[1]) < 1e-3 and abs(v[1]) < 2e-3
    assert abs(x[0]) < 1e-4 and angle < 0.01


@pytest.mark.parametrize("theta, t1, t2", [(41.0, 0.03, 0.08), (50.0, 0.02, 0.05)])
def test_block_slides_above_the_friction_angle_with_coulomb_acceleration(theta, t1, t2):
    """Above atan(0.8) the prism slides down with a = g (sin theta - mu cos theta): its acceleration
    between t1 and t2 (after the first 20 ms, in which the viscous friction's damping is still rising to
    the cap, and before it has slid 5 mm, when its uphill feet would near its edge) gives mu within 0.01."""
    x1, v1, _ = slide_on_incline(theta, t1)
    x2, v2, angle = slide_on_incline(theta, t2)
    th = math.radians(theta)
    a = -(v2[1] - v1[1]) / (t2 - t1)
    mu = (math.sin(th) - a / 9.81) / math.cos(th)
    assert mu == pytest.approx(0.8, abs=0.01)
    assert -0.005 < x2[1] < -0.001 and abs(v2[0]) < 1e-4 and angle < 0.01


def test_cube_on_close_feet_tips_over_above_atan_d_over_h():
    """Feet 1.5 cm either side of the 5 cm cube's centre: it tips over the downhill pair above
    atan(0.015 / 0.025) = 31.0 degrees (below the friction angle) and stands below it."""
    close = feet(0.015, 0.015)
    _, _, stands = slide_on_incline(28.0, 0.5, CUBE, close)
    x, _, tips = slide_on_incline(34.0, 0.5, CUBE, close)
    assert stands < 0.01
    assert tips > 0.5 and x[1] < -0.01
