"""Recorded hand-overs (warp_hand/envs/handover_bank.py, ProactiveConfig.handover_bank): the proactive env started
from a pipeline's hand-over sees the geometry the pipeline measured (through the arm's host kinematics there,
the Warp state here), draws entries of the curriculum's shape, and a bad bank file is one clear error."""
import json

import numpy as np
import pytest
import torch

from warp_hand.arm import ArmSpec
from warp_hand.envs.handover_bank import KEYS, BankError, load, save
from warp_hand.envs.proactive import ProactiveConfig, ProactiveEnv
from warp_hand.envs.reactive import path_offset
from warp_hand.envs.timing import TimingConfig, TimingEnv
from warp_hand.handover import bank_entries, measure
from warp_hand.heuristics import MetaHeuristic
from warp_hand.rotations import quat_to_matrix
from warp_hand.scenarios import PALM_CENTRE


def still(k):
    return lambda obs: torch.zeros(obs.shape[0], k)


def synthetic(shapes, **changes):
    """A valid bank: entry i has rel_pos (0, 0.1, 0.01 i), so that a draw can be told by its z."""
    n = len(shapes)
    quat = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    arrays = {"shape": np.asarray(shapes, dtype=np.int64), "wrist_rot": quat, "obj_rot": quat.copy(),
              "rel_pos": np.stack([[0.0, 0.1, 0.01 * i] for i in range(n)]),
              "rel_vel": np.tile([0.0, -4.0, 0.0], (n, 1)),
              "obj_omega": np.zeros((n, 3)), "held": np.zeros(n, bool)}
    arrays.update(changes)
    return arrays


def test_a_pipeline_hand_over_replays_with_the_geometry_the_pipeline_measured(tmp_path):
    env = TimingEnv(3, still(7), still(17), "cpu", TimingConfig(hand="skeleton", seed=3))
    wpos, wquat = ArmSpec.load().fk(np.radians(env.reactive_env.cfg.start_pose_deg))
    R0 = quat_to_matrix(wquat)
    palm0 = wpos + R0 @ np.asarray(PALM_CENTRE)
    # three throws from 2-2.5 m at points near the still arm's palm: each comes within the heuristic's 24 cm
    start = palm0 + np.array([[0.3, 0.4, 2.0], [-0.4, 0.2, 2.2], [0.1, -0.1, 2.5]])
    target = palm0 + np.array([[0.02, 0.0, 0.05], [-0.03, 0.04, 0.0], [0.0, -0.02, 0.1]]) @ R0.T  # palm frame
    env.set_throws(torch.tensor([0, 1, 2]), torch.tensor(start, dtype=torch.float32),
                   torch.tensor(target, dtype=torch.float32), 2.0)
    m = measure(env, MetaHeuristic(0.24))
    entries = bank_entries(m)
    assert len(entries["shape"]) == 3
    path = str(tmp_path / "bank.npz")
    save(path, entries)
    shapes = tuple(sorted(set(entries["shape"].tolist())))
    pro = ProactiveEnv(32, "cpu", ProactiveConfig(hand="skeleton", shapes=shapes, handover_bank=path, seed=1))
    rot = pro._wrist_rot.numpy().astype(float)
    R = np.stack([quat_to_matrix(q) for q in rot])
    palm = pro._wrist_pos.numpy() + np.einsum("eij,j->ei", R, np.asarray(PALM_CENTRE))
    assert np.allclose(palm, np.asarray(pro.cfg.base_pos) + PALM_CENTRE, atol=1e-5)  # the palm centre stays put
    rel = pro._obj[0].numpy() - palm
    vel = pro._obj[2].numpy()
    local, vlocal = np.einsum("eji,ej->ei", R, rel), np.einsum("eji,ej->ei", R, vel)  # wrist frame
    ok = ~np.isnan(m["dist_m"])
    seen = set()
    for e in range(pro.num_envs):
        k = int(np.argmin(np.abs(m["dist_m"][ok] - np.linalg.norm(rel[e]))))  # which hand-over this env drew
        seen.add(k)
        assert abs(np.linalg.norm(rel[e]) - m["dist_m"][ok][k]) < 1e-5
        assert abs(np.linalg.norm(vel[e]) - m["rel_speed_m_s"][ok][k]) < 1e-4
        approach = np.degrees(np.arccos(np.clip(-vlocal[e, 2] / np.linalg.norm(vlocal[e]), -1, 1)))
        assert abs(approach - m["approach_deg"][ok][k]) < 0.05
        assert abs(R[e, 1, 2] - m["palm_up"][ok][k]) < 1e-4 and abs(R[e, 1, 1] - m["fingers_up"][ok][k]) < 1e-4
        off = path_offset(torch.tensor(local[e:e + 1]), torch.tensor(vlocal[e:e + 1])).numpy()[0]
        assert np.isnan(off) == np.isnan(m["aim_offset_m"][ok][k])
        assert np.isnan(off) or abs(off - m["aim_offset_m"][ok][k]) < 1e-4
        assert pro.model.obj_shape.numpy()[e] == entries["shape"][k]
    assert len(seen) == len(entries["shape"])  # 32 draws over a few entries reach every one


