"""The experiment metrics of warp_hand/evaluation.py on sequences and poses with known answers."""
from types import SimpleNamespace

import numpy as np

from warp_hand.evaluation import ARM_STILL_RAD, _jerk, _penetration, _tremble, arm_jitter, summarize


def test_jerk_of_a_cubic_is_six_times_its_coefficient():
    dt = 0.04
    t = np.arange(12) * dt
    q = np.zeros((12, 2, 3))
    q[:, 0, :] = (2.0 * t**3)[:, None]  # jerk 12 rad/s^3 on every DOF
    q[:, 1, :] = (-1.0 * t**3 + 5 * t**2)[:, None]  # jerk |-6|; the quadratic part adds none
    q[8:, 1, :] = np.nan  # env 1's episode ended after 8 decisions
    j = _jerk(q, dt)
    assert np.allclose(j, [12.0, 6.0], rtol=1e-6)
    assert np.isnan(_jerk(q[:3], dt)).all()  # fewer than 4 decisions: no third difference


def test_tremble_counts_rate_sign_changes_per_joint_and_second():
    dt = 0.04
    qd = np.ones((10, 2, 4))
    qd[::2, 0, :] = -1.0  # env 0: the rate flips sign at every decision: 9 flips in 10 decisions
    q = np.zeros((10, 2, 4))
    rate = _tremble(q, qd, dt)
    assert np.isclose(rate[0], 9 / (10 * dt)) and rate[1] == 0.0


def test_penetration_of_two_overlapping_parallel_capsules():
    spec = SimpleNamespace(body_length=np.array([0.04, 0.04]), body_radius=np.array([0.01, 0.008]))
    P = np.array([[[0.0, 0.0, 0.0], [0.015, 0.0, 0.0]],   # 1.5 cm apart: overlap 1.8 - 1.5 = 0.3 cm
                  [[0.0, 0.0, 0.0], [0.030, 0.0, 0.0]]])  # 3 cm apart: none
    R = np.tile(np.eye(3), (2, 2, 1, 1))
    depth = _penetration(P, R, spec, np.array([[0, 1]]))
    assert np.allclose(depth, [0.003, 0.0], atol=1e-9)
    # turned 90 degrees about z, the second capsule runs along -x from x = 1.5 cm through the first one's axis
    # (at its origin): the segments cross, so the overlap is both radii
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    R2 = R.copy()
    R2[0, 1] = Rz
    assert np.isclose(_penetration(P[:1], R2[:1], spec, np.array([[0, 1]]))[0], 0.018)
    # lifted 2.5 cm along z it passes over the first at 2.5 cm: no overlap; 1.2 cm: 1.8 - 1.2 = 0.6 cm
    for lift, want in ((0.025, 0.0), (0.012, 0.006)):
        P2 = P[:1].copy()
        P2[0, 1, 2] = lift
        assert np.isclose(_penetration(P2, R2[:1], spec, np.array([[0, 1]]))[0], want, atol=1e-9)


def test_segment_distance_against_brute_force():
    from warp_hand.evaluation import _segment_distance

    rng = np.random.default_rng(0)
    p1, d1, p2, d2 = (rng.normal(size=(200, 3)) for _ in range(4))
    d1[:10] = d2[:10] * 0.5  # parallel pairs
    s = np.linspace(0, 1, 401)
    brute = np.linalg.norm((p1[:, None, None] + d1[:, None, None] * s[None, :, None, None])
                           - (p2[:, None, None] + d2[:, None, None] * s[None, None, :, None]), axis=-1).min((1, 2))
    got = _segment_distance(p1, d1, p2, d2)
    grid = (np.linalg.norm(d1, axis=1) + np.linalg.norm(d2, axis=1)) / 400  # the grid's worst miss
    assert np.all(got <= brute + 1e-9) and np.all(brute - got <= grid)


def test_summarize_means_per_shape_and_ignores_missing_values():
    rows = [{"shape": "sphere", "success": 1.0, "held_s": 0.5, "first_contact_s": np.nan, "slip_mm": 1.0,
             "jerk": 2.0, "tremble_per_s": 0.0, "penetration_mm": 0.0},
            {"shape": "sphere", "success": 0.0, "held_s": 0.0, "first_contact_s": 0.2, "slip_mm": 3.0,
             "jerk": 4.0, "tremble_per_s": 1.0, "penetration_mm": 2.0},
            {"shape": "cube", "success": 1.0, "held_s": 1.0, "first_contact_s": np.nan, "slip_mm": 0.0,
             "jerk": 0.0, "tremble_per_s": 0.0, "penetration_mm": 0.0}]
    s = summarize(rows)
    assert s["sphere"]["episodes"] == 2 and s["sphere"]["success"] == 0.5 and s["sphere"]["slip_mm"] == 2.0
    assert s["sphere"]["first_contact_s"] == 0.2  # the NaN is left out
    assert s["cube"]["first_contact_s"] is None  # no value at all
    assert s["all"]["episodes"] == 3 and np.isclose(s["all"]["success"], 2 / 3)
    assert "capsule" not in s


def test_arm_jitter_counts_direction_reversals_per_joint_and_second():
    """Counted by hand, at 0.1 s ticks, one joint per env. Env 0 moves up, down, up, a wobble below
    ARM_STILL_RAD (still), still, down, down: reversals at ticks 2, 3 and 6 (the still ticks between an up and
    a down do not hide the reversal), so 3 over 0.7 s. Env 1 moves up, stays, moves up, then its episode ends
    (NaN): no reversal over 0.3 s."""
    d = 0.01  # rad, above ARM_STILL_RAD (0.1 degree = 0.0017 rad)
    q0 = np.concatenate([[0.0], np.cumsum([d, -d, d, 0.2 * ARM_STILL_RAD, 0.0, -d, -d])])
    q1 = np.array([0.0, d, d, 2 * d] + [np.nan] * 4)
    q = np.stack([q0, q1], axis=1)[:, :, None]  # (ticks + 1, env, joints)
    assert np.allclose(arm_jitter(q, 0.1), [3 / 0.7, 0.0])
    # two joints: the rate is per joint (env 0's reversals on one joint, the other still)
    q2 = np.concatenate([q[:, :1], np.zeros_like(q[:, :1])], axis=2)
    assert np.allclose(arm_jitter(q2, 0.1), [3 / 0.7 / 2])
