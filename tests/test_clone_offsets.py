"""tools/clone_offsets.py and tools/noisy_replay.py: the replay of a grasp search's offsets plays what the search
played, the fit moves the policy towards its targets, and noise reaches the replay."""
import json

import numpy as np
import torch
from conftest import load_tool

BANK = "assets/handover/pipeline_path_s5.npz"
POLICY = "assets/policies/proactive_skeleton.pt"


def test_the_fit_moves_the_policy_towards_its_targets():
    tool = load_tool("clone_offsets")
    policy = torch.jit.load(POLICY)
    gen = torch.Generator().manual_seed(0)
    stats = dict(policy.obs_normalizer.named_buffers())  # observations like the ones it was trained on
    obs = stats["_mean"] + stats["_std"] * torch.randn(256, 305, generator=gen)
    with torch.no_grad():
        start = policy(obs)
    target = start + 0.3  # every action 0.3 higher
    weight = torch.ones(256)
    weight[128:] = 0.0  # rows of weight 0 do not count
    losses = tool.fit(policy, obs, target, weight, epochs=30, lr=1e-3, batch=64, log=lambda m: None)
    assert losses[-1] < 0.1 * losses[0]
    with torch.no_grad():
        moved = policy(obs) - start
    assert moved[:128].mean() > 0.25  # most of the way to +0.3 on the rows fitted
    assert not any(p.requires_grad for p in policy.parameters())  # handed back frozen


def test_a_search_replayed_one_env_each_holds_what_it_held(tmp_path):
    search = load_tool("grasp_search")
    tool = load_tool("clone_offsets")
    found = tmp_path / "search.json"
    # 2 cube hand-overs, 3 candidates, 1 round: the brain twice and one random offset sequence each; the best kept
    assert search.main([BANK, "--shape", "cube", "--count", "2", "--candidates", "3", "--elite", "2", "--iters", "1",
                        "--std", "0.8", "--policy", POLICY, "--hand", "skeleton", "--json", str(found)]) == 0
    s = json.loads(found.read_text())
    assert np.abs(np.asarray(s["best_offsets"])).sum() > 0 or s["best_held"] == s["brain_held"]
    out, report = tmp_path / "cloned.pt", tmp_path / "report.json"
    assert tool.main([str(found), "--out", str(out), "--epochs", "2", "--hand", "skeleton", "--json",
                      str(report)]) == 0
    r = json.loads(report.read_text())
    assert r["replay_mismatch"] == []  # 2 envs replay what 6 envs played in the search
    assert r["held_replayed"] == r["held_by_search"] == sum(s["best_held"])
    assert r["demonstrations"] == r["held_replayed"] and r["decisions"] > 0
    from train.policy_file import load_proactive_policy

    dart, dart_report = tmp_path / "dart.pt", tmp_path / "dart.json"  # 2 replays a hand-over, the second noisy
    assert tool.main([str(found), "--out", str(dart), "--epochs", "2", "--hand", "skeleton", "--noise-copies", "2",
                      "--noise-sigma", "0.05", "--json", str(dart_report)]) == 0
    d = json.loads(dart_report.read_text())
    assert d["replay_mismatch"] == [] and d["held_replayed"] == r["held_replayed"]  # the first copies: noiseless
    assert d["demonstrations"] <= d["demonstration_episodes"] <= 2 * d["demonstrations"]
    assert d["decisions"] > r["decisions"] or r["decisions"] == 0
    broad, broad_report = tmp_path / "broad.pt", tmp_path / "broad.json"  # 3 more hand-overs, the brain's own actions
    assert tool.main([str(found), "--out", str(broad), "--epochs", "1", "--hand", "skeleton", "--anchor-entries",
                      "3", "--json", str(broad_report)]) == 0
    b = json.loads(broad_report.read_text())
    assert b["decisions"] == r["decisions"] and b["rows_fitted"] > b["decisions"]  # the 3 added their decisions
    act = load_proactive_policy(str(out), 305)
    assert act(torch.zeros(3, 305)).shape == (3, 17)
    assert json.loads((tmp_path / "cloned.json").read_text())["cloned"]["entries"] == s["entries"]


def test_a_noiseless_replay_of_a_search_holds_what_it_held_in_every_copy(tmp_path):
    search = load_tool("grasp_search")
    tool = load_tool("noisy_replay")
    found = tmp_path / "search.json"
    # 2 candidates, 1 round: the search plays the brain alone; of these two cubes it holds the first only
    assert search.main([BANK, "--shape", "cube", "--count", "2", "--candidates", "2", "--elite", "2", "--iters", "1",
                        "--policy", POLICY, "--hand", "skeleton", "--json", str(found)]) == 0
    assert json.loads(found.read_text())["brain_held"] == [1, 0]
    report = tmp_path / "noisy.json"
    assert tool.main([str(found), "--sigma", "0", "1.0", "--copies", "3", "--hand", "skeleton",
                      "--json", str(report)]) == 0
    quiet, loud = json.loads(report.read_text())["results"]
    for name in ("search", "brain"):  # without noise every copy holds where the search's replays held
        assert quiet[name]["both"] == {"entries": 1, "held": 3, "of": 3}
        assert quiet[name]["neither"] == {"entries": 1, "held": 0, "of": 3}
    assert loud["brain"]["both"]["held"] < 3  # noise as large as the actions themselves loses the hold


def test_offsets_for_another_hand_stop_with_a_message():
    from types import SimpleNamespace

    import pytest

    search = load_tool("grasp_search")
    search.check_action_count(SimpleNamespace(num_actions=17), torch.zeros(2, 4, 17))  # fits: no error
    with pytest.raises(SystemExit, match="17 actions, the environment 23"):
        search.check_action_count(SimpleNamespace(num_actions=23), torch.zeros(2, 4, 17))
