"""Environment settings from config files ("env": {...}) and --env: unknown names, wrong types and values out of
range are one clear error naming the setting, before anything is built or written (issue 9)."""
import json

import pytest

from warp_hand.cli import main
from warp_hand.envs.proactive import ProactiveConfig
from warp_hand.envs.reactive import ReactiveConfig
from warp_hand.envs.settings import check_settings
from warp_hand.envs.timing import TimingConfig


def test_good_values_are_converted_to_the_defaults_types():
    got = check_settings(ProactiveConfig, {"speed": [4, 7.5], "approach_deg": 60, "shapes": [1, 2],
                                           "touch_latch": True, "seed": 3})
    assert got == {"speed": (4.0, 7.5), "approach_deg": 60.0, "shapes": (1, 2), "touch_latch": True, "seed": 3}
    assert isinstance(got["approach_deg"], float) and all(isinstance(x, float) for x in got["speed"])
    assert check_settings(TimingConfig, {"proactive_start": "distance", "step_weights": [0, 0]}) == {
        "proactive_start": "distance", "step_weights": (0.0, 0.0)}
    assert check_settings(ReactiveConfig, None) == {}


@pytest.mark.parametrize("cls, settings, message", [
    (ProactiveConfig, {"sped": [1, 2]}, "unknown ProactiveConfig setting(s) sped"),
    (ProactiveConfig, {"speed": "fast"}, "'speed' must be a list of 2 numbers"),
    (ProactiveConfig, {"speed": [1, 2, 3]}, "'speed' must be a list of 2 numbers"),
    (ProactiveConfig, {"speed": [3, 1]}, "'speed' must be a (low, high) pair with low <= high"),
    (ProactiveConfig, {"speed": [-1, 2]}, "'speed' must be >= 0"),
    (ProactiveConfig, {"decision_hz": 0}, "'decision_hz' must be > 0 and <= 1000"),
    (ProactiveConfig, {"approach_deg": 120}, "'approach_deg' must be >= 0 and <= 90"),
    (ProactiveConfig, {"touch_latch": 1}, "'touch_latch' must be true or false"),
    (ProactiveConfig, {"seed": 1.5}, "'seed' must be an integer"),
    (ProactiveConfig, {"episode_s": float("nan")}, "'episode_s' must be finite"),
    (ProactiveConfig, {"hand": "left"}, "'hand' must be one of 'soft', 'skeleton'"),
    (ProactiveConfig, {"shapes": []}, "'shapes' must be a list of one or more integers"),
    (ReactiveConfig, {"throw_distance": [3.0, 2.0]}, "'throw_distance' must be a (low, high) pair"),
    (ReactiveConfig, {"max_steps": 0}, "'max_steps' must be >= 1"),
    (TimingConfig, {"proactive_start": "soon"}, "'proactive_start' must be one of 'now', 'distance'"),
    (TimingConfig, {"substeps_per_tick": 0}, "'substeps_per_tick' must be >= 1"),
])
def test_bad_settings_name_what_is_wrong(cls, settings, message):
    with pytest.raises(ValueError) as e:
        check_settings(cls, settings)
    assert message in str(e.value)


@pytest.mark.parametrize("env, message", [
    ({"speed": "fast"}, "'speed' must be a list of 2 numbers"),
    ({"decision_hz": 0}, "'decision_hz' must be > 0"),
])
def test_train_rejects_a_bad_env_setting_before_writing(tmp_path, capsys, env, message):
    cfg, out = tmp_path / "c.json", tmp_path / "run"
    cfg.write_text(json.dumps({"env": env}))
    with pytest.raises(SystemExit) as e:
        main(["train", "proactive", "--hand", "skeleton", "--num-envs", "2", "--max-iterations", "1",
              "--config", str(cfg), "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and message in err and str(cfg) in err
    assert not out.exists()


def test_evaluate_rejects_a_bad_env_setting(capsys):
    from warp_hand.train.evaluate import main as evaluate_main

    from warp_hand.policies import shipped_dir

    with pytest.raises(SystemExit) as e:
        evaluate_main(["proactive", str(shipped_dir() / "proactive_skeleton.pt"), "--hand", "skeleton",
                       "--episodes", "2", "--env", '{"distance": [0.3, 0.1]}'])
    assert e.value.code == 2 and "'distance' must be a (low, high) pair" in capsys.readouterr().err
