# Session 51: the aim correction on the path relative to the aim point at its last-tick velocity. args: lead seed [n]
import sys

import torch

from warp_hand.catching import catching_config
from warp_hand.envs.aim_assist import AimAssist
from warp_hand.envs.reactive import nearest_on_segments
from warp_hand.envs.timing import TimingEnv
from warp_hand.handover import measure, summarize
from warp_hand.policies import load_brains

lead = float(sys.argv[1])
seed = int(sys.argv[2])
n = int(sys.argv[3]) if len(sys.argv) > 3 else 512


class Lead(AimAssist):
    prev = None

    def path_error(self, aim):
        ts = self.ts
        if self.prev is None:
            v = torch.zeros_like(aim)
        else:
            v = (aim - self.prev) / self.dt
        self.prev = aim.clone()
        path = self.env.ballistic(ts) - lead * v[:, None] * ts[None, :, None]
        near, t = nearest_on_segments(path, aim)
        k = (near - aim[:, None]).norm(dim=-1).argmin(dim=1)
        rows = torch.arange(len(k))
        ahead = (ts[k] + t[rows, k] * (ts[1] - ts[0]) > 1e-3) & (k < len(ts) - 2)
        return near[rows, k] - aim, ahead


reactive, proactive, meta = load_brains(None, "soft", "trained", "trained", seed, None)
env = TimingEnv(n, reactive, proactive, "cpu", catching_config(meta, hand="soft", seed=seed))
env._aim = Lead(env.reactive_env, 0.5, deadband=0.05)
env._aim.dt = env.tick
s = summarize(measure(env, meta))
print(
    "lead", lead, seed, round(s["held"] * n), s["aim_offset_m"], {k: round(v, 3) for k, v in s["held_by_shape"].items()}
)
