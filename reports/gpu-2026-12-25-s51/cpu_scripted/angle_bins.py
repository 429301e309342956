# Session 51: held vs the angle off head-on in recorded banks. args: BANK.npz ...
import sys

import numpy as np
import torch

from warp_hand.envs.reactive import path_offset, quat_matrix

H = []
A = []
W = []
O = []
S = []
for f in sys.argv[1:]:
    z = np.load(f)
    R = quat_matrix(torch.tensor(z["wrist_rot"])).numpy()
    n = R[:, :, 2]
    rv = z["rel_vel"]
    wv = rv + z["palm_vel"]
    local = np.einsum("ni,nij->nj", z["rel_pos"], R)
    vl = np.einsum("ni,nij->nj", rv, R)
    O.append(path_offset(torch.tensor(local), torch.tensor(vl)).numpy())
    for v, L in ((rv, A), (wv, W)):
        d = v / np.linalg.norm(v, axis=1, keepdims=True)
        L.append(np.degrees(np.arccos(np.clip(-(d * n).sum(1), -1, 1))))
    H.append(z["held"])
    S.append(z["shape"])
H, A, W, O, S = map(np.concatenate, (H, A, W, O, S))
print("palm speed median", "angle rel med", np.median(A), "world med", np.median(W))
for name, X in (("rel", A), ("world", W)):
    print(name)
    for a, b in [(0, 25), (25, 35), (35, 45), (45, 55), (55, 65), (65, 90), (90, 180)]:
        m = (X >= a) & (X < b)
        g = m & (O < 0.08)
        print(f"  {a}-{b}: {m.sum():5d} held {H[m].mean():.3f} | off<8cm {g.sum():5d} held {H[g].mean():.3f}")
for s in np.unique(S):
    m = S == s
    print("shape", s, "median rel angle", np.median(A[m]), "held", H[m].mean())
