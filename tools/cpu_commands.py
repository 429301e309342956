"""What each launch of a substep costs on the CPU (issue 8's CPU target), and what the substep costs as a graph.

    python tools/cpu_commands.py [--envs 1] [--hand soft] [--repeats 2000] [--json OUT]

`warp-hand bench`'s per-kernel pass synchronizes and times around every launch, which at one env costs more
than the kernels (its sum was 1.8 ms a substep where the substep takes 0.56 ms, session 31). This builds the
HandSim as the bench does, with use_graph=False lets it record its CPU commands (HandSim._replay_step: warp's
record_cmd), and replays each command of one substep --repeats times on its own. Also timed, as the floor of any
launch: an empty kernel over one thread and a vec3 copy over one thread per soft point; and, as the simulator
steps on the CPU since session 33, one substep of a 40-substep policy step replayed from its CPU graph
(HandSim.use_graph), with no Python between its launches. The object sits where the reset leaves it (no
contact), so the contact work is left out. Compare figures from the same run only: this VM's speed drifts by up
to 4x over hours (BENCHMARKS.md, session 30).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout

import numpy as np  # noqa: E402
import warp as wp  # noqa: E402


@wp.kernel
def _empty(a: wp.array(dtype=float)):
    wp.tid()


@wp.kernel
def _copy(a: wp.array2d(dtype=wp.vec3), b: wp.array2d(dtype=wp.vec3)):
    e, i = wp.tid()
    b[e, i] = a[e, i]


GRAPH_SUBSTEPS = 40  # a policy step at 25 Hz


def per_call_us(fn, repeats: int) -> float:
    """The best of 3 timings of repeats calls of fn, in microseconds a call."""
    fn()
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(repeats):
            fn()
        best = min(best, time.perf_counter() - t0)
    return best / repeats * 1e6


def name_of(command) -> str:
    owner = getattr(command, "__self__", None)
    kernel = getattr(owner, "kernel", None)
    if kernel is not None:
        return kernel.key
    return f"{getattr(command, '__name__', 'call')} {tuple(owner.shape)}" if owner is not None else str(command)


def main(argv=None) -> int:
    wp.config.quiet = True
    from warp_hand.model import HandBuilder
    from warp_hand.sim import HandSim

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--envs", type=int, default=1)
    p.add_argument("--hand", default="soft", choices=["soft", "skeleton"])
    p.add_argument("--repeats", type=int, default=2000)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    if a.envs < 1 or a.repeats < 1:
        raise SystemExit("--envs and --repeats must be at least 1")
    device = wp.get_device("cpu")
    model = HandBuilder(a.hand).finalize(a.envs, device)
    model.set_object_shapes(np.zeros(a.envs, int))
    sim = HandSim(model, substeps=2, use_graph=False)
    sim.step()  # records the commands
    soft = model.num_points > 0
    # HandSim._replay_step's key (pending, integrate, parity) of a substep inside a policy step: with a soft layer
    # the previous substep's integration pending and its own left for the next
    key = (soft, not soft, 0)
    rows = [{"command": name_of(c), "us": round(per_call_us(c, a.repeats), 2)} for c in sim._commands[key]]
    n = max(model.num_points, 1)
    src = wp.zeros((a.envs, n), dtype=wp.vec3, device=device)
    dst = wp.zeros_like(src)
    empty = wp.launch(_empty, dim=1, inputs=[wp.zeros(1, device=device)], device=device, record_cmd=True)
    copy = wp.launch(_copy, dim=(a.envs, n), inputs=[src, dst], device=device, record_cmd=True)
    floor = {"empty_kernel_us": round(per_call_us(empty.launch, a.repeats), 2),
             "vec3_copy_us": round(per_call_us(copy.launch, a.repeats), 2), "threads_of_copy": a.envs * n}
    graph_sim = HandSim(model, substeps=GRAPH_SUBSTEPS)  # the same substeps from the CPU graph (HandSim.use_graph)
    floor["graph_substep_us"] = round(per_call_us(graph_sim.step, max(a.repeats // GRAPH_SUBSTEPS, 1))
                                      / GRAPH_SUBSTEPS, 2)
    total = sum(r["us"] for r in rows)
    for r in rows:
        print(f"{r['command']:34s} {r['us']:9.1f} us  {100 * r['us'] / total:5.1f}%")
    print(f"{'one substep':34s} {total:9.1f} us  (of {a.envs} env(s): {1e3 / total / a.envs:.2f}x real time for "
          f"each at 1 kHz)")
    print(f"{'one substep from the CPU graph':34s} {floor['graph_substep_us']:9.1f} us  (a policy step of "
          f"{GRAPH_SUBSTEPS}: {1e3 / floor['graph_substep_us'] / a.envs:.2f}x real time)")
    print(f"floor: an empty launch {floor['empty_kernel_us']:.1f} us; a vec3 copy over {floor['threads_of_copy']} "
          f"threads {floor['vec3_copy_us']:.1f} us ({1e3 * floor['vec3_copy_us'] / floor['threads_of_copy']:.1f} ns "
          f"a thread)")
    if a.json:
        from warp_hand.output_dir import write_text_atomic

        write_text_atomic(a.json, json.dumps({"envs": a.envs, "hand": a.hand, "commands": rows,
                                              "substep_us": round(total, 2), **floor}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
