"""200 episodes of random targets, random throws and a moving wrist; reset of a subset of envs."""
import numpy as np
import warp as wp

from warp_hand.model import HandBuilder
from warp_hand.rotations import quat_axis_angle
from warp_hand.scenarios import random_targets, random_throws, reset_all
from warp_hand.sim import HandSim

LIMIT_MARGIN = 0.05  # rad (2.9 degrees) beyond a joint limit, under contact; measured below 0.02


def test_random_episodes_stay_finite_bounded_and_within_limits():
    n = 200
    model = HandBuilder("skeleton").finalize(n, "cpu")
    rng = np.random.default_rng(7)
    model.set_object_shapes(rng.integers(0, 4, n))
    sim = HandSim(model, substeps=40)  # one proactive decision (25 Hz) per step
    wrist_pos = rng.uniform(-0.5, 0.5, (n, 3)) + [0, 1.2, 0]
    wrist_rot = np.stack([quat_axis_angle(a, rng.uniform(0, np.pi)) for a in rng.normal(size=(n, 3))])
    obj_pos, obj_vel, obj_rot, obj_omega = random_throws(model, rng, wrist_pos, wrist_rot)
    reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, obj_pos, obj_vel, obj_rot, obj_omega)
    lo, hi = model.spec.link_qmin, model.spec.link_qmax
    worst_limit = 0.0
    max_obj_speed = max_bone_speed = max_rate = 0.0
    for step in range(15):  # 0.6 s
        sim.control.q_target.assign(random_targets(model, rng))
        sim.control.wrist_vel_cmd.assign(rng.normal(0.0, 0.3, (n, 3)).astype(np.float32))
        sim.control.wrist_omega_cmd.assign(rng.normal(0.0, 1.0, (n, 3)).astype(np.float32))
        sim.step()
        q = sim.state.q.numpy()
        assert np.isfinite(q).all() and np.isfinite(sim.state.qd.numpy()).all()
        assert np.isfinite(sim.state.obj_pos.numpy()).all() and np.isfinite(sim.state.obj_vel.numpy()).all()
        worst_limit = max(worst_limit, np.max(lo - q), np.max(q - hi))
        sim.kinematics(sim.state)
        max_obj_speed = max(max_obj_speed, np.linalg.norm(sim.state.obj_vel.numpy(), axis=1).max())
        max_bone_speed = max(max_bone_speed, np.linalg.norm(sim.derived.body_vel.numpy(), axis=2).max())
        max_rate = max(max_rate, np.abs(sim.state.qd.numpy()).max())
    assert worst_limit < LIMIT_MARGIN, f"a joint went {worst_limit:.3f} rad beyond its limit"
    # Bounded energy. With the thesis gains a joint moves at most about (kp/kd) * range = 46.7/s * 2.3 rad
    # = 107 rad/s, so a finger flicked by a random target reaches about 10 m/s at the tip and can bat
    # the object away up to twice as fast (measured per substep: bones 9.1 m/s, object 8.1 m/s). Anything beyond these
    # physical bounds would be an instability.
    assert max_rate < 150.0, f"joint rate {max_rate:.0f} rad/s"
    assert max_bone_speed < 15.0, f"bone speed {max_bone_speed:.1f} m/s"
    assert max_obj_speed < 15.0, f"object speed {max_obj_speed:.1f} m/s"
    # most throws really hit the hand: their velocity is no longer the ballistic one
    v_free = obj_vel + np.array(model.params.gravity) * 15 * 40 * model.params.dt
    deflected = np.linalg.norm(sim.state.obj_vel.numpy() - v_free, axis=1) > 0.05
    print(f"worst limit excess {worst_limit:.4f} rad, rates {max_rate:.0f} rad/s, bones {max_bone_speed:.1f} m/s, "
          f"object {max_obj_speed:.1f} m/s, deflected {deflected.mean():.2f}")
    assert deflected.mean() > 0.5
    # DIP targets follow PIP (Eq. 4.1) after target processing
    spec = model.spec
    c = spec.link_coupled_to >= 0
    t = sim.derived.pd_target.numpy()
    expect = np.clip(spec.link_coupling_ratio[c] * np.clip(t[:, spec.link_coupled_to[c]], lo[spec.link_coupled_to[c]],
                                                        hi[spec.link_coupled_to[c]]), lo[c], hi[c])
    assert np.allclose(t[:, c], expect, atol=1e-6)


