"""Session 50: the scripted aim correction's GPU sweep (NVIDIA H200; run here: python summarize.py).

assist/assist_NAME_sS.json is `tools/aim_assist.py --throws 2048 --device cuda --seed S` with NAME's settings below
(device_s15.sh's assist stage, the shipped brains). The calls, in order: seeds 15-17 with the first twelve settings;
18-21 with off, base and the new points; 15-17 and 18-21 with p12-p22g1 and then p00-p11g1; 22-27 with off, base, p11
and p01 (held out: p11 was picked on 15-21); 28-33 with base, p11 and p11's gain and horizon variants.
seeds/ are the seeds stage's `warp-hand handover` runs (the shipped brains with the default correction: the same
4,448 as `base`; the arena run `assist`, the soft run `b50`, and both together).
"""
import glob
import json
import re
import statistics

SETTINGS = {  # name: (gain, deadband [m], horizon [s], aim point [m])
    "off": (0, 0.05, 0.6, (0.03, 0.03)), "base": (0.5, 0.05, 0.6, (0.03, 0.03)), "g1": (1.0, 0.05, 0.6, (0.03, 0.03)),
    "db3": (0.5, 0.03, 0.6, (0.03, 0.03)), "db7": (0.5, 0.07, 0.6, (0.03, 0.03)), "h4": (0.5, 0.05, 0.4, (0.03, 0.03)),
    "h9": (0.5, 0.05, 0.9, (0.03, 0.03)), "p22": (0.5, 0.05, 0.6, (0.02, 0.02)), "p44": (0.5, 0.05, 0.6, (0.04, 0.04)),
    "p35": (0.5, 0.05, 0.6, (0.03, 0.05)), "p03": (0.5, 0.05, 0.6, (0.0, 0.03)), "p30": (0.5, 0.05, 0.6, (0.03, 0.0)),
    "p12": (0.5, 0.05, 0.6, (0.01, 0.02)), "p02": (0.5, 0.05, 0.6, (0.0, 0.02)), "p11": (0.5, 0.05, 0.6, (0.01, 0.01)),
    "p23": (0.5, 0.05, 0.6, (0.02, 0.03)), "p22g1": (1.0, 0.05, 0.6, (0.02, 0.02)),
    "p00": (0.5, 0.05, 0.6, (0.0, 0.0)), "p10": (0.5, 0.05, 0.6, (0.01, 0.0)), "p01": (0.5, 0.05, 0.6, (0.0, 0.01)),
    "p11db3": (0.5, 0.03, 0.6, (0.01, 0.01)), "p11db7": (0.5, 0.07, 0.6, (0.01, 0.01)),
    "p11g1": (1.0, 0.05, 0.6, (0.01, 0.01)), "p11g07": (0.7, 0.05, 0.6, (0.01, 0.01)),
    "p11g03": (0.3, 0.05, 0.6, (0.01, 0.01)), "p11h4": (0.5, 0.05, 0.4, (0.01, 0.01)),
    "p11h9": (0.5, 0.05, 0.9, (0.01, 0.01))}
GROUPS = {"15-17": range(15, 18), "18-21": range(18, 22), "22-27": range(22, 28), "28-33": range(28, 34)}

held = {}
for f in glob.glob("assist/assist_*_s*.json"):
    name, seed = re.match(r"assist/assist_(.+)_s(\d+)\.json", f).groups()
    d = json.load(open(f))
    assert d["gain"] == SETTINGS[name][0] and d["deadband"] == SETTINGS[name][1], f
    assert d["horizon"] == SETTINGS[name][2] and tuple(d["point"]) == SETTINGS[name][3], f
    held[name, int(seed)] = round(d["held"] * d["envs"])

print(f"{'setting':8} {'gain':>4} {'db':>5} {'hor':>4} {'point':>12} | " + " | ".join(f"{g:>17}" for g in GROUPS))
for name, (g, db, h, pt) in SETTINGS.items():
    cells = []
    for seeds in GROUPS.values():
        both = [s for s in seeds if (name, s) in held and ("base", s) in held]
        if not both:
            cells.append(f"{'':>17}")
            continue
        d = [held[name, s] - held["base", s] for s in both]
        cells.append(f"{sum(held[name, s] for s in both):>6} ({sum(d):+4d}, {sum(x > 0 for x in d)}/{len(d)})")
    print(f"{name:8} {g:>4} {db:>5} {h:>4} {str(pt):>12} | " + " | ".join(cells))
print("cells: held of 2,048 throws a seed (its difference from base on the same seeds, seeds ahead of base)")
for name in ("p11",):
    for ref in ("base", "off"):
        d = [held[name, s] - held[ref, s] for s in range(22, 34) if (name, s) in held and (ref, s) in held]
        t = statistics.mean(d) / (statistics.stdev(d) / len(d) ** 0.5)
        print(f"{name} against {ref} on the held-out seeds 22-33 ({len(d)} seeds): {sum(d):+d} of {2048 * len(d)} "
              f"({sum(d) / 2048 / len(d) * 100:+.2f} points), ahead on {sum(x > 0 for x in d)}, paired t {t:.1f}")
for f in sorted(glob.glob("seeds/seeds_*_s*.json")):
    d = json.load(open(f))
    print(f"{f}: {round(d['held'] * d['envs'])} of {d['envs']}")
