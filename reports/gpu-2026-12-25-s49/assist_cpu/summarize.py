"""Session 49: the scripted aim correction's CPU sweep against the brains alone (run here: python summarize.py).

Files: assist_gG_dbD_sS.json is `tools/aim_assist.py --throws 512 --hand soft --seed S --gain G --deadband D`;
assist_gG_sS.json (no db) the same before --deadband existed (deadband 0); assist_g0_db0_sS.json and assist_g0_s5.json
the brains alone (seeds 21-26 and 5 measured here; the other baselines are the shipped brains' CPU figures of
TRAINING.md, sessions 47-48); assist_g0.1_new_s5.json the gain-0.1 run repeated after the code moved into
warp_hand/envs/aim_assist.py (the same 390).
"""
import json
import statistics

BASE = {5: 371, 6: 354, 7: 364, 8: 359, 9: 376, 15: 352, 16: 366, 17: 363, 18: 353, 19: 361, 20: 366,
        21: 353, 22: 368, 23: 345, 24: 365, 25: 376, 26: 354}
GROUPS = {"5-9": range(5, 10), "15-20": range(15, 21), "21-26": range(21, 27)}


def held(path):
    try:
        d = json.load(open(path))
    except (OSError, ValueError):
        return None
    return round(d["held"] * d["envs"])


def name(tag, s):
    if tag == "g0.1":  # seeds 21-26 ran with --deadband 0 in the name
        return f"assist_g0.1_s{s}.json" if s < 21 else f"assist_g0.1_db0_s{s}.json"
    return f"assist_{tag}_s{s}.json"


for tag in ("g0.1", "g0.3_db0.05", "g0.5_db0.05", "g1.0_db0.05", "g0.3_db0.07"):
    rows = [(s, BASE[s], held(name(tag, s))) for s in sorted(BASE)]
    rows = [r for r in rows if r[2] is not None]
    if len(rows) < 2:
        continue
    d = [h - b for _, b, h in rows]
    t = statistics.mean(d) / (statistics.stdev(d) / len(d) ** 0.5)
    groups = {k: sum(h for s, _, h in rows if s in v) for k, v in GROUPS.items()}
    print(f"{tag}: {len(d)} seeds, {sum(d):+d} of {512 * len(d)} ({sum(d) / 512 / len(d) * 100:+.2f} points), "
          f"ahead {sum(x > 0 for x in d)}, behind {sum(x < 0 for x in d)}, paired t {t:.2f}; held {groups}")
    print("    differences by seed", dict(zip([r[0] for r in rows], d)))
