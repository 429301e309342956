"""Why the soft hand holds no spheres (issue 5): `python -m train.evaluate` with the sphere (or cube) changed.

    python tools/sphere_probe.py [--radius R] [--inertia-scale S] [--seen-as-cube] [--cube-half H] -- EVALUATE-ARGS...

EVALUATE-ARGS are those of `python -m train.evaluate` (e.g. `proactive POLICY --episodes 509 --num-envs 509
--env '{"handover_bank": ..., "handover_bank_order": "in_order", "handover_wrist": "path"}'`). The changes,
each for this run only (assets/objects.json is not touched):
- --radius R: the sphere's radius [m] (objects.json: 0.035), its mass kept; the inertia follows the radius.
- --inertia-scale S: the sphere's inertia times S (1000: it hardly turns, so it slides instead of rolling).
- --seen-as-cube: the proactive brain's shape inputs (the id and the one-hot) say "cube" where a sphere flies;
  the physics still has the sphere.
- --cube-half H: the cube's half extent [m] (objects.json: 0.025), its mass kept: the same test of size on a shape
  that does not roll.
Prints evaluate's JSON (per-shape success).
"""
from __future__ import annotations

import argparse
import copy
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout, for train/

import warp as wp  # noqa: E402

import warp_hand.envs.proactive as proactive  # noqa: E402
import warp_hand.objects as objects  # noqa: E402


def patch_sphere(radius: float | None, inertia_scale: float, cube_half: float | None = None):
    """ObjectTable.load with the sphere's radius and inertia (and the cube's size) changed; returns the function that
    undoes it."""
    original = objects.ObjectTable.__dict__["load"]
    load = original.__func__

    def patched(cls, doc=None):
        doc = copy.deepcopy(doc if doc is not None else objects.load_json("objects.json"))
        if radius is not None:
            doc["shapes"][0]["radius"] = radius
        if cube_half is not None:
            doc["shapes"][1]["half_extents"] = [cube_half] * 3
        table = load(cls, doc)
        table.shapes[0].inertia = table.shapes[0].inertia * inertia_scale
        return table

    objects.ObjectTable.load = classmethod(patched)
    return lambda: setattr(objects.ObjectTable, "load", original)


class _Relabelled:
    """An attribute proxy with some attributes replaced."""

    def __init__(self, inner, **replace):
        self._inner = inner
        self.__dict__.update(replace)

    def __getattr__(self, name):
        return getattr(self._inner, name)


def patch_seen_as_cube():
    """proactive.observe with spheres (shape 0) shown to the brain as cubes (1); returns the undo."""
    observe = proactive.observe

    def patched(sim, obs_out, latch):
        shape = wp.to_torch(sim.model.obj_shape).clone()
        shape[shape == 0] = 1
        model = _Relabelled(sim.model, obj_shape=wp.from_torch(shape))
        return observe(_Relabelled(sim, model=model), obs_out, latch)

    proactive.observe = patched
    return lambda: setattr(proactive, "observe", observe)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--radius", type=float, default=None)
    p.add_argument("--inertia-scale", type=float, default=1.0)
    p.add_argument("--seen-as-cube", action="store_true")
    p.add_argument("--cube-half", type=float, default=None)
    p.add_argument("evaluate_args", nargs=argparse.REMAINDER)
    a = p.parse_args(argv)
    if a.radius is not None and not 0.005 <= a.radius <= 0.1:
        p.error(f"--radius must be within [0.005, 0.1] m, not {a.radius}")
    if a.cube_half is not None and not 0.005 <= a.cube_half <= 0.1:
        p.error(f"--cube-half must be within [0.005, 0.1] m, not {a.cube_half}")
    if a.inertia_scale <= 0.0:
        p.error(f"--inertia-scale must be > 0, not {a.inertia_scale}")
    rest = a.evaluate_args[1:] if a.evaluate_args[:1] == ["--"] else a.evaluate_args
    patch_sphere(a.radius, a.inertia_scale, a.cube_half)
    if a.seen_as_cube:
        patch_seen_as_cube()
    from train.evaluate import main as evaluate
    return evaluate(rest)


if __name__ == "__main__":
    sys.exit(main())
