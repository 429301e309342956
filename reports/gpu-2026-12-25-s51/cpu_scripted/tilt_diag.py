# Session 51: needs commit 60cf6eb (AimAssist tilt_* and max_step); args: tilt_gain tilt_max_deg max_step
import sys

import numpy as np
import torch

from warp_hand.catching import catching_config
from warp_hand.envs.aim_assist import AimAssist
from warp_hand.envs.timing import TimingEnv
from warp_hand.policies import load_brains

tg = float(sys.argv[1])
n = 128
reactive, proactive, meta = load_brains(None, "soft", "trained", "trained", 5, None)
env = TimingEnv(n, reactive, proactive, "cpu", catching_config(meta, hand="soft", seed=5))
env._aim = AimAssist(
    env.reactive_env,
    0.5,
    deadband=0.05,
    tilt_gain=tg,
    tilt_deadband_deg=40,
    tilt_window=0.25,
    tilt_max_deg=float(sys.argv[2]),
    max_step=float(sys.argv[3]),
)
env.auto_reset = False
re = env.reactive_env
obs = env.get_observations()["policy"]
hist = []
starts = np.full(n, -1)
inner = env._aim.correction
turns = []


def corr(mask):
    out = inner(mask)
    turns.append(out.abs().max(1).values.clone())
    return out


env._aim.correction = corr
for t in range(int(env.max_episode_length)):
    env._sync_object_to_reactive()
    palm, nrm = re._palm()
    v = re.obj_vel / re.obj_vel.norm(dim=1, keepdim=True)
    hist.append(torch.rad2deg(torch.acos((-v * nrm).sum(1).clamp(-1, 1))).numpy().copy())
    obs, _, done, _ = env.step(meta(obs))
    obs = obs["policy"]
    new = (env.pro_on.numpy()) & (starts < 0)
    starts[new] = t
    if (starts >= 0).all() or t > 150:
        break
H = np.array(hist)
print("tilt", sys.argv[1:])
ok = starts >= 5
for k in (-20, -12, -8, -4, -2, 0):
    print(k, np.percentile(H[starts[ok] + k, np.where(ok)[0]], [25, 50, 75, 90]).round(1))
T = torch.stack(turns).numpy()
print("max |corr| action units, per tick pct", np.percentile(T[T > 0], [50, 90, 99]).round(3))
