"""Can the arm put its palm centre on a throw's target point, palm first? A static check of the kinematics alone.

    python reach_check.py 5 7 [--restarts K]   (the throws of aimdiag.py's runs, /tmp/aimdiag_sSEED.npz)

For each throw, a cross-entropy search over the 7 arm angles (within their limits, speed limits ignored) minimises
max(0, |palm centre - target| - 2 cm) / 1 cm + (1 - cos) (within 2 cm only the facing counts), cos = -normal . v
(1: the object flies straight into the palm), v the object's direction at the target on its ballistic path. Prints,
by the target's distance from the shoulder, the share of targets the palm centre reaches within 3 cm and the median
best angle off head-on among them. It ignores time (the arm's joint-speed limits): a pose that exists may still be
too far to reach in the flight time. --restarts K runs K independent searches and keeps each throw's best pose.
"""
import json
import sys

import numpy as np
import torch
import warp as wp

from warp_hand.envs.reactive import ReactiveConfig, ReactiveEnv

wp.config.log_level = wp.LOG_WARNING
args = sys.argv[1:]
RESTARTS = 1
if "--restarts" in args:
    i = args.index("--restarts")
    RESTARTS = int(args[i + 1])
    args = args[:i] + args[i + 2:]
ds = [np.load(f"/tmp/aimdiag_s{s}.npz") for s in args]
target = torch.tensor(np.concatenate([d["target"] for d in ds]), dtype=torch.float32)
obj0 = torch.tensor(np.concatenate([d["obj0"] for d in ds]), dtype=torch.float32)
vel0 = torch.tensor(np.concatenate([d["vel0"] for d in ds]), dtype=torch.float32)
shoulder = torch.tensor(ds[0]["shoulder"].reshape(-1, 3)[0], dtype=torch.float32)
held = np.concatenate([d["held"] for d in ds])
g = torch.tensor([0.0, -9.81, 0.0])
t_hit = (target - obj0)[:, [0, 2]].norm(dim=1) / vel0[:, [0, 2]].norm(dim=1)
v_hit = torch.nn.functional.normalize(vel0 + g * t_hit[:, None], dim=1)
T, C, ROUNDS = len(target), 1024, 120  # session 48: 64 / 256 / 512 candidates and 12 / 30 / 80 rounds found worse poses
env = ReactiveEnv(T * C, "cpu", ReactiveConfig(seed=0))
lo, hi = env.qmin, env.qmax
gen = torch.Generator().manual_seed(0)
best_cost = torch.full((T,), float("inf"))
best_dist = torch.full((T,), float("inf"))
best_cos = torch.full((T,), -1.0)
for restart in range(RESTARTS):  # independent searches; the best pose of any kept
    mean, spread = lo + (hi - lo) * torch.rand(T, 7, generator=gen), (hi - lo).expand(T, 7) * 0.5
    for it in range(ROUNDS):
        if it == 0:
            q = lo + (hi - lo) * torch.rand(T, C, 7, generator=gen)
        else:
            q = mean[:, None] + spread[:, None] * torch.randn(T, C, 7, generator=gen)
        q = torch.minimum(torch.maximum(q, lo), hi)
        env.q.copy_(q.reshape(T * C, 7))
        palm, normal = env._palm()
        palm, normal = palm.reshape(T, C, 3), normal.reshape(T, C, 3)
        dist = (palm - target[:, None]).norm(dim=2)
        cos = -(normal * v_hit[:, None]).sum(2)
        cost = (dist - 0.02).clamp(min=0.0) / 0.01 + (1.0 - cos)  # within 2 cm only the facing counts
        top = cost.topk(16, dim=1, largest=False).indices
        elite = torch.gather(q, 1, top[:, :, None].expand(-1, -1, 7))
        mean, spread = elite.mean(1), (0.5 * spread + 0.5 * elite.std(1)).clamp(min=1e-3)
        k = cost.argmin(1)
        c_best = cost.gather(1, k[:, None])[:, 0]
        better = c_best < best_cost
        best_cost = torch.where(better, c_best, best_cost)
        best_dist = torch.where(better, dist.gather(1, k[:, None])[:, 0], best_dist)
        best_cos = torch.where(better, cos.gather(1, k[:, None])[:, 0], best_cos)
r = (target - shoulder).norm(dim=1).numpy()
ok = best_dist.numpy() < 0.03
angle = np.degrees(np.arccos(np.clip(best_cos.numpy(), -1, 1)))
out = {"throws": T, "reached_3cm": int(ok.sum()), "bins": {}}
for a, b in zip([0.3, 0.4, 0.5, 0.55, 0.6], [0.4, 0.5, 0.55, 0.6, 0.7]):
    s = (r >= a) & (r < b)
    out["bins"][f"{a:.2f}..{b:.2f} m"] = {
        "throws": int(s.sum()), "reached_3cm": round(float(ok[s].mean()), 3),
        "median_deg_off_head_on_where_reached": round(float(np.median(angle[s & ok])), 1) if (s & ok).any() else None,
        "share_within_35_deg": round(float((ok & (angle < 35))[s].mean()), 3),
        "held_in_the_pipeline": round(float(held[s].mean()), 3)}
print(json.dumps(out, indent=1))
