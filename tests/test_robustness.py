"""Determinism, batch independence and a training run killed with SIGKILL (issue 9, issue 8 item 5)."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import torch

from warp_hand.model import HandBuilder
from warp_hand.rotations import quat_axis_angle
from warp_hand.scenarios import random_targets, random_throws, reset_all
from warp_hand.sim import HandSim


def _soft_episode(n, seed, steps=3):
    model = HandBuilder("soft").finalize(n, "cpu")
    rng = np.random.default_rng(seed)
    model.set_object_shapes(rng.integers(0, 4, n))
    sim = HandSim(model, substeps=20)
    wrist_pos = rng.uniform(-0.2, 0.2, (n, 3)) + [0, 1.2, 0]
    wrist_rot = np.stack([quat_axis_angle(a, rng.uniform(0, np.pi)) for a in rng.normal(size=(n, 3))])
    throw = random_throws(model, rng, wrist_pos, wrist_rot, speed=(2.0, 3.0))
    reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, *throw)
    targets = [random_targets(model, rng) for _ in range(steps)]
    return model, sim, targets


def test_same_seed_gives_identical_trajectories_on_the_cpu():
    runs = []
    for _ in range(2):
        _, sim, targets = _soft_episode(3, seed=11)
        for t in targets:
            sim.control.q_target.assign(t)
            sim.step()
        runs.append([a.numpy().copy() for a in (sim.state.q, sim.state.obj_pos, sim.state.obj_vel, sim.state.soft_pos)])
    for a, b in zip(*runs):
        assert np.array_equal(a, b)


def test_touching_point_bits_give_the_walk_over_all_points_bitwise():
    """object_step visiting only the soft points whose bit soft_predict set gives the same trajectories, bit for
    bit, as reading every point's depth (HandSim.soft_bits_walk 0): a touching point that lost its bit would
    drop its force."""
    runs, touched = [], 0
    for walk_bits in (1, 0):
        _, sim, targets = _soft_episode(4, seed=5, steps=6)
        sim.soft_bits_walk = walk_bits
        for t in targets:
            sim.control.q_target.assign(t)
            sim.step()
            if walk_bits:
                touched += int(sim.derived.soft_count.numpy().sum())
        runs.append([a.numpy().copy() for a in (sim.state.q, sim.state.obj_pos, sim.state.obj_vel, sim.state.soft_pos)])
    assert touched > 0, "no soft contact was exercised"
    for a, b in zip(*runs):
        assert np.array_equal(a, b)


def test_folded_soft_integration_gives_the_whole_substeps_bitwise():
    """Within a policy step each substep's soft-point integration runs inside the next substep's soft_predict
    (and once at the end); with an observer every substep runs whole. Both give the same trajectories."""
    runs, frames = [], []
    for observe in (False, True):
        _, sim, targets = _soft_episode(3, seed=7, steps=4)
        if observe:
            sim.observer = lambda s: frames.append(s.soft_pos.numpy().copy())
        for t in targets:
            sim.control.q_target.assign(t)
            sim.step()
        runs.append([a.numpy().copy() for a in (sim.state.q, sim.state.obj_pos, sim.state.obj_vel, sim.state.soft_pos,
                                                sim.state.soft_vel)])
    assert len(frames) == 4 * 20 and not np.array_equal(frames[0], frames[-1])
    assert np.array_equal(frames[-1], runs[1][3])
    for a, b in zip(*runs):
        assert np.array_equal(a, b)


def test_one_batched_step_equals_single_env_steps():
    """Env i of a 3-env batch and a 1-env sim started from env i's state stay equal (the batch shares no
    state between envs)."""
    model, sim, targets = _soft_episode(3, seed=4, steps=6)
    s = sim.state
    v0 = s.obj_vel.numpy().copy()
    singles = []
    for i in range(3):
        m1 = HandBuilder("soft").finalize(1, "cpu")
        m1.set_object_shapes([int(model.obj_shape.numpy()[i])])
        one = HandSim(m1, substeps=20)
        for name in ("q", "qd", "wrist_pos", "wrist_rot", "wrist_vel", "wrist_omega", "obj_pos", "obj_rot",
                     "obj_vel", "obj_omega", "soft_pos", "soft_vel"):
            getattr(one.state, name).assign(getattr(s, name).numpy()[i:i + 1])
        singles.append(one)
    for t in targets:
        sim.control.q_target.assign(t)
        sim.step()
        for i, one in enumerate(singles):
            one.control.q_target.assign(t[i:i + 1])
            one.step()
    v_free = v0 + np.array(model.params.gravity) * 6 * 20 * model.params.dt
    assert (np.linalg.norm(sim.state.obj_vel.numpy() - v_free, axis=1) > 0.05).any(), "no contact was exercised"
    for i, one in enumerate(singles):
        for name in ("q", "obj_pos", "obj_vel", "soft_pos"):
            a, b = getattr(sim.state, name).numpy()[i], getattr(one.state, name).numpy()[0]
            assert np.allclose(a, b, rtol=0, atol=1e-6), (i, name, np.abs(a - b).max())


def test_training_killed_with_sigkill_resumes_from_its_last_checkpoint(tmp_path):
    cfg = tmp_path / "cfg.json"
    cfg.write_text(json.dumps({"checkpoint_every": 1, "num_steps_per_env": 4}))
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "warp_hand.cli", "train", "reactive", "--num-envs", "4", "--max-iterations",
           "100000", "--config", str(cfg), "--out", str(out), "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not (out / "model_3.pt").exists():
            time.sleep(0.2)
        assert (out / "model_3.pt").exists(), "training wrote no checkpoints"
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    # every checkpoint left behind loads; no .part file was renamed half-written
    for p in out.glob("*.pt"):
        torch.load(p, weights_only=False)
    last = torch.load(out / "latest.pt", weights_only=False)["iter"]
    from warp_hand.train.run import train

    summary = train("reactive", str(out), num_envs=4, max_iterations=2, resume=str(out / "latest.pt"),
                    config=str(cfg), progress=False)
    assert summary["start_iteration"] == last + 1 and summary["iterations"] == last + 3


def test_random_actions_in_the_three_environments_stay_finite():
    """The CPU version of issue 9's long run: episodes of random actions in each environment, no NaN in
    observations or rewards, no env reset for a non-finite state, object speeds physical."""
    from warp_hand.envs.proactive import ProactiveConfig, ProactiveEnv
    from warp_hand.envs.reactive import ReactiveEnv
    from warp_hand.envs.timing import TimingConfig, TimingEnv
    from warp_hand.heuristics import RandomProactive

    gen = torch.Generator().manual_seed(0)

    def rand(n, k):
        return torch.rand(n, k, generator=gen) * 2 - 1

    envs = [(ReactiveEnv(64, "cpu"), 300),
            (ProactiveEnv(16, "cpu", ProactiveConfig(hand="skeleton", seed=2)), 60),
            (TimingEnv(4, lambda o: rand(o.shape[0], 7), RandomProactive(seed=1), "cpu",
                       TimingConfig(hand="skeleton", seed=3)), 120)]
    for env, steps in envs:
        ends = 0
        for _ in range(steps):
            obs, rew, done, extras = env.step(rand(env.num_envs, env.num_actions))
            assert torch.isfinite(obs["policy"]).all() and torch.isfinite(rew).all(), type(env).__name__
            assert float(extras["log"].get("/episode/nonfinite_resets", 0.0)) == 0.0
            ends += int(done.sum())
        assert ends >= env.num_envs, f"{type(env).__name__}: only {ends} episodes ended"
        if hasattr(env, "sim"):
            assert np.linalg.norm(env.sim.state.obj_vel.numpy(), axis=1).max() < 15.0


def test_longrun_counts_episodes_and_reports_an_injected_fault():
    """warp-hand longrun's counter: a clean short run is ok; a NaN put into one env's object is found by the
    environment's check, counted as a non-finite reset, and makes the run not ok."""
    import warp as wp

    from warp_hand.longrun import make, run

    env = make("proactive", 8, "cpu", "skeleton", seed=4)
    clean = run(env, episodes=16, energy_every=5)
    assert clean["ok"] and clean["episodes"] >= 16 and clean["nonfinite_resets"] == 0
    assert clean["energy_samples"] > 0 and 0.0 < clean["energy_p50"] <= clean["energy_max"]
    short = run(env, episodes=8, energy_every=1000)  # fewer steps than the interval: the first and last
    assert short["steps"] < 1000 and short["energy_samples"] == 2 * 8
    vel = env.sim.state.obj_vel.numpy()
    vel[3] = np.nan
    env.sim.state.obj_vel.assign(wp.array(vel, dtype=wp.vec3, device="cpu"))
    faulty = run(env, episodes=1, energy_every=1000)
    assert faulty["nonfinite_resets"] >= 1 and faulty["nonfinite_outputs"] == 0 and not faulty["ok"]


def test_longrun_cli_rejects_unknown_environments(capsys):
    from warp_hand.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["longrun", "--envs", "reactive,juggling"])
    assert exc.value.code == 2 and "juggling" in capsys.readouterr().err