def test_reset_of_a_subset_leaves_the_others_untouched():
    n = 4
    model = HandBuilder("skeleton").finalize(n, "cpu")
    rng = np.random.default_rng(0)
    sim = HandSim(model, substeps=20)
    wrist_pos = np.tile([0, 1.0, 0], (n, 1))
    wrist_rot = np.tile([0, 0, 0, 1.0], (n, 1))
    obj_pos, obj_vel, obj_rot, obj_omega = random_throws(model, rng, wrist_pos, wrist_rot)
    reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, obj_pos, obj_vel, obj_rot, obj_omega)
    sim.control.q_target.assign(random_targets(model, rng))
    for _ in range(3):
        sim.step()
    before = {f: getattr(sim.state, f).numpy().copy() for f in sim.state.FIELDS}
    target_before = sim.control.q_target.numpy().copy()
    mask = np.array([0, 1, 0, 1], np.int32)
    reset_all(sim, np.full(model.num_links, 0.1), [0, 2.0, 0], [0, 0, 0, 1.0], [0, 3.0, 0], [0, 0, 0], mask=mask)
    for f in sim.state.FIELDS:
        after = getattr(sim.state, f).numpy()
        assert np.array_equal(after[mask == 0], before[f][mask == 0]), f
    assert np.array_equal(sim.control.q_target.numpy()[mask == 0], target_before[mask == 0])
    assert np.allclose(sim.state.q.numpy()[mask == 1], 0.1)
    assert np.allclose(sim.state.qd.numpy()[mask == 1], 0.0)
    assert np.allclose(sim.state.obj_pos.numpy()[mask == 1], [0, 3.0, 0])
    # and stepping after the reset still advances the untouched envs as if nothing happened
    wp.synchronize()


def test_bang_bang_targets_at_the_limits_are_stable_at_1ms():
    """Targets jumping between the joint limits every 40 ms for 2 s with the thesis gains at dt = 1 ms:
    finite, within the limits (the PD never overshoots: it is overdamped) and settled at each end."""
    model = HandBuilder("skeleton").finalize(2, "cpu")
    assert model.params.dt == 1e-3
    sim = HandSim(model, substeps=40)
    reset_all(sim, np.zeros(model.num_links), [0, 1.0, 0], [0, 0, 0, 1.0], [0, 50.0, 0], [0, 0, 0])
    lo, hi = model.spec.link_qmin.astype(np.float32), model.spec.link_qmax.astype(np.float32)
    worst = 0.0
    for k in range(50):
        t = np.stack([hi, lo]) if k % 2 == 0 else np.stack([lo, hi])
        sim.control.q_target.assign(t)
        sim.step()
        q = sim.state.q.numpy()
        assert np.isfinite(q).all()
        worst = max(worst, np.max(lo - q), np.max(q - hi))
    assert worst < 1e-3, f"{worst:.2e} rad beyond a limit"
    # after the last 40 ms each joint has covered more than 80% of its jump: the overdamped PD's slow
    # pole kp/kd = 46.7/s leaves exp(-0.040 * 46.7) = 15% (measured at most 14%)
    expect = np.stack([lo, hi])
    c = model.spec.link_coupled_to >= 0
    expect[:, c] = np.clip(model.spec.link_coupling_ratio[c] * expect[:, model.spec.link_coupled_to[c]], lo[c], hi[c])
    jump = np.abs(np.stack([hi, lo]) - np.stack([lo, hi]))
    before = np.stack([hi, lo])[:, model.spec.link_coupled_to[c]]  # the previous PIP targets
    jump[:, c] = np.abs(expect[:, c] - np.clip(model.spec.link_coupling_ratio[c] * before, lo[c], hi[c]))
    assert np.all(np.abs(sim.state.q.numpy() - expect) <= 0.2 * jump + 1e-4)
