"""Session 50: the correction's new aim point on the CPU (run here: python summarize.py).

assist_p11_sS.json is `tools/aim_assist.py --throws 512 --hand soft --device cpu --seed S --gain 0.5 --deadband 0.05
--point 0.01 0.01` (one core each, this project's CPU VM); assist_p11h0.9_sS.json the same with --horizon 0.9,
assist_p11db0.04_sS.json and assist_p11db0.06_sS.json with --deadband 0.04 and 0.06. The
references are session 49's CPU figures (reports/gpu-2026-12-25-s49/assist_cpu/): its point (0.03, 0.03) at the same
gain and deadband, and the brains alone.
"""
import json
import statistics

S49 = {5: 386, 6: 368, 7: 368, 8: 366, 9: 384, 15: 358, 16: 379, 17: 368, 18: 363, 19: 371, 20: 371,
       21: 369, 22: 383, 23: 353, 24: 370, 25: 377, 26: 358}
ALONE = {5: 371, 6: 354, 7: 364, 8: 359, 9: 376, 15: 352, 16: 366, 17: 363, 18: 353, 19: 361, 20: 366,
         21: 353, 22: 368, 23: 345, 24: 365, 25: 376, 26: 354}
GROUPS = {"5-9": range(5, 10), "15-20": range(15, 21), "21-26": range(21, 27)}



def held(path):
    d = json.load(open(path))
    return round(d["held"] * d["envs"])


new = {s: held(f"assist_p11_s{s}.json") for s in S49}
print("held by seed group:", {k: sum(new[s] for s in v) for k, v in GROUPS.items()})
for name, ref in (("session 49's point", S49), ("the brains alone", ALONE)):
    d = [new[s] - ref[s] for s in sorted(ref)]
    t = statistics.mean(d) / (statistics.stdev(d) / len(d) ** 0.5)
    print(f"against {name}: {sum(d):+d} of {512 * len(d)} ({sum(d) / 512 / len(d) * 100:+.2f} points), ahead on "
          f"{sum(x > 0 for x in d)}, behind on {sum(x < 0 for x in d)}, paired t {t:.1f}")
    print("    by seed", dict(zip(sorted(ref), d)))
for tag, what in (("h0.9", "horizon 0.9 s against 0.6 s"), ("db0.04", "deadband 4 cm against 5 cm"),
                  ("db0.06", "deadband 6 cm against 5 cm")):
    other = {s: held(f"assist_p11{tag}_s{s}.json") for s in S49}
    d = [other[s] - new[s] for s in sorted(S49)]
    t = statistics.mean(d) / (statistics.stdev(d) / len(d) ** 0.5)
    print(f"{what} (both at (+1, +1) cm): {sum(d):+d} of {512 * len(d)}, ahead on {sum(x > 0 for x in d)}, "
          f"behind on {sum(x < 0 for x in d)}, paired t {t:.1f}")
