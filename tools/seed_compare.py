"""Paired comparison of two brains' pipeline runs seed by seed (session 54): the throws held on each seed, read from
`warp-hand handover` / tools/aim_assist.py JSONs named ..._sSEED.json (a whole JSON file, or a log whose last line is
the JSON, as the GPU seeds stage writes them), summed over the seeds both have, with the paired t of the per-seed
differences.

    python tools/seed_compare.py 'reports/gpu-2026-12-25-s54/seeds/seeds_edges_s*.json' \\
        'reports/gpu-2026-12-25-s52/seeds/seeds_l60_s*.json' [--name edges]
"""
from __future__ import annotations

import argparse
import glob
import json
import re
import statistics
import sys


def held(pattern: str) -> dict[int, int]:
    """Seed -> throws held, from the JSONs matching the glob pattern."""
    out = {}
    for f in glob.glob(pattern):
        m = re.search(r"_s(\d+)\.json$", f)
        if m is None:
            continue
        text = open(f).read().strip()
        try:
            r = json.loads(text)
        except json.JSONDecodeError:
            try:
                r = json.loads(text.splitlines()[-1] if text else "")
            except json.JSONDecodeError:
                raise ValueError(f"{f}: neither a JSON file nor a log ending in one (a run that failed?)") from None
        out[int(m.group(1))] = round(r["held"] * r["envs"])
    return out


def against(new: dict[int, int], base: dict[int, int]) -> dict:
    """The paired figures over the seeds both have: sums, difference, seeds ahead/behind, paired t (None below 2
    seeds or with equal differences)."""
    seeds = sorted(set(new) & set(base))
    if not seeds:
        raise ValueError("no seed in common")
    d = [new[s] - base[s] for s in seeds]
    sd = statistics.stdev(d) if len(d) > 1 else 0.0
    return {"seeds": seeds, "new": sum(new[s] for s in seeds), "base": sum(base[s] for s in seeds), "diff": sum(d),
            "ahead": sum(x > 0 for x in d), "behind": sum(x < 0 for x in d),
            "t": statistics.mean(d) / (sd / len(d) ** 0.5) if sd > 0 else None}


def line(name: str, r: dict) -> str:
    s = r["seeds"]
    runs, start = [], s[0]  # the seeds as ranges: 5-9, 15-32
    for a, b in zip(s, s[1:] + [None]):
        if b is None or b != a + 1:
            runs.append(f"{start}-{a}" if a > start else f"{start}")
            start = b
    span = ", ".join(runs)
    t = "n/a" if r["t"] is None else f"{r['t']:.2f}"
    return (f"{name}: {r['new']:,} against {r['base']:,} on seeds {span} ({len(s)}): {r['diff']:+d} (ahead on "
            f"{r['ahead']}, behind on {r['behind']}, paired t {t})")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("new", help="glob of the new brain's JSONs")
    p.add_argument("base", help="glob of the baseline's JSONs")
    p.add_argument("--name", default="new")
    a = p.parse_args(argv)
    new, base = held(a.new), held(a.base)
    for what, d, pat in (("new", new, a.new), ("base", base, a.base)):
        if not d:
            p.error(f"no {what} JSON named ..._sSEED.json matches {pat!r}")
    print(line(a.name, against(new, base)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
