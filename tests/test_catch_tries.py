"""`warp-hand catch --tries`: try 1 is the brains themselves, the others hold one offset each for the whole throw,
and the first try that holds is the one kept, its row and its frames."""
import json

import numpy as np
import pytest
import torch

from warp_hand import catching
from warp_hand.cli import main


def test_try_one_is_the_brain_and_the_others_hold_one_offset_each():
    brain = lambda obs: obs[:, :3] * 2.0  # noqa: E731
    brain.env_overrides = {"distance": [0.1, 0.2]}
    act = catching.offset_tries(brain, 3, 0.5, seed=0)
    assert act.env_overrides == {"distance": [0.1, 0.2]}
    obs1, obs2 = torch.randn(6, 4), torch.randn(6, 4)
    d1, d2 = act(obs1) - brain(obs1), act(obs2) - brain(obs2)
    assert not d1[::3].any()  # tries 0 of both throws: the brain itself
    torch.testing.assert_close(d1, d2)  # the same offset at every call of a throw
    assert (d1[1::3].abs() > 0).all() and (d1[2::3].abs() > 0).all() and not torch.equal(d1[1], d1[2])
    assert 0.2 < d1[[1, 2, 4, 5]].std().item() < 1.0  # drawn with the spread asked for


def test_the_first_try_that_holds_is_kept(monkeypatch):
    caught = [False, True, True, False, False, False]  # throw 0 held on tries 1 and 2, throw 1 on none
    frames = {"t": np.arange(4.0), "q": np.arange(4 * 6 * 2.0).reshape(4, 6, 2)}

    def fake(played, re, pro, meta, record, seed, **kw):
        assert len(played) == 6 and record == 6 and played[0] is played[2] and played[3] is not played[2]
        return {"results": [{"caught": c, "env": e} for e, c in enumerate(caught)], "frames": frames}

    monkeypatch.setattr(catching, "run_catches", fake)
    throws = ["throw 0", "throw 1"]
    run = catching.run_tries(throws, None, None, None, tries=3, std=(0.1, 0.2), record=2)
    assert [(r["env"], r["try"], r["tries_held"], r["caught"]) for r in run["results"]] == [
        (1, 1, 2, True), (3, 0, 0, False)]
    np.testing.assert_array_equal(run["frames"]["q"], frames["q"][:, [1, 3]])
    np.testing.assert_array_equal(run["frames"]["t"], frames["t"])


def test_catch_with_tries_on_the_skeleton_hand(tmp_path, capsys):
    """Two tries without offsets play the same throw twice: both hold or neither does, and try 1 is kept."""
    out = tmp_path / "out"
    assert main(["catch", "--hand", "skeleton", "--meta", "heuristic", "--tries", "2", "--try-std", "0", "0",
                 "--no-video", "--out", str(out), "--no-progress"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["try"] == 0 and summary["tries"] == 2 and summary["num_envs"] == 2
    assert summary["tries_held"] == 2 * summary["caught"]
    said = capsys.readouterr().out
    expected = "caught on try 1 of 2 (2 of the 2 held)" if summary["caught"] else "not caught in 2 tries"
    assert expected in said


@pytest.mark.parametrize("extra, message", [(["--tries", "0"], "--tries must be within 1 to 64"),
                                            (["--try-std", "0.1", "-1"], "--try-std must be within 0 to 1")])
def test_bad_tries_are_clear_errors(tmp_path, capsys, extra, message):
    with pytest.raises(SystemExit):
        main(["catch", "--out", str(tmp_path / "o"), "--no-progress", *extra])
    assert message in capsys.readouterr().err
