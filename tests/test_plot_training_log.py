"""tools/plot_training_log.py reads rsl-rl's iteration blocks from `warp-hand train`'s logs (plain or gzipped): the
iteration number and the chosen term, each log's first iteration left out, the pieces of a resumed run joined."""
import gzip

import pytest
from conftest import load_tool


def block(it: int, held: float) -> str:
    return (f"#####\n\x1b[1m   Learning iteration {it}/1000   \x1b[0m\n\n   Mean reward: 1.5\n"
            f"   /episode/held_at_end: {held:.4f}\n   /episode/dropped: {1 - held:.4f}\n-----\n"
            "   Iteration time: 0.6s\n")


def test_the_blocks_give_iteration_and_value_less_the_first(tmp_path):
    tool = load_tool("plot_training_log")
    log = tmp_path / "a.log"
    log.write_text("header\n" + block(0, 0.0) + block(1, 0.25) + block(2, 0.5))
    assert tool.read_log(str(log), "/episode/held_at_end") == [(1, 0.25), (2, 0.5)]
    assert tool.read_log(str(log), "/episode/dropped") == [(1, 0.75), (2, 0.5)]
    assert tool.read_log(str(log), "/reward/none") == []


def test_a_resumed_run_joins_and_the_picture_is_written(tmp_path, capsys):
    tool = load_tool("plot_training_log")
    first, second = tmp_path / "a.log", tmp_path / "b.log.gz"
    first.write_text(block(0, 0.0) + block(1, 0.3) + block(2, 0.35))
    with gzip.open(second, "wt") as f:
        f.write(block(3, 0.0) + block(4, 0.4) + block(5, 0.45))
    out = tmp_path / "p.png"
    assert tool.main([f"run={first},{second}", "--smooth", "2", "--out", str(out)]) == 0
    assert out.stat().st_size > 5_000
    assert "run 4 iterations, last 0.450" in capsys.readouterr().out
    assert tool.smooth([1.0, 3.0, 5.0], 2) == [1.0, 2.0, 4.0]


def test_bad_arguments_are_clear_errors(tmp_path):
    tool = load_tool("plot_training_log")
    with pytest.raises(SystemExit):
        tool.main(["no-label", "--out", str(tmp_path / "p.png")])
    with pytest.raises(SystemExit):
        tool.main([f"run={tmp_path / 'missing.log'}", "--out", str(tmp_path / "p.png")])