def test_draws_take_the_curriculum_shape_and_repeat_with_the_seed(tmp_path):
    path = str(tmp_path / "bank.npz")
    shapes = [0, 0, 1, 0, 1]
    save(path, synthetic(shapes))

    def drawn(seed, lesson=(0, 1)):
        env = ProactiveEnv(64, "cpu", ProactiveConfig(hand="skeleton", shapes=lesson, handover_bank=path, seed=seed))
        z = env._obj[0].numpy()[:, 2] - (env.cfg.base_pos[2] + PALM_CENTRE[2])
        idx = np.rint(z / 0.01).astype(int)
        assert np.array_equal(env.bank_entry.numpy(), idx)  # bank_entry names the file's entry
        return idx, env.model.obj_shape.numpy()

    idx, shape = drawn(0)
    assert all(shapes[i] == s for i, s in zip(idx, shape))  # each env's entry is of its own shape
    assert set(idx) == set(range(5))
    again, _ = drawn(0)
    other, _ = drawn(1)
    assert np.array_equal(idx, again) and not np.array_equal(idx, other)
    sphere_only, s = drawn(0, lesson=(0,))
    assert set(s) == {0} and set(sphere_only) == {0, 1, 3}
    with pytest.raises(BankError, match="no entry of shape id"):
        ProactiveEnv(4, "cpu", ProactiveConfig(hand="skeleton", shapes=(0, 2), handover_bank=path))


def test_a_reset_draws_a_new_entry(tmp_path):
    """The draw depends on the env's episode count: an env that starts again gets another hand-over."""
    path = str(tmp_path / "bank.npz")
    save(path, synthetic([0] * 50))
    env = ProactiveEnv(8, "cpu", ProactiveConfig(hand="skeleton", shapes=(0,), handover_bank=path))
    first = env._obj[0].numpy().copy()
    env._reset(torch.ones(8, dtype=torch.bool))
    assert (np.abs(env._obj[0].numpy() - first).max(axis=1) > 1e-6).sum() >= 6  # 50 entries: a repeat is rare


def test_bad_bank_files_are_one_clear_error(tmp_path):
    good = str(tmp_path / "good.npz")
    save(good, synthetic([0, 1]))
    assert not list(tmp_path.glob("*.part"))  # written through a rename
    assert set(load(good)) >= set(KEYS)
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(open(good, "rb").read()[:200])
    cases = {str(tmp_path / "absent.npz"): "does not exist", str(truncated): "cannot be read"}
    for name, arrays, why in (("nan", synthetic([0, 1], rel_vel=np.full((2, 3), np.nan)), "NaN"),
                              ("ids", synthetic([0, 7]), "shape ids must be"),
                              ("wide", synthetic([0, 1], rel_pos=np.zeros((2, 4))), "rel_pos has shape")):
        p = tmp_path / f"{name}.npz"
        np.savez(p, version=np.int64(1), **arrays)
        cases[str(p)] = why
    old = tmp_path / "old.npz"
    np.savez(old, version=np.int64(0), **synthetic([0]))
    cases[str(old)] = "not of format 1"
    for path, why in cases.items():
        with pytest.raises(BankError, match=why) as e:
            load(path)
        assert path in str(e.value)


