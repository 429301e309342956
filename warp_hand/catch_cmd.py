"""`warp-hand catch`: one throw (or --throws N in parallel) through the whole system, written as a video,
a glTF animation, the frames as .npz and summary.json (batch mode: catches.csv and videos of the first few).

Everything is written into a temporary folder beside --out and moved into --out only when all of it is
done (warp_hand.output_dir), so a failed run leaves nothing half-written.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from .aim_gain import add_aim_arguments, aim_arguments_error
from .asset_files import HAND_KINDS
from .evaluation import SHAPES
from .output_dir import check_out_dir, staged_output


class CatchError(ValueError):
    pass


def add_parser(sub) -> None:
    c = sub.add_parser("catch", help="catch a thrown object with the trained brains; writes video, .glb, .npz, "
                                     "summary.json", description=__doc__)
    c.add_argument("--out", default="catch-out", help="output folder (default ./catch-out)")
    c.add_argument("--shape", default=None, choices=SHAPES, help="object (default: drawn by --seed)")
    c.add_argument("--throw-from", type=float, nargs=3, default=None, metavar=("X", "Y", "Z"),
                   help="start of the throw [m], world (+y up, the character faces +z; default: drawn, 2-3 m away)")
    c.add_argument("--speed", type=float, default=2.0, help="horizontal speed of the throw [m/s], default 2")
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("--hand", default="soft", choices=HAND_KINDS)
    c.add_argument("--policies", default=None, metavar="DIR", help="policy folder (default: the shipped ones)")
    c.add_argument("--meta", default="auto", choices=["auto", "trained", "heuristic"],
                   help="timing brain: trained (timing.pt), heuristic (the thesis's 24 cm rule), or auto (default): "
                        "trained where timing.pt exists, else heuristic, with a note")
    c.add_argument("--proactive", default="trained", choices=["trained", "heuristic"], help="finger brain")
    c.add_argument("--device", default="cpu", help="cpu or cuda, default cpu")
    c.add_argument("--fps", type=float, default=60.0, help="frames per second sampled from the 1 kHz simulation")
    c.add_argument("--view", default="skin", choices=["skin", "bones"], help="what the video shows of the hand")
    c.add_argument("--gif", action="store_true", help="GIF instead of MP4")
    c.add_argument("--no-video", action="store_true")
    c.add_argument("--throws", type=int, default=1, help="throws run as parallel envs (batch mode when > 1)")
    c.add_argument("--videos", type=int, default=3, help="batch mode: videos of the first this many throws")
    c.add_argument("--tries", type=int, default=1,
                   help="play each throw this many times side by side and keep the first that holds: try 1 is the "
                        "brains themselves, the others add a constant offset to the arm's and the fingers' actions "
                        "(a search over the brains' motion, not their own catch rate; default 1)")
    c.add_argument("--try-std", type=float, nargs=2, default=(0.2, 0.2), metavar=("ARM", "FINGERS"),
                   help="the spread of those offsets on the reactive and the proactive actions (default 0.2 0.2)")
    add_aim_arguments(c)
    c.add_argument("--no-progress", action="store_true")


def check_args(a) -> None:
    if not 1.0 <= a.fps <= 1000.0:
        raise CatchError(f"--fps must be within 1 to 1000, not {a.fps}")
    if a.throws < 1:
        raise CatchError(f"--throws must be at least 1, not {a.throws}")
    if a.videos < 0:
        raise CatchError(f"--videos must be at least 0, not {a.videos}")
    if not 1 <= a.tries <= 64:
        raise CatchError(f"--tries must be within 1 to 64, not {a.tries}")
    if why := aim_arguments_error(a):
        raise CatchError(why)
    if min(a.try_std) < 0 or max(a.try_std) > 1:
        raise CatchError(f"--try-std must be within 0 to 1, not {' '.join(map(str, a.try_std))}")
    why = check_out_dir(a.out)
    if why:
        raise CatchError(why)


def _sensor_summary(frames: dict, env: int, groups: np.ndarray) -> dict:
    touch = frames["touch"][:, env]
    return {"t_s": [round(float(t), 4) for t in frames["t"]],
            "inside": touch[:, groups != 2].sum(1).tolist(), "thumb_inside": touch[:, groups == 1].sum(1).tolist(),
            "outside": touch[:, groups == 2].sum(1).tolist()}


def run_catch_cmd(a) -> int:
    from .catching import make_throws, run_catches, run_tries  # torch: imported when a catch runs, not for --help
    from .policies import load_brains

    throws = make_throws(a.throws, a.seed, a.shape, a.throw_from, a.speed)
    auto = a.meta == "auto"
    if auto:
        from .policies import has_policy

        a.meta = "trained" if has_policy(a.policies, "timing") else "heuristic"
    brains = load_brains(a.policies, a.hand, a.proactive, a.meta, a.seed)
    if auto and a.meta == "heuristic":
        print("catch: no timing brain (timing.pt) in the policies, so the heuristic meta brain starts the proactive "
              f"brain at {brains[2].start_distance * 100:.0f} cm (--meta heuristic); see TRAINING.md")
    batch = a.throws > 1
    videos = 0 if a.no_video else (min(a.videos, a.throws) if batch else 1)
    record = max(videos, 1)
    bar = None
    if not a.no_progress:
        from tqdm import tqdm

        bar = tqdm(total=3.0, desc="simulate", unit="sim s", bar_format="{l_bar}{bar}| {n:.2f}/{total:.1f} sim s "
                                                                          "[{elapsed}<{remaining}]")

    def progress(t):
        if bar is not None:
            bar.n = t
            bar.refresh()

    kw = dict(hand=a.hand, device=a.device, record=record, fps=a.fps, seed=a.seed, progress=progress,
              aim_gain=a.aim_gain, aim_deadband=a.aim_deadband)
    if a.tries > 1:
        run = run_tries(throws, *brains, tries=a.tries, std=tuple(a.try_std), **kw)
    else:
        run = run_catches(throws, *brains, **kw)
    if bar is not None:
        bar.close()
    out = Path(a.out)
    with staged_output(a.out) as tmp:
        written = _write_outputs(tmp, a, run, throws, videos, batch)
    res = run["results"]
    contact = res[0]["first_contact_s"]
    caught = sum(r["caught"] for r in res)
    tried = ""
    if a.tries > 1:
        if batch:
            first = sum(r["caught"] and r["try"] == 0 for r in res)
            tried = f" in {a.tries} tries each (the brains alone: {first})"
        elif res[0]["caught"]:
            tried = f" on try {res[0]['try'] + 1} of {a.tries} ({res[0]['tries_held']} of the {a.tries} held)"
        else:
            tried = f" in {a.tries} tries"
    if batch:
        print(f"caught {caught} of {len(res)} throws ({100.0 * caught / len(res):.1f}%){tried}; "
              f"real-time factor {run['real_time_factor']:.2f} for {len(res) * a.tries} envs; wrote "
              f"{', '.join(written)} to {out}/")
    else:
        r = res[0]
        print(f"{r['shape']} thrown from {r['start_m']} at {r['horizontal_speed_m_s']} m/s: "
              f"{'caught' if r['caught'] else 'not caught'}{tried}; first contact "
              f"{'never' if contact is None else f'at {contact:.3f} s'}, "
              f"held {r['held_s']:.3f} s; simulated {run['sim_s']:.2f} s at {run['real_time_factor']:.2f}x real "
              f"time; wrote {', '.join(written)} to {out}/")
    return 0


def _write_outputs(tmp: Path, a, run: dict, throws, videos: int, batch: bool) -> list[str]:
    from .gltf_export import write_glb
    from .viewer import object_mesh

    frames, env = run["frames"], run["env"]
    spec, groups = env.model.spec, env.model.sensors.group
    written = []
    meta = {"hand": a.hand, "meta": a.meta, "proactive": a.proactive, "policies": a.policies or "shipped",
            "seed": a.seed, "device": a.device, "fps": a.fps, "sim_s": run["sim_s"], "wall_s": run["wall_s"],
            "real_time_factor": run["real_time_factor"], "num_envs": len(throws) * a.tries, "tries": a.tries,
            "try_std": list(a.try_std) if a.tries > 1 else None, "aim_gain": a.aim_gain,
            "aim_deadband_m": a.aim_deadband}
    rec = frames["q"].shape[1]  # recorded envs
    np.savez_compressed(tmp / "frames.npz", joint_names=np.array(spec.link_names), **frames)
    written.append("frames.npz")
    if batch:
        keys = list(run["results"][0])
        with open(tmp / "catches.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            for r in run["results"]:
                w.writerow({k: json.dumps(v) if isinstance(v, list) else v for k, v in r.items()})
        written.append("catches.csv")
        summary = {**meta, "caught": int(sum(r["caught"] for r in run["results"])), "throws": len(throws),
                   "per_shape": {s: _rate([r for r in run["results"] if r["shape"] == s]) for s in SHAPES}}
    else:
        summary = {**meta, **run["results"][0], "active_sensors": _sensor_summary(frames, 0, groups)}
    with open(tmp / "summary.json", "w") as f:
        json.dump(summary, f, indent=1)
    written.append("summary.json")
    shape = env.model.objects.shapes[throws[0].shape]
    info = write_glb(tmp / "catch.glb", frames, 0, spec, object_mesh(shape))
    written.append("catch.glb")
    if videos:
        from .catch_video import render_catch

        bar = None
        if not a.no_progress:
            from tqdm import tqdm

            bar = tqdm(total=videos * info["frames"], desc="render", unit="frame")
        for i in range(min(videos, rec)):
            name = (f"catch_{i:03d}" if batch else "catch") + (".gif" if a.gif else ".mp4")
            r = run["results"][i]
            title = f"{r['shape']}, {'caught' if r['caught'] else 'not caught'} ({a.hand} hand)"
            render_catch(str(tmp / name), frames, i, env.sim, a.fps, a.view, title,
                         progress=(lambda k: bar.update(k)) if bar is not None else None)
            written.append(name)
        if bar is not None:
            bar.close()
    return written


def _rate(rows: list[dict]) -> dict:
    if not rows:
        return {"throws": 0}
    return {"throws": len(rows), "caught": sum(r["caught"] for r in rows),
            "success": sum(r["caught"] for r in rows) / len(rows)}


def main_catch(a, error) -> int:
    from .catching import ThrowError
    from .policies import PolicyError

    try:
        check_args(a)
        return run_catch_cmd(a)
    except (CatchError, ThrowError, PolicyError) as exc:
        error(str(exc))
    return 2
