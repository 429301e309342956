"""Per throw: when the shipped timing brain starts the arm, and what became of the throw (session 48 check)."""
import json
import sys

import numpy as np
import torch
import warp as wp

from warp_hand.catching import catching_config
from warp_hand.envs.timing import TimingEnv
from warp_hand.handover import measure
from warp_hand.policies import load_brains

wp.config.log_level = wp.LOG_WARNING
seed = int(sys.argv[1])
arm_once = len(sys.argv) > 2 and sys.argv[2] == "once"
reactive, proactive, shipped = load_brains(None, "soft", "trained", "trained", seed, None)
n = 512
start = torch.full((n,), -1)
tick = [0]
def meta(obs):
    a = shipped(obs)
    if arm_once:
        a = torch.stack([torch.ones_like(a[:, 0]), a[:, 1]], 1)
    newly = (a[:, 0] > 0) & (start < 0)
    start[newly] = tick[0]
    tick[0] += 1
    return a
env = TimingEnv(n, reactive, proactive, "cpu", catching_config(shipped, hand="soft", seed=seed))
m = measure(env, meta)
s = start.numpy()
held = m["held"]
aim = m["aim_offset_m"]
out = {"seed": seed, "arm_once": arm_once, "held": int(held.sum()), "bins": {}}
for lo, hi in ((0, 1), (1, 10), (10, 20), (20, 30), (30, 1000)):
    sel = (s >= lo) & (s < hi)
    if sel.any():
        out["bins"][f"{lo}-{hi}"] = {"throws": int(sel.sum()), "held": round(float(held[sel].mean()), 3),
                                     "aim_over_9cm": round(float(np.nanmean(aim[sel] > 0.09)), 3)}
out["never"] = int((s < 0).sum())
np.savez(f"/tmp/armstart_s{seed}{'_once' if arm_once else ''}.npz", start=s, held=held, aim=aim, shape=m["shape"])
print(json.dumps(out))
