"""Side-by-side MP4 of the whole pipeline (Section 6.6, like the thesis's Figures 6.14 and 6.15): the same throw
with the trained and with the heuristic meta brain (the shipped or given reactive and soft proactive brains),
each rendered as `warp-hand catch` renders a catch, the two pictures joined left and right."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np


def render_meta_pair(path: str, throw, folder, device: str = "cpu", seed: int = 0, fps: float = 30.0) -> list[bool]:
    """Writes the MP4 and returns [caught with the trained meta brain, caught with the heuristic one]. The
    shorter clip holds its last frame until the longer one ends."""
    import imageio.v3 as iio

    from .catch_video import render_catch
    from .catching import run_catches
    from .heuristics import MetaHeuristic
    from .policies import load_brains

    reactive, proactive, trained = load_brains(folder, "soft", "trained", "trained", seed)
    clips, caught = [], []
    with tempfile.TemporaryDirectory(prefix="warp-hand-meta-pair-") as tmp:
        for meta, brain in (("trained", trained), ("heuristic", MetaHeuristic())):
            run = run_catches([throw], reactive, proactive, brain, hand="soft", device=device, record=1, fps=fps,
                              seed=seed)
            r = run["results"][0]
            caught.append(bool(r["caught"]))
            clip = Path(tmp) / f"{meta}.mp4"
            render_catch(str(clip), run["frames"], 0, run["env"].sim, fps, "skin",
                         f"{meta} meta brain, {r['shape']}: {'caught' if r['caught'] else 'not caught'}")
            clips.append(iio.imread(clip))
    n = max(len(c) for c in clips)
    clips = [np.concatenate([c, np.repeat(c[-1:], n - len(c), axis=0)]) for c in clips]
    iio.imwrite(path, np.concatenate(clips, axis=2), fps=fps)
    return caught
