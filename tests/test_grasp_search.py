"""tools/grasp_search.py: each env replays the entry it was written for, a replay is deterministic, and the
offsets reach the hand."""
import numpy as np
import pytest
import torch
from conftest import load_tool

from warp_hand.envs import handover_bank

BANK = "assets/handover/pipeline_path_s5.npz"


@pytest.fixture(scope="module")
def tool():
    return load_tool("grasp_search")


@pytest.fixture(scope="module")
def env_and_entries(tool, tmp_path_factory):
    from train.curriculum import ShapeCurriculum
    from train.run import make_env

    bank = handover_bank.load(BANK)
    idx = tool.pick_entries(bank, "cube", 1, 2)
    assert (bank["shape"][idx] == 1).all() and idx[0] == np.flatnonzero(bank["shape"] == 1)[1]
    path = str(tmp_path_factory.mktemp("bank") / "rep.npz")
    tool.repeated_bank(bank, idx, 2, path)
    env = make_env("proactive", 4, "cpu", 0, "skeleton", ShapeCurriculum(starts=(0, 0, 0), lesson=3), {},
                   {"handover_bank": path, "handover_bank_order": "in_order", "handover_wrist": "path"})
    env.auto_reset = False
    return env, bank, idx


def test_env_e_replays_entry_e_over_candidates(env_and_entries):
    env, bank, idx = env_and_entries
    env.reset()
    rel = env.sim.state.obj_pos.numpy() - env._palm.numpy()
    np.testing.assert_allclose(rel, bank["rel_pos"][np.repeat(idx, 2)], atol=1e-6)
    env.reset()  # the next episode replays the same entries
    np.testing.assert_allclose(env.sim.state.obj_pos.numpy() - env._palm.numpy(), rel, atol=1e-6)


def test_equal_offsets_replay_equally_and_different_ones_move_the_fingers(tool, env_and_entries):
    env, _, _ = env_and_entries
    steps, a = env.max_episode_length, env.num_actions
    delta = torch.zeros(4, steps, a)
    delta[3] = 1.0  # every action at its clamp from the start: the fingers close
    held, ret = tool.episode(env, None, delta)
    assert ret[0] == ret[1] and held[0] == held[1]  # the same entry, the same (zero) offsets
    q = env.sim.state.q.numpy()
    assert np.abs(q[3] - q[2]).max() > 0.3  # the closed hand is not the open one (rad)


def test_the_search_reports_per_entry(tool, env_and_entries):
    env, _, _ = env_and_entries
    res = tool.search(env, None, 2, 2, 1, 2, 0.5, 5, 0, log=lambda s: None)
    assert res["replay_agrees"] is True  # candidates 0 and 1 both play the zero offsets in round 1
    assert res["first_held_round"].shape == (2,) and set(res["first_held_round"]) <= {-1, 0}
    # with two candidates round 1 plays only the zero offsets: held in round 1 exactly where they hold
    assert ((res["first_held_round"] == 0) == res["brain_held"].astype(bool)).all()


def spied_env(tool, bank, idx, times, path, monkeypatch) -> tuple:
    """A skeleton replay env of idx, each entry `times` envs in a row, and the list into which tool.episode's
    offsets are copied from now on."""
    from train.curriculum import ShapeCurriculum
    from train.run import make_env

    tool.repeated_bank(bank, idx, times, path)
    env = make_env("proactive", len(idx) * times, "cpu", 0, "skeleton", ShapeCurriculum(starts=(0, 0, 0), lesson=3),
                   {}, {"handover_bank": path, "handover_bank_order": "in_order", "handover_wrist": "path"})
    env.auto_reset = False
    played = []
    real = tool.episode

    def spy(env_, policy, delta):
        played.append(delta.clone())
        return real(env_, policy, delta)

    monkeypatch.setattr(tool, "episode", spy)
    return env, played


