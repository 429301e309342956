"""Draw what training runs logged, iteration by iteration, from `warp-hand train`'s terminal logs (rsl-rl's blocks,
plain or gzipped): by default the episodes' hold rate, `/episode/held_at_end`.

    python tools/plot_training_log.py "entropy 0.001=train_ent_4m.log.gz,train_ent_10m.log.gz" \\
        "lr 3e-4=train_lr3e4_4m.log.gz" --out docs/s39_arms.png [--key "/episode/held_at_end"] [--smooth 25]

Each argument is LABEL=LOG[,LOG...]: the logs of one run in order (a run resumed with --resume continues its
iteration count, so the pieces join). The first iteration of each log is left out: it logs before any episode has
ended (0 for every episode term).
"""
from __future__ import annotations

import argparse
import gzip
import re
import sys
from pathlib import Path

ITERATION = re.compile(r"Learning iteration (\d+)/\d+")


def read_log(path: str, key: str) -> list[tuple[int, float]]:
    """(iteration, value of KEY) for every iteration block of one log that logs KEY, less the log's first."""
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt", errors="replace") as f:
        text = f.read()
    value = re.compile(re.escape(key) + r":\s+(-?[0-9.]+(?:e[-+]?\d+)?)")
    points = []
    blocks = ITERATION.split(text)  # [before, it, block, it, block, ...]
    for it, block in zip(blocks[1::2], blocks[2::2]):
        m = value.search(block)
        if m:
            points.append((int(it), float(m.group(1))))
    return points[1:]


def parse_run(arg: str) -> tuple[str, list[str]]:
    label, sep, logs = arg.partition("=")
    if not sep or not label or not logs:
        raise ValueError(f"{arg!r}: give LABEL=LOG[,LOG...]")
    return label, logs.split(",")


def smooth(values: list[float], n: int) -> list[float]:
    """The running mean of the last n values (fewer at the start)."""
    out, total = [], 0.0
    for i, v in enumerate(values):
        total += v
        if i >= n:
            total -= values[i - n]
        out.append(total / min(i + 1, n))
    return out


def plot(runs: list[tuple[str, list[tuple[int, float]]]], key: str, n: int, out: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4), dpi=110)
    for label, points in runs:
        its = [p[0] for p in points]
        ax.plot(its, smooth([p[1] for p in points], n), label=label, linewidth=1.5)
    ax.set_xlabel("iteration")
    ax.set_ylabel(f"{key} (running mean of {n})")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", help="LABEL=LOG[,LOG...], the logs of one run in order")
    p.add_argument("--key", default="/episode/held_at_end", help="the logged term to draw")
    p.add_argument("--smooth", type=int, default=25, help="running mean over this many iterations")
    p.add_argument("--out", required=True, help="the PNG to write")
    args = p.parse_args(argv)
    if args.smooth < 1:
        p.error("--smooth must be at least 1")
    runs = []
    for arg in args.runs:
        try:
            label, logs = parse_run(arg)
        except ValueError as exc:
            p.error(str(exc))
        points = []
        for log in logs:
            if not Path(log).is_file():
                p.error(f"no log {log!r}")
            points += read_log(log, args.key)
        if not points:
            p.error(f"{label}: no iteration logs {args.key!r}")
        runs.append((label, points))
    plot(runs, args.key, args.smooth, args.out)
    print(f"wrote {args.out}: " + ", ".join(f"{label} {len(pts)} iterations, last {pts[-1][1]:.3f}"
                                           for label, pts in runs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
