"""Session 54's comparisons: the arena runs (edges, lr3e5) and the soft brain at 3e-5 (l60lr3e5) against the shipped
brains on the GPU seeds 22-33 (2,048 throws each, `seeds/`; `seeds_shipped_*` re-ran the shipped brains on this card:
session 52's figures seed for seed), and the arena runs on the 23 CPU seeds (512 each, `cpu_NAME/`) against session
52's `cpu_l60/` (the shipped brains). Run from the repository root: python reports/gpu-2026-12-25-s54/summarize.py"""
import json
import sys

sys.path.insert(0, "tools")
from seed_compare import against, held, line  # noqa: E402

HERE, S52 = "reports/gpu-2026-12-25-s54", "reports/gpu-2026-12-25-s52"
gpu_base = held(f"{S52}/seeds/seeds_l60_s*.json")
print(line("GPU shipped, re-run", against(held(f"{HERE}/seeds/seeds_shipped_s*.json"), gpu_base)))
for run in ("edges", "lr3e5", "l60lr3e5"):
    print(line(f"GPU {run}", against(held(f"{HERE}/seeds/seeds_{run}_s*.json"), gpu_base)))
cpu_base = held(f"{S52}/cpu_l60/cpu_l60_s*.json")
cpu = {run: held(f"{HERE}/cpu_{run}/cpu_{run}_s*.json") for run in ("edges", "lr3e5")}
for run, runs in cpu.items():
    print(line(f"CPU {run}", against(runs, cpu_base)))
    for lo, hi in ((5, 9), (15, 32)):
        print(line(f"  seeds {lo}-{hi}", against({s: n for s, n in runs.items() if lo <= s <= hi}, cpu_base)))
for g in ("04", "06"):
    gain = held(f"{HERE}/cpu_gain{g}/gain{g}_s*.json")
    print(line(f"CPU correction gain 0.{g[1]} against 0.5", against(gain, cpu["edges"])))
# where the new arm gains: session 52's miss_bins.py (the shipped brains, seeds 5-6) with session 47's arm (its run in
# session 52) and with this session's (miss_bins/), pooled over both seeds
for key in ("by_target_lateral_m", "by_target_height_m", "by_aim_offset_cm"):
    for tag, folder in (("session 47's arm", f"{S52}/miss_bins"), ("session 54's arm", f"{HERE}/miss_bins")):
        pooled: dict[str, list[int]] = {}
        for s in (5, 6):
            with open(f"{folder}/miss_bins_s{s}.json") as f:
                for b in json.load(f)[key]:
                    n_h = pooled.setdefault(b["bin"], [0, 0])
                    n_h[0] += b["throws"]
                    n_h[1] += round(b["held"] * b["throws"])
        print(f"{key}, {tag}: " + ", ".join(f"{k} {h}/{n}" for k, (n, h) in pooled.items()))
