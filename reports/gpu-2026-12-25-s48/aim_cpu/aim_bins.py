"""Held and aim-offset shares of the throws of aimdiag.py's runs, binned by the throw's target point.

    python aim_bins.py 5 7    (reads /tmp/aimdiag_s5.npz, /tmp/aimdiag_s7.npz)
"""
import json
import sys

import numpy as np

ds = [np.load(f"/tmp/aimdiag_s{s}.npz") for s in sys.argv[1:]]
held = np.concatenate([d["held"] for d in ds])
aim = np.concatenate([d["aim"] for d in ds])
rel = np.concatenate([d["target"] - d["shoulder"].reshape(-1, 3)[0] for d in ds])
r = np.linalg.norm(rel, axis=1)
miss = ~(aim <= 0.09)  # the path crossed the palm plane more than 9 cm off its centre, or no hand-over
out = {"seeds": sys.argv[1:], "throws": int(len(held)), "held": int(held.sum()), "aim_over_9cm": int(miss.sum()),
       "bins": {}}


def bins(name, x, edges):
    out["bins"][name] = {}
    for lo, hi in zip(edges[:-1], edges[1:]):
        s = (x >= lo) & (x < hi)
        if s.any():
            out["bins"][name][f"{lo:.2f}..{hi:.2f}"] = {"throws": int(s.sum()), "held": round(float(held[s].mean()), 3),
                                                      "aim_over_9cm": round(float(miss[s].mean()), 3)}


bins("target distance from the shoulder [m]", r, [0.3, 0.4, 0.5, 0.55, 0.6, 0.7])
bins("target height above the shoulder [m]", rel[:, 1], [-0.8, -0.2, 0.0, 0.2, 0.8])
bins("target x from the shoulder [m] (+x the character's left)", rel[:, 0], [-0.8, -0.4, 0.2, 0.8])
bins("target z from the shoulder [m] (forward)", rel[:, 2], [-0.8, 0.2, 0.4, 0.8])
print(json.dumps(out, indent=1))
