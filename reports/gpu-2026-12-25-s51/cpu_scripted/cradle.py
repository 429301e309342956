# Session 51: the whole pipeline with a cradle after the first palm hit. args: rate_deg_per_tick ticks seed [throws]
import math
import sys

import torch

from warp_hand.catching import catching_config
from warp_hand.envs.aim_assist import AimAssist, solve_spd
from warp_hand.envs.timing import TimingEnv
from warp_hand.handover import measure, summarize
from warp_hand.policies import load_brains

rate = float(sys.argv[1])
K = int(sys.argv[2])
seed = int(sys.argv[3])
n = int(sys.argv[4]) if len(sys.argv) > 4 else 512


class Cradle(AimAssist):
    def correction(self, mask):
        out = super().correction(mask)
        hit = ~mask
        self.since = torch.where(hit, self.since + 1, torch.zeros_like(self.since))
        act = hit & (self.since <= K)
        if not bool(act.any()):
            return out
        q = self.env.q
        nq = q.shape[0]
        qs = (q[:, None] + self.nudges).reshape(nq * 8, 7).contiguous()
        import warp as wp

        from warp_hand.envs.reactive import quat_matrix

        pos, rot = self.fk(wp.from_torch(qs))
        pos, R = wp.to_torch(pos), quat_matrix(wp.to_torch(rot))
        pc = (pos + (R @ self.env.palm_centre[:, None])[..., 0]).reshape(nq, 8, 3)
        f = R[:, :, 1].reshape(nq, 8, 3)  # fingers' direction
        z0 = R[:, :, 2].reshape(nq, 8, 3)[:, 0]
        x0 = R[:, :, 0].reshape(nq, 8, 3)[:, 0]
        sgn = -torch.sign(z0[:, 1])
        want_df = math.radians(rate) * sgn[:, None] * torch.linalg.cross(x0, f[:, 0])
        Jp = ((pc[:, 1:] - pc[:, :1]) / self.eps).transpose(1, 2)
        Jf = ((f[:, 1:] - f[:, :1]) / self.eps).transpose(1, 2)
        w = 0.1
        J = torch.cat([Jp, w * Jf], 1)
        e = torch.cat([torch.zeros_like(want_df), w * want_df], 1)
        JJt = J @ J.transpose(1, 2) + 0.02**2 * torch.eye(6)
        dq = (J.transpose(1, 2) @ solve_spd(JJt, e[..., None]))[..., 0] / math.radians(self.env.cfg.action_deg)
        return out + dq * act[:, None]


reactive, proactive, meta = load_brains(None, "soft", "trained", "trained", seed, None)
env = TimingEnv(n, reactive, proactive, "cpu", catching_config(meta, hand="soft", seed=seed))
env._aim = Cradle(env.reactive_env, 0.5, deadband=0.05)
env._aim.since = torch.zeros(n, dtype=torch.long)
s = summarize(measure(env, meta))
print(
    "cradle",
    rate,
    K,
    seed,
    round(s["held"] * n),
    s["aim_offset_m"],
    {k: round(v, 3) for k, v in s["held_by_shape"].items()},
)
