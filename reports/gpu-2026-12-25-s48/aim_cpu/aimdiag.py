"""Per throw of the shipped pipeline: the throw's target point and start, and whether the object came near the palm."""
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
reactive, proactive, shipped = load_brains(None, "soft", "trained", "trained", seed, None)
n = 512
env = TimingEnv(n, reactive, proactive, "cpu", catching_config(shipped, hand="soft", seed=seed))
rec = {}
start = torch.full((n,), -1)
tick = [0]


def meta(obs):
    re = env.reactive_env
    if tick[0] == 0:
        rec["target"] = re.target.cpu().numpy().copy()
        rec["obj0"] = re.obj_pos.cpu().numpy().copy()
        rec["vel0"] = re.obj_vel.cpu().numpy().copy()
        rec["shoulder"] = re.shoulder.cpu().numpy().copy()
    a = shipped(obs)
    newly = (a[:, 0] > 0) & (start < 0)
    start[newly] = tick[0]
    tick[0] += 1
    return a


m = measure(env, meta)
np.savez(f"/tmp/aimdiag_s{seed}.npz", held=m["held"], aim=m["aim_offset_m"], dist=m["dist_m"], shape=m["shape"],
         start=start.numpy(), **rec)
print(json.dumps({"seed": seed, "held": int(m["held"].sum())}))
