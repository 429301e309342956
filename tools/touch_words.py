"""How an env's touching soft points spread over soft_bits' 32-bit words while a brain acts (issue 8, session 35).

    python tools/touch_words.py [--num-envs 64] [--decisions 24] [--init CHECKPOINT] [--config FILE] [--device cpu]

Runs the proactive learner's env as `warp-hand train` builds it (tools/profile_rollout.build) with a checkpoint's
networks acting and, after each decision, counts for every env in soft contact its touching points and the words
with a bit set. The object solve (kernels.object_body.next_touching) runs a warp's contact work once per word with a
bit set when lane k takes bit k of each word (session 25), and ceil(points / lanes) times when it takes ranks.
"""
import argparse

import numpy as np
import torch
import warp as wp
from profile_rollout import SHIPPED_SOFT_CONFIG, SHIPPED_SOFT_INIT, build


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--num-envs", type=int, default=64)
    p.add_argument("--decisions", type=int, default=24)
    p.add_argument("--init", default=SHIPPED_SOFT_INIT)
    p.add_argument("--config", default=SHIPPED_SOFT_CONFIG)
    a = p.parse_args(argv)
    wp.config.quiet = True
    env, runner = build(a.device, a.num_envs, "soft", a.config, a.init)
    alg = runner.alg
    alg.train_mode()
    obs = env.get_observations()
    points, words = [], []
    for _ in range(a.decisions):
        with torch.inference_mode():
            obs = env.step(alg.act(obs))[0]
        bits = env.sim.derived.soft_bits.numpy()
        count = np.array([[bin(int(w)).count("1") for w in row] for row in bits])
        for row in count[count.sum(axis=1) > 0]:
            points.append(row.sum())
            words.append((row > 0).sum())
    n, w = np.array(points), np.array(words)
    print(f"{len(n)} env-decisions in soft contact: {n.mean():.1f} touching points (median {np.median(n):.0f}, "
          f"max {n.max()}) in {w.mean():.1f} words with a bit set; rounds a phase at 32 lanes: bit k of each word "
          f"{w.mean():.1f}, by rank {np.ceil(n / 32).mean():.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
