"""What soft_predict's time at one env is made of: the kernel and variants of it, each launched 100 times from a
CPU graph (no Python between launches), alternating rounds; microseconds a launch over 1,424 points.

    python reports/cpu-2026-12-21-s33/micro/soft_predict_parts.py [ENVS] [ROUNDS]

The variants are made from kernels/soft.py's source text (into a temporary module): `floor` (the same arguments,
one write), `no_contact` (everything before the object test), `skin_only` (the skinning and the rest point's
velocity, two writes), `const_reach` (the object test against a constant radius instead of shape_bound) and
`chunk32` (each thread loops over 32 points; checked to write the same arrays bit for bit). Session 33.
"""
import importlib.util
import json
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402
import warp as wp  # noqa: E402

from warp_hand.model import HandBuilder  # noqa: E402
from warp_hand.scenarios import random_targets  # noqa: E402
from warp_hand.sim import HandSim  # noqa: E402


def variants_source() -> str:
    src = open(os.path.join(ROOT, "kernels", "soft.py")).read()
    src = src.replace("from .geometry", "from warp_hand.kernels.geometry")
    a, b = src.index("@wp.kernel\ndef soft_predict("), src.index("@wp.kernel\ndef soft_integrate(")
    k = src[a:b]
    head, body = k.split("    t = wp.tid()\n")
    out = [src]
    out.append(head.replace("def soft_predict(", "def v_floor(") + "    t = wp.tid()\n    soft_pen_out[t] = 0.0\n")
    cut = k.index("    rel = x - obj_pos_in[e]")
    out.append(k[:cut].replace("def soft_predict(", "def v_no_contact(") + "    soft_pen_out[t] = 0.0\n")
    cut = k.index("    m_eff = point_mass")
    out.append(k[:cut].replace("def soft_predict(", "def v_skin_only(")
               + "    soft_rest_out[t] = xr\n    soft_vpred_out[t] = vr\n")
    out.append(k.replace("def soft_predict(", "def v_const_reach(").replace(
        "reach = shape_bound(obj_shape[e], obj_size[e]) + point_radius + 0.001", "reach = 0.05"))
    loop = "\n".join(("    " + line if line.strip() else line) for line in body.replace("        return\n",
                                                                                     "        continue\n").split("\n"))
    out.append(head.replace("def soft_predict(\n", "def v_chunk(\n    chunk: int,\n    total: int,\n")
               + "    c = wp.tid()\n    for t in range(c * chunk, wp.min(c * chunk + chunk, total)):\n" + loop)
    return "\n\n".join(s.rstrip() + "\n" for s in out)


def main() -> None:
    wp.config.quiet = True
    envs = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 9
    path = os.path.join(tempfile.mkdtemp(), "soft_variants.py")
    open(path, "w").write(variants_source())
    spec = importlib.util.spec_from_file_location("soft_variants", path)
    K = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(K)
    model = HandBuilder("soft").finalize(envs, "cpu")
    model.set_object_shapes(np.zeros(envs, int))
    sim = HandSim(model, substeps=4, use_graph=False)
    sim.control.q_target.assign(random_targets(model, np.random.default_rng(0)))
    sim.step()
    sim.step()
    m, d, p, f = model, sim.derived, model.params, sim.flat
    s0, s1 = sim.state, sim._next
    ins = [m.num_points, m.num_bones, d.soft_bits.shape[1], m.point_bone0, m.point_bone1, m.point_weight1,
           m.point_local0, m.point_local1, p.point_radius, p.point_mass, p.soft_kp, p.soft_kd, m.gravity, sim.dt,
           m.obj_shape, m.obj_size, f(d.body_pos), f(d.body_rot), f(d.body_com), f(d.body_vel), f(d.body_omega),
           f(s0.soft_pos), f(s0.soft_vel), 1, f(s1.soft_pos), s0.obj_pos, s0.obj_rot]
    outs = [f(s0.soft_pos), f(s0.soft_vel), f(d.soft_rest), f(d.soft_vpred), f(d.soft_normal), f(d.soft_pen),
            f(d.soft_force), d.soft_count, f(d.soft_bits)]
    total = m.num_envs * m.num_points
    chunk = 32
    launches = {
        "soft_predict": lambda: wp.launch(K.soft_predict, dim=total, inputs=ins, outputs=outs, device="cpu"),
        "floor": lambda: wp.launch(K.v_floor, dim=total, inputs=ins, outputs=outs, device="cpu"),
        "no_contact": lambda: wp.launch(K.v_no_contact, dim=total, inputs=ins, outputs=outs, device="cpu"),
        "skin_only": lambda: wp.launch(K.v_skin_only, dim=total, inputs=ins, outputs=outs, device="cpu"),
        "const_reach": lambda: wp.launch(K.v_const_reach, dim=total, inputs=ins, outputs=outs, device="cpu"),
        "chunk32": lambda: wp.launch(K.v_chunk, dim=(total + chunk - 1) // chunk, inputs=[chunk, total] + ins,
                                     outputs=outs, device="cpu"),
    }
    keep = [a.numpy().copy() for a in outs]
    written = {}
    for name in ("soft_predict", "chunk32"):  # the same inputs (pending: the integration reads vpred and force)
        for a, k in zip(outs, keep):
            a.assign(k)
        launches[name]()
        written[name] = [a.numpy().copy() for a in outs]
    assert all(np.array_equal(x, y) for x, y in zip(*written.values())), "chunk32 writes other values"
    graphs = {}
    for name, fn in launches.items():
        with wp.ScopedCapture(device="cpu") as cap:
            for _ in range(100):
                fn()
        graphs[name] = cap.graph
    times = {name: [] for name in graphs}
    for r in range(rounds):
        for name in (list(graphs) if r % 2 == 0 else list(graphs)[::-1]):
            wp.capture_launch(graphs[name])
            t0 = time.perf_counter()
            wp.capture_launch(graphs[name])
            times[name].append((time.perf_counter() - t0) / 100 * 1e6)
    print(json.dumps({"envs": envs, "points": total, **{n: {"best_us": round(min(v), 1),
                                                               "median_us": round(float(np.median(v)), 1)}
                                                           for n, v in times.items()}}))


if __name__ == "__main__":
    main()
