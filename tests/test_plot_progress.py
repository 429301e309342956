"""tools/plot_progress.py reads the pipeline rows of TRAINING.md's "Where issue 5 stands" table: the held share from
the second column, the row's own session (the first named, not one in a parenthesis after it), and no other rows."""
from pathlib import Path

from conftest import load_tool

TEXT = """intro

### Where issue 5 stands (a summary)

| setting | held | brain |
|---|---:|---|
| the thesis's proactive throws, skeleton hand | 62.7% | shipped skeleton brain |
| the whole pipeline, 2,560 throws, the reactive brain shipped until session 16 | 7.3% | heuristic |
| the whole pipeline, session 24's soft brain (session 22's trained further) | **41.2%** | 24 cm (39.0%) |

With retakes: 62.5% (not a row).
"""


def test_rows_are_the_pipeline_rows_with_their_own_session():
    assert load_tool("plot_progress").rows(TEXT) == [("s16", 7.3), ("s24", 41.2)]


def test_the_real_table_has_its_rows(tmp_path):
    tool = load_tool("plot_progress")
    data = tool.rows((Path(__file__).parents[1] / "TRAINING.md").read_text())
    assert len(data) >= 13 and all(0.0 < h < 100.0 for _, h in data)
    assert tool.main([str(Path(__file__).parents[1] / "TRAINING.md"), str(tmp_path / "p.png")]) == 0
    assert (tmp_path / "p.png").stat().st_size > 10_000
