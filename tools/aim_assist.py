"""Session 49: the whole pipeline with the scripted aim correction (warp_hand/envs/aim_assist.py) on top of the
trained reactive brain, at a chosen gain, horizon and aim point, for sweeps:

    python tools/aim_assist.py --throws 512 --seed 5 --gain 0.3 --deadband 0.05 [--policies DIR] [--json OUT]

prints `warp-hand handover`'s JSON (held, aim_offset_m, ...) with the settings; --gain 0 is the plain pipeline.
`warp-hand handover` and `warp-hand catch` run it by default (--aim-gain, --aim-deadband) at the default horizon
and point; session 49's sweep is in reports/gpu-2026-12-25-s49/assist_cpu/.
"""
from __future__ import annotations

import argparse
import json
import sys


def main(argv=None) -> int:
    import torch

    from warp_hand.aim_gain import DEFAULT_AIM_DEADBAND, DEFAULT_AIM_GAIN
    from warp_hand.catching import catching_config
    from warp_hand.envs.aim_assist import AIM_POINT, AimAssist
    from warp_hand.envs.timing import TimingEnv
    from warp_hand.handover import measure, summarize
    from warp_hand.policies import load_brains

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--throws", type=int, default=512)
    p.add_argument("--hand", default="soft")
    p.add_argument("--policies", default=None)
    p.add_argument("--device", default="cpu")
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--gain", type=float, default=DEFAULT_AIM_GAIN,
                   help="the share of the aim error corrected a tick (0: off; default `catch`'s)")
    p.add_argument("--horizon", type=float, default=0.6, help="how far ahead the path is searched [s]")
    p.add_argument("--point", type=float, nargs=2, default=AIM_POINT, help="the aim point in the palm plane [m]")
    p.add_argument("--deadband", type=float, default=DEFAULT_AIM_DEADBAND,
                   help="only the aim error beyond this is corrected [m] (default `catch`'s)")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    reactive, proactive, meta = load_brains(a.policies, a.hand, "trained", "trained", a.seed, None)
    env = TimingEnv(a.throws, reactive, proactive, a.device, catching_config(meta, hand=a.hand, seed=a.seed))
    if a.gain > 0:
        env._aim = AimAssist(env.reactive_env, a.gain, a.horizon, tuple(a.point), deadband=a.deadband)
    ticks = torch.zeros((), device=env.device)
    if env._aim is not None:  # count the ticks it acts on
        inner = env._aim.correction

        def counted(mask):
            nonlocal ticks
            out = inner(mask)
            ticks = ticks + (out.abs().sum(1) > 0).sum()
            return out
        env._aim.correction = counted
    m = measure(env, meta)
    out = summarize(m) | {"gain": a.gain, "horizon": a.horizon, "point": list(a.point), "deadband": a.deadband,
                          "seed": a.seed, "assisted_ticks_per_throw": float(ticks) / a.throws}
    print(json.dumps(out))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
