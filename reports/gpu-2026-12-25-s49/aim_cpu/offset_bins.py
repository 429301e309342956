"""Session 49: held vs where the object's straight relative path crosses the palm plane, from hand-over banks."""
import sys

import numpy as np
import torch

from warp_hand.envs.reactive import path_offset, quat_matrix

rows = []
for f in sys.argv[1:]:
    z = np.load(f)
    R = quat_matrix(torch.tensor(z["wrist_rot"]))
    local = (torch.tensor(z["rel_pos"])[:, None] @ R)[:, 0]
    vlocal = (torch.tensor(z["rel_vel"])[:, None] @ R)[:, 0]
    off = path_offset(local, vlocal).numpy()
    t = -local[:, 2] / vlocal[:, 2]
    cross = (local[:, :2] + vlocal[:, :2] * t[:, None]).numpy()
    rows.append((off, cross, z["held"], z["shape"], local.numpy(), vlocal.numpy()))
off, cross, held, shape, local, vlocal = (np.concatenate(x) for x in zip(*rows))
none = np.isnan(off)
print(f"{len(off)} hand-overs, held {held.mean():.3f}; no plane crossing {none.mean():.3f}",
      f"(held {held[none].mean():.3f})")
edges = [0, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.15, 0.2, 1.0]
for a, b in zip(edges[:-1], edges[1:]):
    m = (off >= a) & (off < b)
    print(f"offset {a:.2f}-{b:.2f} m: {m.sum():5d} ({m.mean():.3f}) held {held[m].mean():.3f}")
ok = ~np.isnan(off)
for axis, name in ((0, "x (across the palm)"), (1, "y (towards the fingers)")):
    print(name)
    for a, b in zip([-1, -0.08, -0.04, -0.02, 0, 0.02, 0.04, 0.08], [-0.08, -0.04, -0.02, 0, 0.02, 0.04, 0.08, 1]):
        m = ok & (cross[:, axis] >= a) & (cross[:, axis] < b)
        print(f"  {a:+.2f}..{b:+.2f}: {m.sum():5d} held {held[m].mean():.3f}")
print("median crossing of held (x, y):", np.median(cross[ok & held], 0),
      " of dropped:", np.median(cross[ok & ~held], 0))
print("mean crossing of held (x, y):", cross[ok & held].mean(0))
