"""Memory traffic of one substep, per kernel: the bytes of the arrays each launch reads and writes.

    python -m warp_hand.kernels.traffic [--soft] [--envs 64] [--bench FILE.json]

Counts, for every launch of one substep, each array argument once: inputs as reads, outputs as writes
(an output that the kernel also reads, e.g. an accumulator, is counted once, as a write). Arrays whose
first dimension is the env count are per-env traffic; the others (model tables shared by all envs: point
rest positions, skinning weights, bone lengths) are counted apart, as one copy that stays in cache. This
is the floor a memory-bound substep cannot beat: per-env bytes x envs / bandwidth. With --bench (a
`warp-hand bench --json` file of the same hand) it prints each kernel's measured time beside its floor at
the bench's largest env count and the bandwidth given by --gbps.
"""
from __future__ import annotations

import argparse
import json

import warp as wp


def substep_traffic(soft: bool, num_envs: int = 64) -> dict[str, dict[str, int]]:
    """{kernel: {"read", "write", "shared"}} bytes per env (read, write) and in all (shared) for one substep."""
    from warp_hand.model import HandBuilder
    from warp_hand.sim import HandSim

    model = HandBuilder("soft" if soft else "skeleton").finalize(num_envs, "cpu")
    sim = HandSim(model, substeps=1, use_graph=False)
    out: dict[str, dict[str, int]] = {}
    plain, plain_tiled = wp.launch, wp.launch_tiled

    def tally(kernel, inputs, outputs):
        name = kernel.key
        row = out.setdefault(name, {"read": 0, "write": 0, "shared": 0, "launches": 0})
        row["launches"] += 1
        seen = set()
        parent = {id(view): a for a, view in sim._flat.values()}  # a flat view counts as the array it views
        for kind, args in (("write", outputs), ("read", inputs)):
            for a in args:
                a = parent.get(id(a), a)
                if not isinstance(a, wp.array) or id(a) in seen:
                    continue
                seen.add(id(a))
                size = a.capacity
                if a.shape[0] == num_envs:
                    row[kind] += size // num_envs
                else:
                    row["shared"] += size

    def count(kernel, dim, inputs=(), outputs=(), **kw):
        tally(kernel, inputs, outputs)
        return plain(kernel, dim=dim, inputs=inputs, outputs=outputs, **kw)

    def count_tiled(kernel, dim, inputs=(), outputs=(), **kw):  # the object solve (one block per env)
        tally(kernel, inputs, outputs)
        return plain_tiled(kernel, dim=dim, inputs=inputs, outputs=outputs, **kw)

    wp.launch, wp.launch_tiled = count, count_tiled
    try:
        sim._targets()
        sim.substep(sim.state, sim._next)
    finally:
        wp.launch, wp.launch_tiled = plain, plain_tiled
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m warp_hand.kernels.traffic", description=__doc__.split("\n\n")[0])
    p.add_argument("--soft", action="store_true")
    p.add_argument("--envs", type=int, default=64, help="envs of the counting model (any; per-env bytes)")
    p.add_argument("--bench", default=None, metavar="FILE.json", help="measured kernel times to set beside")
    p.add_argument("--gbps", type=float, default=3015.0, help="memory bandwidth [GB/s] (H100 copy, measured)")
    p.add_argument("--json", default=None, metavar="FILE")
    a = p.parse_args(argv)
    wp.config.log_level = wp.LOG_WARNING
    t = substep_traffic(a.soft, a.envs)
    row = None
    if a.bench:
        rows = json.load(open(a.bench))
        row = max(rows, key=lambda r: r["num_envs"])
    n = row["num_envs"] if row else None
    print(f"{'kernel':34s} {'read B/env':>11s} {'write B/env':>11s} {'shared B':>9s}"
          + (f" {'floor ms @' + str(n):>14s} {'measured ms':>12s} {'x floor':>8s}" if row else ""))
    total = {"read": 0, "write": 0}
    for name, r in sorted(t.items()):
        total["read"] += r["read"]
        total["write"] += r["write"]
        line = f"{name:34s} {r['read']:11,d} {r['write']:11,d} {r['shared']:9,d}"
        if row:
            floor = (r["read"] + r["write"]) * n / (a.gbps * 1e9) * 1e3
            meas = next((v for k, v in row["kernels"].items() if k.rsplit("_", 1)[0] == name), None)  # name_hash
            line += f" {floor:14.4f} {meas if meas is not None else float('nan'):12.4f}"
            line += f" {meas / floor:8.1f}" if meas else ""
        print(line)
    per_env = total["read"] + total["write"]
    print(f"{'substep':34s} {total['read']:11,d} {total['write']:11,d}   -> {per_env:,d} B per env-substep")
    if row:
        floor = per_env * n / (a.gbps * 1e9) * 1e3
        meas = n / row["env_substeps_per_s"] * 1e3
        print(f"at {n} envs and {a.gbps:.0f} GB/s: floor {floor:.3f} ms per substep, measured {meas:.3f} ms "
              f"(graph replay), {meas / floor:.1f}x the floor")
    if a.json:
        from warp_hand.output_dir import write_text_atomic

        write_text_atomic(a.json, json.dumps({"per_kernel": t, "bytes_per_env_substep": per_env}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
