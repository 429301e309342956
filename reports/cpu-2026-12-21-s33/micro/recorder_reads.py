"""The body of warp-hand catch's observer (warp_hand.catching.Recorder.__call__: first contact and contact time)
at one soft env, reading its three arrays with numpy() every call against views made once; µs a call.

    python reports/cpu-2026-12-21-s33/micro/recorder_reads.py
"""
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402
import warp as wp  # noqa: E402

from warp_hand.model import HandBuilder  # noqa: E402
from warp_hand.sim import HandSim  # noqa: E402


def main() -> None:
    wp.config.quiet = True
    model = HandBuilder("soft").finalize(1, "cpu")
    model.set_object_shapes(np.zeros(1, int))
    d = HandSim(model, substeps=40).derived
    first, contact, active = np.full(1, -1), np.zeros(1, int), np.ones(1, bool)

    def body(pen, count, touch):
        touching = (pen() > 0).any(axis=1) | (count() > 0)
        first[touching & (first < 0) & active] = 1
        contact[:] += (touch()[:, :2].sum(1) > 0) & active

    views = [a.numpy() for a in (d.contact_pen, d.soft_count, d.touch_count)]
    for name, readers in (("numpy() each call", (d.contact_pen.numpy, d.soft_count.numpy, d.touch_count.numpy)),
                          ("views made once", tuple((lambda v=v: v) for v in views))):
        t0 = time.perf_counter()
        for _ in range(2000):
            body(*readers)
        print(f"{name}: {(time.perf_counter() - t0) / 2000 * 1e6:.1f} us a call")


if __name__ == "__main__":
    main()
