"""The hand-over measurement (warp_hand/handover.py) against a throw worked out by hand: a still arm, so the
palm is where the arm's host forward kinematics puts it, and the object flies the analytic ballistic path."""
import numpy as np
import torch

from warp_hand.arm import ArmSpec
from warp_hand.envs.timing import TimingConfig, TimingEnv
from warp_hand.evaluation import SHAPES
from warp_hand.handover import measure, summarize
from warp_hand.heuristics import MetaHeuristic
from warp_hand.rotations import quat_to_matrix
from warp_hand.scenarios import PALM_CENTRE


def still(k):
    return lambda obs: torch.zeros(obs.shape[0], k)


def test_handover_state_of_a_known_throw():
    env = TimingEnv(1, still(7), still(17), "cpu", TimingConfig(hand="skeleton", seed=3))
    q = np.radians(env.reactive_env.cfg.start_pose_deg)
    wpos, wquat = ArmSpec.load().fk(q)
    R = quat_to_matrix(wquat)
    palm = wpos + R @ np.asarray(PALM_CENTRE)
    normal = R[:, 2]
    # thrown from 2 m ahead to a point 20 cm off the palm along its normal: it passes the palm, never touches it
    start = palm + np.array([0.3, 0.4, 2.0])
    target = palm + 0.2 * normal
    speed = 2.0
    env.set_throws(torch.tensor([0]), torch.tensor(start[None], dtype=torch.float32),
                   torch.tensor(target[None], dtype=torch.float32), speed)
    v0 = env.reactive_env.obj_vel[0].numpy().astype(float)
    m = measure(env, MetaHeuristic(0.24))
    g = np.array([0.0, -9.81, 0.0])
    tick = 17e-3
    dt = 1e-3

    def path(t):  # the 1 kHz semi-implicit Euler steps of a free flight (v += g dt, then x += v dt), in closed
        n = round(t / dt)  # form; test_contact.py checks them against the exact parabola
        return start + v0 * t + g * dt * dt * n * (n + 1) / 2

    # the meta brain sees the state after each tick and starts the proactive brain on the first one within
    # 24 cm, whose first decision sees that state: the measured one
    k = next(k for k in range(200) if np.linalg.norm(path(k * tick) - palm) <= 0.24)
    t = k * tick
    rel, vel = path(t) - palm, v0 + g * t
    assert abs(m["dist_m"][0] - np.linalg.norm(rel)) < 2e-4
    assert abs(m["rel_speed_m_s"][0] - np.linalg.norm(vel)) < 1e-2
    approach = np.degrees(np.arccos(np.dot(-vel, normal) / np.linalg.norm(vel)))
    assert abs(m["approach_deg"][0] - approach) < 0.5
    assert m["in_front"][0] == (np.dot(rel, normal) > 0)
    lrel, lvel = R.T @ rel, R.T @ vel  # palm frame: this path does not come back to the palm's plane
    assert lrel[2] * lvel[2] > 0 and np.isnan(m["aim_offset_m"][0])
    tang = np.hypot(lvel[0], lvel[1])  # the velocity's part along the palm, by hand
    want = ("head-on (< 17 deg)" if tang < 0.3 * np.linalg.norm(lvel) else "sideways" if abs(lvel[0]) > abs(lvel[1])
            else "towards the fingertips" if lvel[1] > 0 else "towards the wrist")
    assert m["along_palm"][0] == want
    assert abs(m["palm_up"][0] - normal[1]) < 1e-4 and abs(m["fingers_up"][0] - R[1, 1]) < 1e-4  # a still arm
    assert not m["held"][0]  # still fingers, the object flies past
    s = summarize(m)
    assert s["proactive_started"] == 1 and s["held"] == 0.0 and len(s["approach_deg"]) == 5
    assert s["along_palm"] == {want: 1.0}
    assert m["shape"][0] == env.reactive_env.shape[0] and s["held_by_shape"] == {SHAPES[m["shape"][0]]: 0.0}


def test_held_is_summarized_per_shape_and_averaged_over_the_shapes_thrown():
    """6 envs: 2 spheres (1 held), 3 cubes (3 held), 1 prism (none held), no capsule: overall 4 of 6; per shape
    1/2, 1, 0; their mean 0.5, which weighs each shape thrown alike."""
    m = {"dist_m": np.full(6, 0.2), "held": np.array([True, False, True, True, True, False]),
         "shape": np.array([0, 0, 1, 1, 1, 3])}
    for k in ("rel_speed_m_s", "approach_deg", "palm_up", "fingers_up", "aim_offset_m"):
        m[k] = np.zeros(6)
    m["in_front"], m["along_palm"] = np.ones(6, bool), np.full(6, "sideways", dtype=object)
    s = summarize(m)
    assert s["held"] == 4 / 6 and s["held_by_shape"] == {"sphere": 0.5, "cube": 1.0, "prism": 0.0}
    assert s["held_shape_mean"] == 0.5 and s["thrown_by_shape"] == {"sphere": 2, "cube": 3, "prism": 1}


def test_path_offset_worked_by_hand():
    """Palm frame, z along the normal: straight in 3 cm off centre; from 10 cm at 1 m/s in with 0.5 m/s along x
    (0.1 s to the plane, 5 cm along x); moving away from the plane, or behind it moving further: NaN."""
    from warp_hand.envs.reactive import path_offset

    local = torch.tensor([[0.03, 0.0, 0.1], [0.0, 0.0, 0.1], [0.0, 0.0, 0.1], [0.0, 0.0, -0.1]])
    vel = torch.tensor([[0.0, 0.0, -1.0], [0.5, 0.0, -1.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    off = path_offset(local, vel).numpy()
    assert np.allclose(off[:2], [0.03, 0.05], atol=1e-6) and np.isnan(off[2:]).all()


def test_envs_whose_proactive_brain_never_starts_are_left_out():
    env = TimingEnv(2, still(7), still(17), "cpu", TimingConfig(hand="skeleton", seed=3))
    m = measure(env, lambda obs: -torch.ones(obs.shape[0], 2))  # never starts either brain
    assert np.isnan(m["dist_m"]).all() and not m["held"].any()
    assert summarize(m)["proactive_started"] == 0


def test_command_line_errors_are_one_line_and_exit_2(tmp_path, capsys):
    import pytest

    from warp_hand.handover import main

    for argv, msg in ((["--throws", "0"], "--throws must be at least 1"),
                      (["--policies", str(tmp_path)], "no reactive policy"),
                      (["--device", "cuda:7"], "unknown or unavailable device")):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 2 and msg in capsys.readouterr().err


def test_record_keeps_stdout_one_json_document(tmp_path, capsys):
    """With --record the summary is still the whole of stdout (a script reads it with json.loads); the line about
    the written bank goes to stderr."""
    import json

    from warp_hand.envs.handover_bank import HandoverBank
    from warp_hand.handover import main

    out = tmp_path / "bank.npz"
    code = main(["--throws", "2", "--hand", "skeleton", "--seed", "5", "--record", str(out)])
    io = capsys.readouterr()
    summary = json.loads(io.out)
    assert code == 0 and summary["proactive_started"] >= 1, "the test needs a throw whose proactive brain started"
    assert (summary["aim_gain"], summary["aim_deadband_m"]) == (0.5, 0.05)  # the defaults, as `catch` runs them
    assert f"{summary['proactive_started']} hand-overs written to {out}" in io.err
    assert HandoverBank(str(out), 4, "cpu").size == summary["proactive_started"]
