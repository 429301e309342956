"""Two brains' CPU pipeline runs side by side, seed by seed (session 40):

    python reports/gpu-2026-12-22-s40/pipeline_cpu/compare.py \\
        'reports/gpu-2026-12-21-s39/pipeline_cpu/pipe_ent_16m_s{s}.json' \\
        'reports/gpu-2026-12-22-s40/pipeline_cpu/ent0_6m_s{s}.json'

Each pattern names one `python -m warp_hand.handover` JSON per seed; prints the throws held, their paired
differences (mean, standard deviation, t) and the per-shape holds of seeds 5-9 and 15-20.
"""
import json
import statistics as st
import sys

SEEDS = [5, 6, 7, 8, 9, 15, 16, 17, 18, 19, 20]
SHAPES = ["sphere", "cube", "capsule", "prism"]


def held(d: dict) -> int:
    return round(d["held"] * d["envs"])


def held_shape(d: dict, shape: str) -> int:
    return round(d["held_by_shape"][shape] * d["thrown_by_shape"][shape])


def main(old_pattern: str, new_pattern: str) -> None:
    old = {s: json.load(open(old_pattern.format(s=s))) for s in SEEDS}
    new = {s: json.load(open(new_pattern.format(s=s))) for s in SEEDS}
    diff = [held(new[s]) - held(old[s]) for s in SEEDS]
    print([(s, held(old[s]), held(new[s])) for s in SEEDS])
    sd = st.stdev(diff)
    print("diffs", diff, "mean", round(st.mean(diff), 2), "sd", round(sd, 2),
          "t", round(st.mean(diff) / (sd / len(diff) ** 0.5), 2))
    for group in ([5, 6, 7, 8, 9], [15, 16, 17, 18, 19, 20]):
        print(group, sum(held(old[s]) for s in group), sum(held(new[s]) for s in group), len(group) * 512)
        shares = []
        for shape in SHAPES:
            o = sum(held_shape(old[s], shape) for s in group)
            n = sum(held_shape(new[s], shape) for s in group)
            thrown = sum(new[s]["thrown_by_shape"][shape] for s in group)
            shares.append(n / thrown)
            print("  ", shape, o, n, thrown, round(o / thrown * 100, 1), round(n / thrown * 100, 1))
        print("  shape mean", round(100 * sum(shares) / 4, 1))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
