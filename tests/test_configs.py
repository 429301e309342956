"""Every committed training config (train/configs/*.json) loads for its learner: its PPO settings and env overrides
pass the checks `warp-hand train --config` makes, and the hand-over banks and guesses it names exist and load, so a
config written for a later GPU run fails here rather than on the lent machine."""
from pathlib import Path

import pytest

from train.config import default_config, load_overrides
from train.run import env_config_class
from warp_hand.envs import handover_bank
from warp_hand.envs.settings import check_settings

CONFIGS = sorted((Path(__file__).parents[1] / "train" / "configs").glob("*.json"))


def test_the_configs_are_found():
    assert len(CONFIGS) > 40


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_config_loads_for_its_learner(path):
    learner = path.name.split("_")[0]
    assert learner in ("proactive", "reactive", "timing"), f"{path.name}: its name must start with its learner"
    cfg = load_overrides(default_config(learner), str(path))
    check_settings(env_config_class(learner, cfg.arena), cfg.env)
    if cfg.env.get("handover_bank"):
        bank = handover_bank.load(cfg.env["handover_bank"])
        assert len(bank["shape"]) > 0
    if cfg.env.get("handover_model"):
        assert Path(handover_bank.resolve(cfg.env["handover_model"])).is_file()


def test_every_config_is_described_in_the_configs_readme():
    """train/configs/README.md "describes every config" (README.md says so); session 54 found seven it did not name."""
    text = (CONFIGS[0].parent / "README.md").read_text()
    assert [p.name for p in CONFIGS if p.name not in text] == []
