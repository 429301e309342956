"""Session 40: when the trained timing brain starts the reactive brain, and the pipeline with it forced to start
the reactive brain at once (the proactive start left to the trained brain)."""
import json
import sys

import numpy as np
import torch

from warp_hand.catching import catching_config
from warp_hand.envs.timing import TimingEnv
from warp_hand.handover import measure, summarize
from warp_hand.policies import load_brains

seed, mode, n = int(sys.argv[1]), sys.argv[2], int(sys.argv[3])
reactive, pro, meta = load_brains(None, "soft", "trained", "trained", seed, None)


class Wrap:
    def __init__(self, m, force):
        self.m, self.force, self.tick, self.first = m, force, 0, None

    def __getattr__(self, k):
        return getattr(self.m, k)

    def __call__(self, obs):
        a = self.m(obs)
        if self.force:
            a = a.clone()
            a[:, 0] = 1.0
        on = (a[:, 0] > 0).cpu().numpy()
        if self.first is None:
            self.first = np.full(len(on), -1)
        self.first[(self.first < 0) & on] = self.tick
        self.tick += 1
        return a


w = Wrap(meta, mode == "forced")
env = TimingEnv(n, reactive, pro, "cpu", catching_config(meta, hand="soft", seed=seed, arm_in_proactive="brain"))
with torch.no_grad():
    m = measure(env, w)
out = summarize(m)
f = w.first
out["reactive_start_tick_quartiles"] = np.percentile(f[f >= 0], [10, 25, 50, 75, 90]).tolist()
out["reactive_never_started"] = float((f < 0).mean())
print(json.dumps(out))
