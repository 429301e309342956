"""Session 50: what the scripted aim correction costs a tick of the whole pipeline (warp_hand/envs/aim_assist.py).

    python tools/bench_aim.py --device cuda --envs 4096 --ticks 120 [--json OUT]

Steps `catch`'s pipeline (the shipped brains, the trained timing brain, auto-reset on, so every tick is a full one)
for --ticks ticks after --warmup, three ways: the correction off; on (AimAssist's solve_spd, torch.linalg.solve_ex
without its error check); and on with torch.linalg.solve, which on CUDA reads the solver's status back to the host
each tick (the correction's solve until session 50). Prints pipeline ticks/s and env-ticks/s for each; nothing is
timed in the tests.
"""
from __future__ import annotations

import argparse
import json
import sys
import time


def main(argv=None) -> int:
    import torch

    import warp_hand.envs.aim_assist as aim_assist
    from warp_hand.aim_gain import DEFAULT_AIM_DEADBAND, DEFAULT_AIM_GAIN
    from warp_hand.catching import catching_config
    from warp_hand.envs.timing import TimingEnv
    from warp_hand.policies import load_brains

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--envs", type=int, default=64)
    p.add_argument("--ticks", type=int, default=20)
    p.add_argument("--warmup", type=int, default=5)
    p.add_argument("--hand", default="soft")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    reactive, proactive, meta = load_brains(None, a.hand, "trained", "trained", 0, None)
    sync = torch.cuda.synchronize if a.device.startswith("cuda") else (lambda: None)
    checked = lambda A, b: torch.linalg.solve(A, b)  # noqa: E731
    out = {"device": a.device, "envs": a.envs, "ticks": a.ticks}
    for name, gain, solve in (("off", 0.0, None), ("on", DEFAULT_AIM_GAIN, aim_assist.solve_spd),
                              ("on_checked_solve", DEFAULT_AIM_GAIN, checked)):
        saved = aim_assist.solve_spd
        aim_assist.solve_spd = solve or saved
        try:
            env = TimingEnv(a.envs, reactive, proactive, a.device,
                            catching_config(meta, hand=a.hand, aim_gain=gain, aim_deadband=DEFAULT_AIM_DEADBAND))
            obs = env.get_observations()["policy"]
            for i in range(a.warmup + a.ticks):
                if i == a.warmup:
                    sync()
                    t0 = time.perf_counter()
                with torch.no_grad():
                    obs = env.step(meta(obs))[0]["policy"]
            sync()
            dt = time.perf_counter() - t0
        finally:
            aim_assist.solve_spd = saved
        out[name] = {"ticks_per_s": a.ticks / dt, "env_ticks_per_s": a.ticks * a.envs / dt}
        print(f"{name}: {a.ticks / dt:.1f} ticks/s, {a.ticks * a.envs / dt:,.0f} env-ticks/s", flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
