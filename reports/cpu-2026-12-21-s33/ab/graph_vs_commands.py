"""The CPU graph against the recorded commands in one process: a policy step (40 substeps) of the soft hand with
random PD targets and thrown objects (reset before each round), from HandSim(use_graph=True) and from
HandSim(use_graph=False), alternating which goes first; microseconds a substep, one figure a round.

    python reports/cpu-2026-12-21-s33/ab/graph_vs_commands.py ENVS ROUNDS STEPS   # session 33: 1 6 10, 16 6 10
"""
import json
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402
import warp as wp  # noqa: E402

from warp_hand.model import HandBuilder  # noqa: E402
from warp_hand.rotations import quat_axis_angle  # noqa: E402
from warp_hand.scenarios import random_targets, random_throws, reset_all  # noqa: E402
from warp_hand.sim import HandSim  # noqa: E402


def main() -> None:
    wp.config.quiet = True
    envs, rounds, steps = (int(x) for x in sys.argv[1:4])
    rng = np.random.default_rng(0)
    model = HandBuilder("soft").finalize(envs, "cpu")
    model.set_object_shapes(rng.integers(0, 4, envs))
    sims = {g: HandSim(model, substeps=40, use_graph=g) for g in (True, False)}
    wrist_pos = np.tile([0.0, 1.2, 0.0], (envs, 1))
    wrist_rot = np.stack([quat_axis_angle(a, rng.uniform(0, np.pi)) for a in rng.normal(size=(envs, 3))])
    throw = random_throws(model, rng, wrist_pos, wrist_rot)
    targets = [wp.array(random_targets(model, rng), dtype=float, device="cpu") for _ in range(8)]
    res = {True: [], False: []}
    for r in range(rounds):
        for g in ((True, False) if r % 2 == 0 else (False, True)):
            s = sims[g]
            reset_all(s, np.zeros(model.num_links), wrist_pos, wrist_rot, *throw)
            s.step()  # the first: records the commands or captures the graph
            t0 = time.perf_counter()
            for i in range(steps):
                wp.copy(s.control.q_target, targets[i % 8])
                s.step()
            res[g].append((time.perf_counter() - t0) / steps / 40 * 1e6)
    out = {("graph" if g else "commands"): {"best_us": min(v), "median_us": float(np.median(v)),
                                            "all": [round(x, 1) for x in v]} for g, v in res.items()}
    out["envs"] = envs
    print(json.dumps(out))


if __name__ == "__main__":
    main()
