"""What a recorded CPU launch's Python costs: each command of one substep (soft hand, --envs E, default 1) replayed
as HandSim records it (warp's record_cmd: `Launch.launch`, which builds and fills a ctypes argument struct on every
call) against the same kernel called with its argument struct filled once (what a CPU graph replays).

    python reports/cpu-2026-12-21-s33/micro/prepacked_args.py [E]

Session 33's measurement before building the CPU graph (BENCHMARKS.md). Uses Warp 1.19's internals
(`Kernel._invoke_cache`, `Launch.hooks` / `.params`): a measurement, not product code.
"""
import ctypes
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path[:0] = [ROOT, os.path.join(ROOT, "tools")]

import numpy as np  # noqa: E402
import warp as wp  # noqa: E402
from cpu_commands import name_of, per_call_us  # noqa: E402
from warp._src.context import invoke  # noqa: E402

from warp_hand.model import HandBuilder  # noqa: E402
from warp_hand.sim import HandSim  # noqa: E402


def prepacked(launch):
    """launch (a recorded command's bound `launch`) as a call with its argument struct filled once."""
    cmd = launch.__self__
    if not hasattr(cmd, "kernel") or cmd.block_dim > 1:
        return launch  # a memset, or a tiled launch: as recorded
    invoke(cmd.kernel, cmd.hooks, cmd.params, False)  # fills the kernel's struct cache (runs it once)
    struct, fields = cmd.kernel._invoke_cache[(tuple(type(p) for p in cmd.params[1:]), False)]
    args = struct()
    for i, f in enumerate(fields):
        setattr(args, f[0], cmd.params[1 + i])
    forward, bounds, packed = cmd.hooks.forward, ctypes.byref(cmd.params[0]), ctypes.byref(args)

    def run():
        forward(bounds, packed)
    run.keep = (args, cmd)
    return run


def main() -> None:
    wp.config.quiet = True
    envs = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    model = HandBuilder("soft").finalize(envs, wp.get_device("cpu"))
    model.set_object_shapes(np.zeros(envs, int))
    sim = HandSim(model, substeps=2, use_graph=False)
    sim.step()  # records the commands
    total = [0.0, 0.0]
    print(f"{'command':24s} {'recorded':>9s} {'prepacked':>9s}  (us a call)")
    for c in sim._commands[(True, False, 0)]:
        a, b = per_call_us(c, 1000), per_call_us(prepacked(c), 1000)
        total[0] += a
        total[1] += b
        print(f"{name_of(c):24s} {a:9.2f} {b:9.2f}")
    print(f"{'sum':24s} {total[0]:9.2f} {total[1]:9.2f}")


if __name__ == "__main__":
    main()