def test_training_with_a_missing_bank_stops_before_writing(tmp_path):
    from train.run import train

    cfg = tmp_path / "cfg.json"
    cfg.write_text(json.dumps({"env": {"handover_bank": str(tmp_path / "absent.npz")}}))
    out = tmp_path / "run"
    with pytest.raises(ValueError, match="does not exist"):
        train("proactive", str(out), num_envs=2, max_iterations=1, config=str(cfg), hand="skeleton", progress=False)
    assert not out.exists()


def test_in_order_replays_every_entry_once_with_its_shape(tmp_path):
    path = str(tmp_path / "bank.npz")
    shapes = [2, 0, 3, 1, 0, 2]
    save(path, synthetic(shapes))
    env = ProactiveEnv(6, "cpu", ProactiveConfig(hand="skeleton", shapes=(1,), handover_bank=path,
                                                 handover_bank_order="in_order"))
    z = env._obj[0].numpy()[:, 2] - (env.cfg.base_pos[2] + PALM_CENTRE[2])
    assert np.array_equal(np.rint(z / 0.01).astype(int), np.arange(6))
    assert env.model.obj_shape.numpy().tolist() == shapes  # the bank's shapes, not the lesson's
    assert env.bank_entry.tolist() == list(range(6))  # the entries' indices in the file
    sizes = np.stack([s.size for s in env.model.objects.shapes])[shapes]
    assert np.allclose(env.model.obj_size.numpy(), sizes)
    assert np.allclose(env.model.obj_mass.numpy(), [env.model.objects.shapes[s].mass for s in shapes])


def test_in_order_after_a_reset_plays_the_next_entries(tmp_path):
    """Session 48: the construction starts episode 1, so a reset() after it (as the evaluation tools do) starts each
    env's 2nd episode, entry (e + num_envs) mod N: with fewer envs than entries, not entry e."""
    path = str(tmp_path / "bank.npz")
    save(path, synthetic([2, 0, 3, 1, 0, 2]))
    env = ProactiveEnv(4, "cpu", ProactiveConfig(hand="skeleton", handover_bank=path, handover_bank_order="in_order"))
    assert env.bank_entry.tolist() == [0, 1, 2, 3]
    env.reset()
    assert env.bank_entry.tolist() == [4, 5, 0, 1]
    z = env._obj[0].numpy()[:, 2] - (env.cfg.base_pos[2] + PALM_CENTRE[2])
    assert np.array_equal(np.rint(z / 0.01).astype(int), [4, 5, 0, 1])  # the entries' own throws


def test_with_a_still_arm_the_bank_keeps_the_objects_own_velocity():
    """A moving arm: the recorded velocity is the object's relative to the palm (its norm the measured rel_speed);
    with arm_in_proactive "still" the palm stops as the proactive brain starts, and the bank keeps the object's own
    velocity, which differs from the relative one by the palm's speed."""
    def pushing_arm(obs):
        return torch.ones(obs.shape[0], 7) * 0.5

    gaps = {}
    for mode in ("brain", "still"):
        env = TimingEnv(4, pushing_arm, still(17), "cpu", TimingConfig(hand="skeleton", seed=3,
                                                                         arm_in_proactive=mode))
        ticks = []

        def meta(obs):  # the arm from the first tick, the proactive brain from the fifth, while the arm moves
            ticks.append(1)
            return torch.tensor([[1.0, 1.0 if len(ticks) >= 5 else -1.0]]).repeat(obs.shape[0], 1)

        m = measure(env, meta)
        ok = ~np.isnan(m["dist_m"])
        gaps[mode] = np.abs(np.linalg.norm(m["bank_rel_vel"][ok], axis=1) - m["rel_speed_m_s"][ok])
    assert gaps["brain"].max() < 1e-5 and gaps["still"].max() > 0.05


def test_a_shipped_bank_is_found_from_any_directory(tmp_path, monkeypatch):
    """The shipped policies' JSON names their banks "assets/handover/...", relative to a checkout; from another
    directory (an installed package) that name resolves to the package's copy, and a bank it lacks is still
    the one clear error."""
    monkeypatch.chdir(tmp_path)
    data = load("assets/handover/pipeline_shipped_s5.npz")
    assert len(data["shape"]) > 0
    with pytest.raises(BankError, match="nope.npz"):
        load("assets/handover/nope.npz")


