"""The scripted aim correction (warp_hand.envs.aim_assist, session 49): one step of it moves the palm's aim point
`gain` of the way to the object's path, as the arm's own forward kinematics and the analytically checked
ReactiveEnv.path_distance measure it; it is off where masked or where the path's closest approach is behind."""
import math

import torch

from warp_hand.envs.aim_assist import AIM_POINT, AimAssist
from warp_hand.envs.reactive import ReactiveConfig, ReactiveEnv


def aim_distance(env: ReactiveEnv) -> torch.Tensor:
    palm, _ = env._palm()
    return env.path_distance(palm + env._wrist_R @ torch.tensor([*AIM_POINT, 0.0]))


def test_one_step_closes_gain_of_the_distance_to_the_path():
    env = ReactiveEnv(64, cfg=ReactiveConfig(seed=4))
    for _ in range(30):  # the object on its way, the arm still: within the 0.6 s horizon for some
        env.step(torch.zeros(64, 7))
    gain = 0.5
    assist = AimAssist(env, gain)
    before = aim_distance(env)
    corr = assist.correction(torch.ones(64, dtype=torch.bool))
    acting = corr.abs().sum(1) > 0
    q = env.q.clone()
    env.q.copy_(q + corr * math.radians(env.cfg.action_deg))  # the joint limits left out: see `inside` below
    after = aim_distance(env)
    inside = ((env.q >= env.qmin) & (env.q <= env.qmax)).all(1)
    sel = acting & inside & (before > 0.01) & (before < 0.3)
    assert sel.sum() >= 10
    ratio = after[sel] / before[sel]
    assert ((ratio > 0.35) & (ratio < 0.65)).float().mean() > 0.9, ratio  # first order: 1 - gain


def test_off_where_masked_or_the_object_has_passed():
    env = ReactiveEnv(16, cfg=ReactiveConfig(seed=2))
    assist = AimAssist(env, 0.3)
    mask = torch.arange(16) % 2 == 0
    corr = assist.correction(mask)
    assert (corr[~mask] == 0).all() and (corr[mask].abs().sum(1) > 0).any()
    env.obj_vel.mul_(-1.0)  # every object now flies away from the hand: the closest approach is behind
    env.obj_pos.copy_(env._palm()[0] + env.obj_vel / env.obj_vel.norm(dim=1, keepdim=True) * 0.3)
    assert (assist.correction(torch.ones(16, dtype=torch.bool)) == 0).all()


def test_the_deadband_leaves_small_errors_alone():
    """deadband d: an aim error under d is not corrected, one over it by gain x (error - d)."""
    env = ReactiveEnv(64, cfg=ReactiveConfig(seed=4))
    for _ in range(30):
        env.step(torch.zeros(64, 7))
    on = torch.ones(64, dtype=torch.bool)
    plain = AimAssist(env, 0.5)
    full = plain.correction(on)
    err, _ = plain.path_error(plain.aim_points(env.q)[:, 0])
    size = err.norm(dim=1)
    d = float(size[full.abs().sum(1) > 0].median())
    banded = AimAssist(env, 0.5, deadband=d).correction(on)
    small = size <= d
    assert small.any() and (banded[small] == 0).all()
    big = (size > d) & (full.abs().sum(1) > 0)
    assert big.any()
    torch.testing.assert_close(banded[big], full[big] * (1 - d / size[big])[:, None], rtol=1e-4, atol=1e-6)


def test_catch_runs_the_correction_by_its_flag(tmp_path, capsys):
    """`warp-hand catch --aim-gain G` reaches the pipeline (the arm moves otherwise than with 0) and its summary
    says which ran; a gain outside 0 to 1 is a clear error."""
    import json

    import numpy as np
    import pytest

    from warp_hand.cli import main

    arms = {}
    for g in ("0", "0.3"):
        out = tmp_path / g
        assert main(["catch", "--hand", "skeleton", "--meta", "heuristic", "--out", str(out), "--no-video",
                     "--no-progress", "--aim-gain", g, "--aim-deadband", "0.01"]) == 0
        summary = json.loads((out / "summary.json").read_text())
        assert (summary["aim_gain"], summary["aim_deadband_m"]) == (float(g), 0.01)
        arms[g] = np.load(out / "frames.npz")["arm_q"]
    n = min(len(arms["0"]), len(arms["0.3"]))
    assert np.abs(arms["0"][:n] - arms["0.3"][:n]).max() > 1e-3
    with pytest.raises(SystemExit):
        main(["catch", "--out", str(tmp_path / "bad"), "--no-progress", "--aim-gain", "2"])
    assert "--aim-gain must be within 0 to 1" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["catch", "--out", str(tmp_path / "bad"), "--no-progress", "--aim-deadband", "-0.1"])
    assert "--aim-deadband must be within 0 to 0.3 m" in capsys.readouterr().err
