"""The shipped policies (assets/policies/): each loads, fits its environment and runs in it; the reactive
brain still hits the palm on new throws as TRAINING.md reports."""
import json

import pytest
from warp_hand.train.evaluate import evaluate
from warp_hand.train.policy_file import trained_env

from warp_hand.policies import shipped_dir

SHIPPED = sorted(p.stem for p in shipped_dir().glob("*.pt"))


def test_every_shipped_policy_has_its_training_record():
    assert SHIPPED, "no policy is shipped"
    for name in SHIPPED:
        meta = json.loads((shipped_dir() / f"{name}.json").read_text())
        assert name.split("_")[0] == meta["learner"]
        if meta["learner"] == "proactive":
            assert name == f"proactive_{meta['hand']}"


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_policy_runs_in_its_environment(name):
    meta = json.loads((shipped_dir() / f"{name}.json").read_text())
    learner = meta["learner"]
    policies = {k: str(shipped_dir() / f"{k}.pt") for k in ("reactive",)}
    policies["proactive"] = str(shipped_dir() / f"proactive_{meta['hand']}.pt")
    res = evaluate(learner, str(shipped_dir() / f"{name}.pt"), num_envs=64, episodes=64, hand=meta["hand"],
                   seed=7, env_overrides=trained_env(str(shipped_dir() / f"{name}.pt")), policies=policies)
    assert res["episodes"] == 64
    if learner == "reactive":  # TRAINING.md: 92.8% on 4096 throws; 64 leave room for chance
        assert res["success"] > 0.8, res
    if name == "proactive_skeleton":  # TRAINING.md: 62.7% held on 1024 throws; the random brain holds 0%
        assert res["success"] > 0.35, res
    if name == "proactive_soft":  # TRAINING.md: 76.4% of 1,024 of its training hand-overs (its env here; before 65.4%)
        assert res["success"] > 0.3, res


def test_a_brain_trained_in_the_pipeline_arena_meets_its_own_environment_with_the_defaults(tmp_path):
    """trained_env: the "env" of a brain whose last run was in the pipeline arena holds the arena's settings
    (catch_bonus), which its own reactive environment does not know; the reactive env's own are given as before."""
    for arena, env, expected in (("pipeline", {"catch_bonus": 100.0}, {}),
                                 ("own", {"hit_aim_bonus": 40.0}, {"hit_aim_bonus": 40.0}),
                                 (None, {"hit_aim_bonus": 40.0}, {"hit_aim_bonus": 40.0})):  # before the arena field
        ppo = {"env": env} if arena is None else {"arena": arena, "env": env}
        (tmp_path / "b.json").write_text(json.dumps({"learner": "reactive", "ppo": ppo}))
        assert trained_env(str(tmp_path / "b.pt")) == expected


def test_heuristic_meta_starts_at_the_far_end_of_the_proactive_brains_training_distances(tmp_path):
    """load_brains: the heuristic meta brain starts the proactive brain at the thesis's 24 cm for the shipped brain
    (trained from 16-24 cm), at 65 cm for a brain whose training env threw from 50-65 cm, and where it is told."""
    import shutil

    from warp_hand.policies import load_brains

    assert load_brains(None, "soft", "trained", "heuristic")[2].start_distance == 0.24
    for name in ("reactive", "proactive_soft"):
        shutil.copy(shipped_dir() / f"{name}.pt", tmp_path / f"{name}.pt")
        meta = json.loads((shipped_dir() / f"{name}.json").read_text())
        if name == "proactive_soft":
            meta["ppo"]["env"]["distance"] = [0.5, 0.65]
        (tmp_path / f"{name}.json").write_text(json.dumps(meta))
    assert load_brains(tmp_path, "soft", "trained", "heuristic")[2].start_distance == 0.65
    assert load_brains(tmp_path, "soft", "trained", "heuristic", start_distance=0.3)[2].start_distance == 0.3