def with_path(arrays, T=30, dt=0.017, vel=(0.0, 0.0, 0.0), omega_z=0.0, palm_vel=(0.0, 0.0, 0.0)):
    """arrays plus a wrist path: from the hand-over on, the wrist moves at the constant velocity vel [m/s] and turns
    about world z at omega_z [rad/s] from its wrist_rot (the identity in synthetic())."""
    n = len(arrays["shape"])
    t = dt * np.arange(1, T + 1)
    half = 0.5 * omega_z * t
    rot = np.stack([np.zeros(T), np.zeros(T), np.sin(half), np.cos(half)], 1)
    return {**arrays, "palm_vel": np.tile(palm_vel, (n, 1)), "wrist_path_pos": np.tile(np.outer(t, vel), (n, 1, 1)),
            "wrist_path_rot": np.tile(rot, (n, 1, 1)), "path_dt": dt}


def test_a_path_replay_moves_the_wrist_as_recorded(tmp_path):
    """handover_wrist "path": the wrist follows the bank's path (a straight line at 0.5 m/s while turning about z at
    2 rad/s: after k 40 ms steps it is 0.02 k m on and turned 0.08 k rad), holds its last pose past the path's end,
    and the object flies with its own velocity, rel_vel + palm_vel; "still" leaves the wrist where it starts."""
    path = str(tmp_path / "bank.npz")
    far = synthetic([0, 0], rel_pos=np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 0.6]]))  # never near: no drop ends it
    save(path, with_path(far, T=20, vel=(0.5, 0.0, 0.0), omega_z=2.0, palm_vel=(0.0, 1.0, 0.0)))
    assert load(path)["wrist_path_pos"].shape == (2, 20, 3)
    env = ProactiveEnv(2, "cpu", ProactiveConfig(hand="skeleton", shapes=(0,), handover_bank=path,
                                                 handover_wrist="path"))
    assert np.allclose(env._obj[2].numpy(), [0.0, -3.0, 0.0])  # rel_vel (0, -4, 0) + palm_vel (0, 1, 0)
    start = env.sim.state.wrist_pos.numpy().copy()
    zero = torch.zeros(2, env.num_actions)
    for k in range(1, 12):
        env.step(zero)
        s = env.sim.state
        t = min(0.04 * k, 20 * 0.017)  # the path ends at 0.34 s
        assert np.allclose(s.wrist_pos.numpy() - start, [[0.5 * t, 0.0, 0.0]] * 2, atol=1e-5), k
        angle = 2 * np.arccos(np.clip(s.wrist_rot.numpy()[:, 3], -1, 1))
        assert np.allclose(angle, 2.0 * t, atol=1e-4) and (s.wrist_rot.numpy()[:, 2] > 0).all(), k
    still = ProactiveEnv(2, "cpu", ProactiveConfig(hand="skeleton", shapes=(0,), handover_bank=path))
    first = still.sim.state.wrist_pos.numpy().copy()
    assert np.allclose(still._obj[2].numpy(), [0.0, -4.0, 0.0])
    still.step(zero)
    assert np.allclose(still.sim.state.wrist_pos.numpy(), first)


def test_the_pipeline_records_the_wrists_path_after_the_hand_over(tmp_path):
    """A moving arm: the recorded path is the wrist's offset from its hand-over position at each later tick (the
    first one a tick's motion, the last further on; the phase runs its hold_s, as a start beyond 24 cm does not end
    it), and rel_vel + palm_vel is the object's own velocity (the one
    the still-arm bank keeps, the same throws); with the arm stopped the path stands still and palm_vel is 0."""
    def pushing_arm(obs):
        return torch.ones(obs.shape[0], 7) * 0.5

    banks = {}
    for mode in ("brain", "still"):
        env = TimingEnv(4, pushing_arm, still(17), "cpu", TimingConfig(hand="skeleton", seed=3, arm_in_proactive=mode,
                                                                         hold_s=0.2, protime_ends_episode=False))
        ticks = []

        def meta(obs):
            ticks.append(1)
            return torch.tensor([[1.0, 1.0 if len(ticks) >= 5 else -1.0]]).repeat(obs.shape[0], 1)

        entries = bank_entries(measure(env, meta))
        banks[mode] = entries
        p = str(tmp_path / f"{mode}.npz")
        save(p, entries)
        assert load(p)["wrist_path_pos"].shape == (4, 13, 3)  # ceil(0.2 s / 17 ms) + 1 ticks
    b, s = banks["brain"], banks["still"]
    step = np.linalg.norm(b["wrist_path_pos"][:, 0], axis=1)
    assert (step > 1e-4).all() and (np.linalg.norm(b["wrist_path_pos"][:, -1], axis=1) > step).all()
    assert np.abs(s["wrist_path_pos"]).max() < 1e-6 and np.abs(s["palm_vel"]).max() == 0
    assert np.allclose(s["wrist_path_rot"], s["wrist_rot"][:, None], atol=1e-6)
    assert np.allclose(b["rel_vel"] + b["palm_vel"], s["rel_vel"], atol=1e-4)


