# Session 51: the arm started at the throw (mode "early") or as the timing brain starts it ("normal"). args: mode seed
import sys

import numpy as np
import torch

from warp_hand.catching import catching_config
from warp_hand.envs.aim_assist import AimAssist
from warp_hand.envs.timing import TimingEnv
from warp_hand.handover import measure, summarize
from warp_hand.policies import load_brains

mode = sys.argv[1]
seed = int(sys.argv[2])
n = 512
reactive, proactive, meta = load_brains(None, "soft", "trained", "trained", seed, None)
env = TimingEnv(n, reactive, proactive, "cpu", catching_config(meta, hand="soft", seed=seed))
env._aim = AimAssist(env.reactive_env, 0.5, deadband=0.05)
tick = [0]
first = torch.full((n,), -1)


def m2(obs):
    out = meta(obs).clone()
    if mode == "early":
        out[:, 0] = 1.0
    if mode.startswith("delay"):
        d = int(mode[5:])
        out[:, 0] = torch.where(torch.tensor(tick[0] >= d), out[:, 0], -1.0)
    on = (out[:, 0] > 0) & (first < 0)
    first[on] = tick[0]
    tick[0] += 1
    return out


m = measure(env, m2)
s = summarize(m)
f = first[first >= 0].float()
print(mode, seed, round(s["held"] * n), "arm start tick pct", np.percentile(f.numpy(), [10, 50, 90]), s["aim_offset_m"])
