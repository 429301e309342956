"""How steep an open, palm-up hand can be and still keep each shape: the object is set on the palm
(`scenarios.press_start`), the hand turned about its x axis so that the fingers rise by TILT degrees
(gravity pulls along the palm towards the wrist at sin(TILT) g), and left for 1 s. Printed: the
object's palm-frame y (from the wrist towards the fingers) every 0.2 s; it leaves over the heel of the
hand below y ~ 0.

    python tools/tilt_on_palm.py [--hands skeleton soft soft_heel] [--tilts 0 10 20 30]

Found 2026-12-15 (TRAINING.md): on the thesis's layer (hand "soft") a cube slid off at 10 degrees and a
sphere rolled off the flat palm (tilt 0): the lumbricales start at a third of the metacarpals, so the
layer ends 1-2 cm before the heel in a 1 cm step and the palm slopes to the wrist; the skeleton hand keeps
the cube to 20 degrees, and so does "soft_heel" (the lumbricales from the metacarpals' bases).
"""
from __future__ import annotations

import argparse

import numpy as np
import warp as wp

from warp_hand.asset_files import HAND_KINDS
from warp_hand.evaluation import SHAPES
from warp_hand.model import HandBuilder
from warp_hand.scenarios import tilted_palm_track
from warp_hand.sim import HandSim


def palm_track(hand: str, shape: int, tilt_deg: float) -> list[float]:
    """The object's palm-frame y [m] every 0.2 s for 1 s on the open hand tilted fingers-up by tilt_deg."""
    model = HandBuilder(hand).finalize(1, "cpu")
    model.set_object_shapes(np.array([shape]))
    return tilted_palm_track(HandSim(model, substeps=20), tilt_deg)  # 20 ms a step, every 10th step


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--hands", nargs="+", default=list(HAND_KINDS), choices=HAND_KINDS)
    p.add_argument("--tilts", nargs="+", type=float, default=[0.0, 10.0, 20.0, 30.0])
    p.add_argument("--shapes", nargs="+", default=list(SHAPES), choices=SHAPES)
    a = p.parse_args()
    wp.config.log_level = wp.LOG_WARNING
    print(f"{'hand':10s} {'shape':8s} {'tilt':>5s}  palm-frame y [cm] at 0.2, 0.4 .. 1.0 s")
    for hand in a.hands:
        for name in a.shapes:
            for tilt in a.tilts:
                ys = palm_track(hand, SHAPES.index(name), tilt)
                print(f"{hand:10s} {name:8s} {tilt:5.0f}  " + " ".join(f"{100 * y:7.1f}" for y in ys), flush=True)


if __name__ == "__main__":
    main()
