"""Object flight and hand-object contact: analytic ballistics, a sphere resting in the palm, a held grasp."""
import math

import numpy as np

from warp_hand.model import HandBuilder
from warp_hand.rotations import quat_axis_angle, quat_mul, quat_to_matrix
from warp_hand.scenarios import GRASP_POSE, OPEN_POSE, palm_frame, palm_up_rotation, pose_vector, reset_all
from warp_hand.sim import HandSim

FAR = np.array([0.0, 50.0, 0.0])  # a wrist far from the objects


def test_free_flight_is_ballistic():
    """Four shapes in free flight: position equals the analytic parabola up to semi-implicit Euler's
    known offset g h t / 2, and exactly the discrete solution; spin about a principal axis is exact."""
    model = HandBuilder("skeleton").finalize(4, "cpu")
    model.set_object_shapes([0, 1, 2, 3])
    sim = HandSim(model, substeps=50)
    p0 = np.array([[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [2.0, 1.0, 0.0], [3.0, 1.0, 0.0]])
    v0 = np.array([[1.0, 3.0, 0.5], [-2.0, 1.0, 0.0], [0.0, 0.0, -2.0], [0.5, 4.0, 1.0]])
    omega = np.array([[0.0, 0.0, 7.0], [0.0, 5.0, 0.0], [0.0, 9.0, 0.0], [3.0, 0.0, 0.0]])  # principal axes
    reset_all(sim, np.zeros(model.num_links), FAR, [0, 0, 0, 1], p0, v0, obj_omega=omega)
    g = np.array(model.params.gravity)
    h = model.params.dt
    for k in range(1, 11):
        sim.step()
        n = 50 * k
        t = n * h
        pos = sim.state.obj_pos.numpy()
        exact_discrete = p0 + v0 * t + g * h * h * n * (n + 1) / 2.0
        analytic = p0 + v0 * t + 0.5 * g * t * t
        assert np.abs(pos - exact_discrete).max() < 2e-5
        assert np.abs(pos - analytic).max() <= 0.5 * 9.81 * h * t + 2e-5
        assert np.allclose(sim.state.obj_vel.numpy(), v0 + g * t, atol=2e-5)
    rot = sim.state.obj_rot.numpy()
    for e in range(4):
        w = omega[e]
        expect = quat_axis_angle(w / np.linalg.norm(w), np.linalg.norm(w) * 0.5)
        assert abs(abs(np.dot(rot[e], expect)) - 1.0) < 1e-5
    assert np.allclose(sim.state.obj_omega.numpy(), omega, atol=1e-5)


def drop_sphere(sim, steps):
    model = sim.model
    wrist = np.array([0.0, 1.0, 0.0])
    rot = palm_up_rotation()
    centre, _normal = palm_frame(wrist, rot)
    start = centre + np.array([0.0, 0.035 + 0.05, 0.0])
    reset_all(sim, pose_vector(model, OPEN_POSE), wrist, rot, start, [0.0, 0.0, 0.0])
    track, pen = [], []
    for _ in range(steps):
        sim.step()
        track.append(sim.state.obj_pos.numpy()[0].copy())
        pen.append(sim.derived.contact_pen.numpy()[0].max())
    return np.array(track), np.array(pen), wrist, rot


def test_sphere_dropped_into_palm_comes_to_rest():
    model = HandBuilder("skeleton").finalize(1, "cpu")
    sim = HandSim(model, substeps=10)
    e0 = None
    track, pen, wrist, rot = drop_sphere(sim, 1)
    e0 = sim.energy()[0]
    track, pen, _, _ = drop_sphere(sim, 150)  # 1.5 s
    assert np.isfinite(track).all()
    speed = np.linalg.norm(sim.state.obj_vel.numpy()[0])
    assert speed < 2e-3, f"still moving at {speed:.2e} m/s"
    drift = np.linalg.norm(track[-1] - track[-50])  # over the last 0.5 s
    assert drift < 5e-4, f"drifts {drift * 1e3:.2f} mm in 0.5 s"
    assert pen.max() < 2e-3, f"largest penetration {pen.max() * 1e3:.2f} mm"  # measured 0.8 mm at impact
    assert pen[-50:].max() < 1e-4, f"resting penetration {pen[-50:].max() * 1e3:.3f} mm"  # measured 0.02 mm
    # it rests in the hand: within 6 cm of the palm centre, in front of the palm
    centre, normal = palm_frame(wrist, rot)
    rel = track[-1] - centre
    assert np.linalg.norm(rel) < 0.06 and np.dot(rel, normal) > 0.02
    assert sim.energy()[0] < e0 + 1e-3  # no energy gained


def test_fingers_hold_sphere_against_gravity_for_2s():
    """Env 0 closes the fingers on a sphere resting in the palm, then the wrist turns the fingers down
    and holds still for 2 s; env 1 does the same with the hand left open and must drop it."""
    model = HandBuilder("skeleton").finalize(2, "cpu")
    sim = HandSim(model, substeps=10)
    wrist = np.array([0.0, 1.0, 0.0])
    rot = palm_up_rotation()
    centre, _ = palm_frame(wrist, rot)
    q_open = pose_vector(model, OPEN_POSE)
    reset_all(sim, q_open, wrist, rot, centre + np.array([0.0, 0.085, 0.0]), [0.0, 0.0, 0.0])
    for _ in range(60):  # settle in the palm, 0.6 s
        sim.step()
    q_grasp = pose_vector(model, GRASP_POSE)
    targets = np.stack([q_grasp, q_open]).astype(np.float32)
    for i in range(40):  # close over 0.3 s (env 1 stays open)
        a = min(1.0, (i + 1) / 30)
        sim.control.q_target.assign((q_open + (targets - q_open) * a).astype(np.float32))
        sim.step()
    import warp as wp

    for k in range(50):  # turn the fingers down over 0.5 s
        r = quat_mul(quat_axis_angle([1, 0, 0], -math.radians(80) * (k + 1) / 50), rot)
        sim.set_wrist_target(wp.array([wrist, wrist], dtype=wp.vec3), wp.array([r, r], dtype=wp.quat))
        sim.step()
    sim.control.wrist_omega_cmd.zero_()
    sim.control.wrist_vel_cmd.zero_()

    def rel():
        R = [quat_to_matrix(q) for q in sim.state.wrist_rot.numpy()]
        d = sim.state.obj_pos.numpy() - sim.state.wrist_pos.numpy()
        return np.stack([R[e].T @ d[e] for e in range(2)])

    r0 = rel()
    for _ in range(200):  # hold for 2 s
        sim.step()
    drift = np.linalg.norm(rel() - r0, axis=1)
    contacts = (sim.derived.contact_pen.numpy() > 0).sum(1)
    R_w = quat_to_matrix(sim.state.wrist_rot.numpy()[0])
    assert np.dot(R_w[:, 1], [0, -1, 0]) > 0.9  # fingers point down: gravity pulls out of the palm
    assert drift[0] < 5e-3 and contacts[0] >= 2, f"grasp lost the sphere: drift {drift[0]:.3f} m"
    assert np.linalg.norm(sim.state.obj_vel.numpy()[0]) < 1e-2
    assert drift[1] > 0.05, "the open hand held the sphere too: the check cannot tell a grasp from none"
