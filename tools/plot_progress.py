"""Plot the whole pipeline's catch rate brain by brain, from TRAINING.md's "Where issue 5 stands" table.

    python tools/plot_progress.py [TRAINING.md] [docs/pipeline_progress.png]

Reads every row of that table whose setting starts with "the whole pipeline" (the held share is the first
percentage of its second column; the session is the first "session N" its first column names: the brain the row
adds), in the table's order.
"""
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TABLE = "### Where issue 5 stands"


def rows(text: str) -> list[tuple[str, float]]:
    """(label, held %) of the table's pipeline rows, in order."""
    table = text[text.index(TABLE):]
    table = table[:table.index("\n\n", table.index("|"))]
    out = []
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or not cells[0].startswith("the whole pipeline"):
            continue
        held = re.search(r"([0-9.]+)%", cells[1])
        sessions = re.findall(r"session (\d+)", cells[0])
        if held:
            out.append((f"s{sessions[0]}" if sessions else "?", float(held.group(1))))
    if not out:
        raise SystemExit(f"no pipeline rows found under {TABLE!r}")
    return out


def main(argv) -> int:
    src = Path(argv[0] if argv else "TRAINING.md")
    dst = Path(argv[1] if len(argv) > 1 else "docs/pipeline_progress.png")
    data = rows(src.read_text())
    x = range(len(data))
    fig, ax = plt.subplots(figsize=(9, 3.6))
    ax.plot(x, [h for _, h in data], "o-", label="the whole pipeline: throws held at the end")
    ax.axhline(90, ls="--", c="grey", label="issue 5's target (90%)")
    for i, (_, h) in enumerate(data):
        ax.annotate(f"{h:g}", (i, h), textcoords="offset points", xytext=(0, 6), ha="center", fontsize=7)
    ax.set_xticks(list(x), [label for label, _ in data], fontsize=8)
    ax.set_xlabel("the session whose brain the row adds (s49: the scripted aim correction; TRAINING.md's table)")
    ax.set_ylabel("% of 2,560 throws of 2-3 m")
    ax.set_ylim(0, 100)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    print(f"wrote {dst}: {len(data)} rows")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
