"""A kernel change that should leave the CPU's arithmetic alone, checked bit for bit (issue 8's rule for CPU figures).

    python tools/trajectory_dump.py OUT.npz [--num-envs 16] [--decisions 40] [--init CHECKPOINT] [--config FILE]
    python tools/trajectory_dump.py --compare A.npz B.npz

Runs the proactive learner's env as `warp-hand train` builds it (tools/profile_rollout.build) with a checkpoint's
networks acting (torch seeded, so the sampled actions repeat) and saves every decision's object positions, rewards
and soft-contact counts and the last soft positions, forces and depths. Run it in the tree before a change and after
(for an older tree: `git archive C kernels warp_hand train tools | tar -x -C DIR`, as tools/README says), then
--compare: every array must be equal, NaN for NaN. Sessions 25, 34 and 35 checked their kernel changes this way.
"""
import argparse
import sys

import numpy as np
import torch
import warp as wp
from profile_rollout import SHIPPED_SOFT_CONFIG, SHIPPED_SOFT_INIT, build


def dump(path: str, num_envs: int, decisions: int, init: str, config: str) -> int:
    wp.config.quiet = True
    torch.manual_seed(0)
    env, runner = build("cpu", num_envs, "soft", config, init)
    obs = env.get_observations()
    out = {"obj_pos": [], "reward": [], "soft_count": []}
    for _ in range(decisions):
        with torch.inference_mode():
            obs, reward, _, _ = env.step(runner.alg.act(obs))
        out["obj_pos"].append(env.sim.state.obj_pos.numpy().copy())
        out["reward"].append(reward.numpy().copy())
        out["soft_count"].append(env.sim.derived.soft_count.numpy().copy())
    arrays = {k: np.array(v) for k, v in out.items()}
    d = env.sim.derived
    arrays |= {"soft_pos": env.sim.state.soft_pos.numpy(), "soft_force": d.soft_force.numpy(),
               "soft_pen": d.soft_pen.numpy()}
    np.savez(path, **arrays)
    print(f"{path}: {decisions} decisions of {num_envs} envs, {int((arrays['soft_count'] > 0).sum())} env-decisions "
          "in soft contact")
    return 0


def compare(a_path: str, b_path: str) -> int:
    a, b = np.load(a_path), np.load(b_path)
    differ = [k for k in a.files if k not in b.files or not np.array_equal(a[k], b[k], equal_nan=True)]
    for k in a.files:
        print(f"{k:12s} {'equal' if k not in differ else 'DIFFERS'}")
    return 1 if differ else 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", nargs="?", help="the .npz to write")
    p.add_argument("--compare", nargs=2, metavar=("A", "B"), help="two dumps: exit 1 unless every array is equal")
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--decisions", type=int, default=40)
    p.add_argument("--init", default=SHIPPED_SOFT_INIT)
    p.add_argument("--config", default=SHIPPED_SOFT_CONFIG)
    a = p.parse_args(argv)
    if a.compare:
        return compare(*a.compare)
    if not a.out:
        p.error("give OUT.npz or --compare A B")
    return dump(a.out, a.num_envs, a.decisions, a.init, a.config)


if __name__ == "__main__":
    sys.exit(main())
