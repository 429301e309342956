"""`warp-hand eval`: the report folder, the JSON layout, skipped configurations named with their files."""
import json

import pytest

from warp_hand.cli import main
from warp_hand.eval_cmd import _describe_throws


def test_eval_writes_the_report_and_names_what_it_skipped(tmp_path):
    out, js = tmp_path / "rep", tmp_path / "r.json"
    assert main(["eval", "--throws", "4", "--only", "6.3,6.7", "--out", str(out), "--json", str(js),
                 "--policies", str(tmp_path), "--videos", "1"]) == 0
    assert {p.name for p in out.iterdir()} == {"REPORT.md", "results.csv", "results.json", "success.png", "videos"}
    # 6.3's side-by-side video (the shipped skeleton brain against the random one); 6.4 and 6.5 are not asked for
    assert [p.name for p in (out / "videos").iterdir()] == ["6.3_sphere_0.mp4"]
    assert (out / "videos" / "6.3_sphere_0.mp4").stat().st_size > 10_000
    doc = json.loads(js.read_text())
    heur = doc["configs"]["6.3 skeleton hand, heuristic proactive"]
    assert heur["all"]["episodes"] == 4 and 0.0 <= heur["all"]["success"] <= 1.0
    assert set(heur) - {"all"} <= {"sphere", "cube", "capsule", "prism"}
    for v in heur.values():
        assert {"success", "held_s", "jerk", "tremble_per_s", "penetration_mm", "slip_mm"} <= set(v)
    ours = doc["configs"]["6.7 shipped: forward 0.65, distance-scaled, hit 5 + 25 r_forward"]
    assert ours["all"]["episodes"] == 4 and 0.0 <= ours["all"]["arm_jitter_per_s"] <= 60.0  # at most every tick
    assert "reactive_forward05.pt" in doc["skipped"]["6.7 forward 0.5"]
    report = (out / "REPORT.md").read_text()
    assert "## 6.7" in report and "Thesis:" in report and "skipped forward 0.5" in report
    assert "(videos/6.3_sphere_0.mp4)" in report


def test_side_by_side_clips_start_from_the_same_throw():
    import numpy as np
    import torch

    from warp_hand.envs.proactive import ProactiveConfig, ProactiveEnv
    from warp_hand.heuristics import RandomProactive
    from warp_hand.side_by_side import record_episode

    envs = [ProactiveEnv(1, "cpu", ProactiveConfig(hand="skeleton", seed=5, shapes=(3,))) for _ in range(2)]
    still = record_episode(envs[0], lambda obs: torch.zeros(1, 17))
    rand = record_episode(envs[1], RandomProactive(seed=5))
    assert np.array_equal(still["obj_pos"][0], rand["obj_pos"][0])  # the same throw
    assert not np.allclose(still["P"][-1], rand["P"][-1])  # different brains, different hands
    # 50 frames a second of the 1 kHz simulation: one every 20 substeps, up to 1 s of episode
    assert np.allclose(np.diff(still["t"]), 0.02) and len(still["t"]) <= 50
    assert still["P"].shape[1:] == (envs[0].model.num_bones, 3) and still["touch"].shape[1] == 35


def test_both_brains_of_a_section_get_the_trained_brains_throws(tmp_path):
    """The shipped soft-hand brain was trained on the pipeline's throws (its policy.json's env overrides): it is
    evaluated on them, and so is the heuristic brain it is compared with, though --policies (searched first)
    holds neither brain."""
    from warp_hand.policies import shipped_dir

    want = json.loads((shipped_dir() / "proactive_soft.json").read_text())["ppo"]["env"]
    js = tmp_path / "r.json"
    assert main(["eval", "--throws", "2", "--only", "6.4", "--videos", "0", "--out", str(tmp_path / "o"),
                 "--json", str(js), "--policies", str(tmp_path)]) == 0
    configs = json.loads(js.read_text())["configs"]
    throws = {v["all"]["throws"] for v in configs.values()}
    assert want and len(configs) == 2 and throws == {_describe_throws(want)}
    assert _describe_throws(want) != _describe_throws({})  # not the default throws


def test_throws_are_described_from_the_training_env():
    assert _describe_throws({"speed": [4.0, 7.5], "approach_deg": 60.0}) == (
        "4-7.5 m/s from 0.16-0.24 m, within 60 deg of the palm normal")
    assert _describe_throws({}) == "1-2 m/s from 0.16-0.24 m, on the palm normal"
    bank = "assets/handover/pipeline_shipped_s11.npz"
    assert _describe_throws({"handover_bank": bank}) == f"the pipeline's recorded hand-overs in {bank}"


def test_6_6_video_shows_both_meta_brains_on_the_same_throw(tmp_path):
    """The pipeline side by side (Figures 6.14, 6.15): one MP4 of two catch renderings joined left and right."""
    import imageio.v3 as iio
    import numpy as np

    out = tmp_path / "o"
    assert main(["eval", "--throws", "1", "--only", "6.6", "--videos", "1", "--out", str(out)]) == 0
    frames = iio.imread(out / "videos" / "6.6_sphere_0.mp4")
    assert frames.shape[1:] == (720, 2 * 960, 3) and len(frames) > 10
    assert not np.array_equal(frames[len(frames) // 2, :, :960], frames[len(frames) // 2, :, 960:])  # two titles
    assert "(videos/6.6_sphere_0.mp4)" in (out / "REPORT.md").read_text()


def test_6_5_puts_both_hands_on_the_skeleton_brains_throws(tmp_path):
    """6.5 compares the hands on the same throws, each with its own brain: without proactive_soft_thesis.pt it is
    skipped and names the file; with one (here the shipped soft brain under that name, trained on other throws)
    both rows run on the skeleton brain's training throws, not on the soft file's own."""
    import shutil

    from warp_hand.policies import shipped_dir

    js = tmp_path / "r.json"
    args = ["eval", "--throws", "2", "--only", "6.5", "--videos", "0", "--json", str(js), "--policies", str(tmp_path)]
    assert main([*args, "--out", str(tmp_path / "a")]) == 0
    doc = json.loads(js.read_text())
    assert not doc["configs"] and all("proactive_soft_thesis.pt" in why for why in doc["skipped"].values())
    for ext in ("pt", "json"):  # the skeleton brain comes from the shipped ones, the soft one from --policies
        shutil.copy(shipped_dir() / f"proactive_soft.{ext}", tmp_path / f"proactive_soft_thesis.{ext}")
    assert main([*args, "--out", str(tmp_path / "b")]) == 0
    configs = json.loads(js.read_text())["configs"]
    assert set(configs) == {"6.5 skeleton hand, its trained brain", "6.5 soft hand, its trained brain"}
    assert {v["all"]["throws"] for v in configs.values()} == {"1-2 m/s from 0.16-0.24 m, on the palm normal"}
    assert "skeleton brain's training distribution" in (tmp_path / "b" / "REPORT.md").read_text()


@pytest.mark.parametrize("extra, message", [
    (["--throws", "0"], "--throws must be at least 1"),
    (["--num-envs", "0"], "--num-envs must be at least 1"),
    (["--videos", "-1"], "--videos must be 0 or more"),
    (["--only", "6.3,9.9"], "unknown section(s) 9.9"),
    (["--device", "cuda:9"], "unknown or unavailable device"),
])
def test_bad_eval_arguments_are_one_clear_error(tmp_path, capsys, extra, message):
    out = tmp_path / "rep"
    with pytest.raises(SystemExit) as e:
        main(["eval", "--out", str(out), *extra])
    assert e.value.code == 2 and message in capsys.readouterr().err
    assert not out.exists()
