"""Each shape set on the open, palm-up hand and left to rest under gravity for 0.5 s (`scenarios.press_start`):
the inside sensors that touch it, and its height, for the skeleton and the soft hand.

    python tools/rest_on_palm.py

Found 2026-12-15 (TRAINING.md): on the soft hand a resting cube, capsule or prism touches no inside sensor (the
skeleton: 5-8), as it rests 8.8 mm higher on the palm's soft layer and the sensors reach 6 mm beyond the bones.
"""
import numpy as np
import warp as wp

from warp_hand.model import HandBuilder
from warp_hand.scenarios import press_start, settle_hand
from warp_hand.sim import HandSim

SHAPES = ("sphere", "cube", "capsule", "prism")


def main() -> None:
    wp.config.log_level = wp.LOG_WARNING
    print(f"{'hand':9s} {'shape':8s} {'inside touches after 20, 120 .. 420 ms':36s} {'rest height [m]':>15s}")
    for hand in ("skeleton", "soft"):
        for shape in range(4):
            m = HandBuilder(hand).finalize(1, "cpu")
            m.set_object_shapes(np.array([shape]))
            sim = HandSim(m, substeps=20)
            settled = settle_hand(sim)
            press_start(sim, settled if m.num_points else None)
            counts = []
            for _ in range(25):  # 25 steps of 20 ms
                sim.step()
                counts.append(int(sim.derived.touch_count.numpy()[0, :2].sum()))
            print(f"{hand:9s} {SHAPES[shape]:8s} {str(counts[::5]):36s} {float(sim.state.obj_pos.numpy()[0, 1]):15.4f}")


if __name__ == "__main__":
    main()