def test_bad_paths_are_one_clear_error(tmp_path):
    """A partial path, a path of another length, a bad path_dt: one clear error; a format-1 bank (no path) still
    loads, and a path replay of it says it needs one."""
    for name, arrays, why in (("partial", {**synthetic([0]), "palm_vel": np.zeros((1, 3))}, "partial path"),
                              ("short", {**with_path(synthetic([0, 1])), "wrist_path_rot": np.zeros((2, 5, 4))},
                               "wrist_path_rot has shape"),
                              ("dt", with_path(synthetic([0]), dt=0.0), "path_dt must")):
        p = tmp_path / f"{name}.npz"
        with pytest.raises(ValueError, match=why):
            save(str(p), arrays)
        np.savez(p, version=np.int64(2), **arrays)
        with pytest.raises(BankError, match=why):
            load(str(p))
    v1 = tmp_path / "v1.npz"
    np.savez(v1, version=np.int64(1), **synthetic([0]))
    assert "palm_vel" not in load(str(v1))
    with pytest.raises(BankError, match="needs a handover_bank with the wrist's path"):
        ProactiveEnv(2, "cpu", ProactiveConfig(hand="skeleton", shapes=(0,), handover_bank=str(v1),
                                               handover_wrist="path"))


def test_banks_joined_by_pathsep_load_as_one_in_order(tmp_path):
    """"a:b" (os.pathsep) is one bank of a's entries then b's, as if the arrays had been saved together; files that
    disagree on the path (one without, another length) are one clear error, and a missing one is named."""
    import os

    a, b = with_path(synthetic([0, 1])), with_path(synthetic([2, 3, 1], held=np.ones(3, bool)))
    save(str(tmp_path / "a.npz"), a)
    save(str(tmp_path / "b.npz"), b)
    both = {k: np.concatenate([a[k], b[k]]) for k in a if k != "path_dt"}
    save(str(tmp_path / "ab.npz"), {**both, "path_dt": a["path_dt"]})
    joined = load(os.pathsep.join([str(tmp_path / "a.npz"), str(tmp_path / "b.npz")]))
    whole = load(str(tmp_path / "ab.npz"))
    assert sorted(joined) == sorted(whole)
    for k in whole:
        assert np.array_equal(joined[k], whole[k]) and joined[k].dtype == whole[k].dtype, k
    assert list(joined["shape"]) == [0, 1, 2, 3, 1] and list(joined["held"]) == [False, False, True, True, True]
    save(str(tmp_path / "short.npz"), with_path(synthetic([0]), T=10))
    save(str(tmp_path / "none.npz"), synthetic([0]))
    for other, why in (("short", "differ in length"), ("none", "some have the wrist's path")):
        with pytest.raises(BankError, match=why):
            load(os.pathsep.join([str(tmp_path / "a.npz"), str(tmp_path / f"{other}.npz")]))
    with pytest.raises(BankError, match="missing.npz"):
        load(os.pathsep.join([str(tmp_path / "a.npz"), str(tmp_path / "missing.npz")]))
    env = ProactiveEnv(5, "cpu", ProactiveConfig(hand="skeleton", handover_bank=os.pathsep.join(
        [str(tmp_path / "a.npz"), str(tmp_path / "b.npz")]), handover_bank_order="in_order", handover_wrist="path"))
    assert env.bank.size == 5