def test_a_shared_search_plays_one_offset_sequence_on_every_entry(tool, env_and_entries, tmp_path, monkeypatch):
    _, bank, idx = env_and_entries
    # three candidates: round 1's third plays random offsets
    env, played = spied_env(tool, bank, idx, 3, str(tmp_path / "rep3.npz"), monkeypatch)
    res = tool.search(env, None, 2, 3, 1, 2, 0.5, 5, 0, log=lambda s: None, shared=True)
    assert res["best_delta"].shape == (1, 5, env.num_actions) and res["best_held"].shape == (2,)
    d = played[0].reshape(2, 3, *played[0].shape[1:])  # (entry, candidate, decision, action)
    assert torch.equal(d[0], d[1])  # both entries play each candidate's offsets
    assert not d[0, :2].any() and d[0, 2].abs().min() > 0  # the start twice, then a random candidate


def test_the_folded_bias_shifts_the_policy_output_by_the_offset(tool, tmp_path):
    import json

    src = "assets/policies/proactive_soft.pt"
    bias = torch.linspace(-0.3, 0.3, 17)
    out = str(tmp_path / "biased.pt")
    tool.fold_output_bias(src, bias, out, {"by": "test"})
    obs = torch.randn(8, 305, generator=torch.Generator().manual_seed(0))
    with torch.no_grad():
        before = torch.jit.load(src)(obs)
        shift = torch.jit.load(out)(obs) - before
    # float32 rounds the two outputs apart by a few ulps of their size (random observations through the normalizer
    # give outputs of tens); a wrong fold would be off by the bias steps, 0.0375
    tol = 8 * torch.finfo(torch.float32).eps * max(1.0, before.abs().max().item())
    torch.testing.assert_close(shift, bias.expand(8, -1), atol=tol, rtol=0)
    info = json.load(open(tmp_path / "biased.json"))
    assert info["ppo"]["env"]["handover_wrist"] == "path" and len(info["output_bias"]["bias"]) == 17


def test_a_noisy_search_scores_each_candidate_over_its_copies(tool, env_and_entries, tmp_path, monkeypatch):
    _, bank, idx = env_and_entries
    env, played = spied_env(tool, bank, idx, 4, str(tmp_path / "rep4.npz"), monkeypatch)  # 2 candidates x 2 copies
    quiet = tool.search(env, None, 2, 2, 1, 2, 0.5, 5, 0, log=lambda s: None, copies=2, noise=0.0)
    assert quiet["replay_agrees"] is True  # round 1: candidates 0 and 1 and both their copies play zero offsets
    assert set(quiet["brain_rate"]) <= {0.0, 1.0} and (quiet["brain_held"] == (quiet["brain_rate"] >= 0.5)).all()
    assert torch.equal(played[0][0], played[0][1]) and torch.equal(played[0][0], played[0][3])
    loud = tool.search(env, None, 2, 2, 1, 2, 0.5, 5, 0, log=lambda s: None, copies=2, noise=0.3)
    assert loud["replay_agrees"] is None
    d = played[-1]
    assert not torch.equal(d[0], d[1]) and not torch.equal(d[4], d[5])  # fresh noise for each copy
    assert d.std().item() == pytest.approx(0.3, rel=0.1)  # round 1 plays the zero offsets: the noise alone
    assert set(loud["brain_rate"]) <= {0.0, 0.5, 1.0}


def test_an_episode_records_the_action_meant_and_plays_the_noise_on_top(tool, env_and_entries):
    env, _, _ = env_and_entries
    steps, a = env.max_episode_length, env.num_actions
    noise = torch.zeros(4, steps, a)
    noise[1] = 1.0  # env 1: every action at its clamp, as delta = 1 does
    record: list = []
    tool.episode(env, None, torch.zeros(4, steps, a), record, noise)
    assert all(float(act.abs().max()) == 0.0 for _, act, _ in record)  # recorded: the zero offsets meant
    q = env.sim.state.q.numpy()
    assert np.abs(q[1] - q[0]).max() > 0.3  # played: the noise closed env 1's hand (the same entry as env 0)
