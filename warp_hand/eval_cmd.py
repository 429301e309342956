"""`warp-hand eval`: the thesis's experiments (Sections 6.3 to 6.7) on fixed seeds, the same throws for every
configuration; writes REPORT.md, results.csv, results.json and PNG plots into --out.

A configuration whose policy file is missing is skipped and the report says which file it needs.
Policy files are looked up in --policies first, then among the shipped ones (assets/policies/):
proactive_skeleton.pt, proactive_soft.pt, timing.pt, reactive.pt; for 6.5 proactive_soft_thesis.pt (a soft-hand
brain trained on the skeleton brain's throws, so that both hands are compared on the same throws, each with a
brain trained for it); for 6.7 reactive_flat_hit.pt, reactive_forward05.pt and reactive_constdisp.pt (each with
the .json that training wrote, whose "env" settings are used).
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

from .evaluation import METRICS, SHAPES
from .output_dir import check_out_dir, staged_output, write_text_atomic

THESIS = {
    "6.3": "Trained proactive brain against the heuristic (random) one on the skeleton hand: the trained brain "
           "catches more naturally; the heuristic one moves the fingers erratically.",
    "6.4": "The same on the soft hand: the trained brain grasps the object; the heuristic brain's motion is "
           "unnatural.",
    "6.5": "Soft hand against skeleton hand, each with its own trained brain: the soft hand holds objects more "
           "stably and looks more natural (user study).",
    "6.6": "Trained meta brain against the heuristic (reactive at once, proactive at 24 cm): the heuristic "
           "catches most of the time; the trained meta brain sometimes starts the proactive brain too early.",
    "6.7": "Reactive rewards: with palm-forward weight 0.5 the palm reaches the route but meets the object at "
           "nearly a right angle, 0.65 aligns it; a displacement penalty independent of the distance makes the "
           "arm move late and meet the object at a right angle.",
}


def add_parser(sub) -> None:
    e = sub.add_parser("eval", help="the thesis's experiments 6.3-6.7: REPORT.md, CSV, JSON, plots",
                       description=__doc__)
    e.add_argument("--throws", type=int, default=32, help="episodes per configuration (>= 256 on a GPU)")
    e.add_argument("--num-envs", type=int, default=None, help="parallel envs (default: --throws)")
    e.add_argument("--device", default="cpu")
    e.add_argument("--out", default="eval-out")
    e.add_argument("--json", default=None, metavar="FILE", help="also write the results JSON here")
    e.add_argument("--policies", default=None, metavar="DIR")
    e.add_argument("--seed", type=int, default=1)
    e.add_argument("--only", default=None, help="comma-separated sections to run, e.g. 6.3,6.7")
    e.add_argument("--videos", type=int, default=2,
                   help="side-by-side MP4s per section of two proactive brains on the same throw (6.3-6.5), "
                        "one shape each; default 2, 0 for none")


def _find(folders: list[Path], name: str) -> Path | None:
    return next((f / f"{name}.pt" for f in folders if (f / f"{name}.pt").is_file()), None)


def _folder_with(folders: list[Path], names) -> Path | None:
    """The first folder that holds every one of the named policy files (NAME.pt)."""
    return next((f for f in folders if all((f / f"{x}.pt").is_file() for x in names)), None)


def _configs():
    """(section, name, kind, needs, settings) for every configuration."""
    c = []
    for sec, hand in (("6.3", "skeleton"), ("6.4", "soft")):
        c.append((sec, f"{hand} hand, trained proactive", "proactive", [f"proactive_{hand}"], {"hand": hand}))
        c.append((sec, f"{hand} hand, heuristic proactive", "proactive", [], {"hand": hand, "heuristic": True}))
    both = ["proactive_skeleton", "proactive_soft_thesis"]  # 6.5: both hands on the skeleton brain's throws
    c.append(("6.5", "skeleton hand, its trained brain", "proactive", both, {"hand": "skeleton"}))
    c.append(("6.5", "soft hand, its trained brain", "proactive", both,
              {"hand": "soft", "file": "proactive_soft_thesis"}))
    c.append(("6.6", "trained meta", "pipeline", ["reactive", "proactive_soft", "timing"], {"meta": "trained"}))
    c.append(("6.6", "heuristic meta", "pipeline", ["reactive", "proactive_soft"], {"meta": "heuristic"}))
    for name, file in (("forward 0.65, distance-scaled displacement, flat hit reward 10", "reactive_flat_hit"),
                       ("forward 0.5", "reactive_forward05"), ("constant displacement penalty", "reactive_constdisp"),
                       ("shipped: forward 0.65, distance-scaled, hit 5 + 25 r_forward", "reactive")):
        c.append(("6.7", name, "reactive", [file], {"file": file}))
    return c


def run_eval(a) -> int:
    from .policies import shipped_dir

    folders = [Path(a.policies)] if a.policies else []
    folders.append(shipped_dir())
    n = a.num_envs or a.throws
    only = set(a.only.split(",")) if a.only else None
    results, skipped = {}, {}
    for sec, name, kind, needs, opt in _configs():
        if only and sec not in only:
            continue
        key = f"{sec} {name}"
        missing = [f"{f}.pt" for f in needs if _find(folders, f) is None]
        if missing:
            skipped[key] = f"needs {', '.join(missing)} (looked in {', '.join(str(f) for f in folders)})"
            print(f"eval: skip {key}: {skipped[key]}")
            continue
        print(f"eval: {key} ({a.throws} throws)")
        # the policies of one configuration come from one folder: the first that holds all of them
        folder = _folder_with(folders, needs) or folders[-1]
        if kind == "proactive":  # both brains of a section on the (skeleton, for 6.5) trained brain's throws
            trained = _find(folders, "proactive_skeleton" if sec == "6.5" else f"proactive_{opt['hand']}")
            opt = {**opt, "env": _train_env(trained.parent, trained.stem) if trained else {}}
            if not opt.get("heuristic"):  # the brain itself from wherever it is found first
                folder = _find(folders, opt.get("file", f"proactive_{opt['hand']}")).parent
        results[key] = _run_one(kind, opt, folder, a, n)
    import tempfile

    with tempfile.TemporaryDirectory(prefix="warp-hand-eval-videos-") as video_dir:
        videos = _videos(a, folders, only, Path(video_dir)) if a.videos else {}
        _write(a, results, skipped, videos, Path(video_dir))
    return 0


VIDEO_PAIRS = (  # (section, (brain, hand) left, (brain, hand) right); brain None is the random heuristic
    ("6.3", ("proactive_skeleton", "skeleton"), (None, "skeleton")),
    ("6.4", ("proactive_soft", "soft"), (None, "soft")),
    ("6.5", ("proactive_skeleton", "skeleton"), ("proactive_soft_thesis", "soft")),
)


def _videos(a, folders: list[Path], only, video_dir: Path) -> dict[str, list[str]]:
    """Side-by-side MP4s, rendered into video_dir (_write moves them with the rest): {section: [file]}."""
    from .envs.proactive import ProactiveConfig, ProactiveEnv
    from .envs.settings import env_config
    from .heuristics import RandomProactive
    from .side_by_side import record_episode, render_side_by_side

    made: dict[str, list[str]] = {}
    for sec, left, right in VIDEO_PAIRS:
        if only and sec not in only:
            continue
        files = {b: _find(folders, b) for b, _ in (left, right) if b}
        if not all(files.values()):
            continue
        overrides = _train_env(files[left[0]].parent, left[0])  # the left brain's training throws, for both
        for k in range(a.videos):
            shape = (0, 3, 1, 2)[k % 4]
            envs, clips, titles = [], [], []
            for brain, hand in (left, right):
                env = ProactiveEnv(1, a.device, env_config(ProactiveConfig, overrides, hand=hand, seed=a.seed + k,
                                                           shapes=(shape,)))
                policy = RandomProactive(seed=a.seed + k) if brain is None else _policy(
                    files[brain].parent, brain, env.obs_dim, env.num_actions)
                envs.append(env)
                clips.append(record_episode(env, policy))
                titles.append(f"{hand} hand, {'trained' if brain else 'heuristic (random)'} brain")
            name = f"{sec}_{SHAPES[shape]}_{k}.mp4"
            render_side_by_side(str(video_dir / name), tuple(envs), tuple(clips), tuple(titles))
            print(f"eval: video {name}")
            made.setdefault(sec, []).append(name)
    folder = _folder_with(folders, ("reactive", "proactive_soft", "timing"))
    if folder is not None and (not only or "6.6" in only):  # Figures 6.14 and 6.15: a sphere, a capsule
        from .catching import make_throws
        from .pipeline_video import render_meta_pair

        for k in range(a.videos):
            shape = SHAPES[(0, 2)[k % 2]]
            name = f"6.6_{shape}_{k}.mp4"
            # a throw whose target lies 30 cm or more in front of the shoulders, as in the thesis's figures (the
            # camera looks from the front; a lob that passes over the shoulder takes the hand behind the torso)
            throws = make_throws(64, a.seed + k, shape=shape)
            throw = next((t for t in throws if t.target[2] >= 0.3), throws[0])
            render_meta_pair(str(video_dir / name), throw, folder, a.device, a.seed + k)
            print(f"eval: video {name}")
            made.setdefault("6.6", []).append(name)
    return made


def _train_env(folder: Path, name: str) -> dict:
    """The env overrides a policy was trained with (its <name>.json from `warp-hand train`), {} if none."""
    from .train.policy_file import trained_env

    return trained_env(str(folder / f"{name}.pt"))


def _describe_throws(overrides: dict) -> str:
    from .envs.proactive import ProactiveConfig
    from .envs.settings import env_config

    c = env_config(ProactiveConfig, overrides)
    if c.handover_bank:  # a brain trained on recorded hand-overs: its bank's throws (warp_hand.envs.handover_bank)
        return f"the pipeline's recorded hand-overs in {c.handover_bank}"
    return (f"{c.speed[0]:g}-{c.speed[1]:g} m/s from {c.distance[0]:g}-{c.distance[1]:g} m, "
            + (f"within {c.approach_deg:g} deg of the palm normal" if c.approach_deg else "on the palm normal"))


def _policy(folder: Path, name: str, obs_dim: int, actions: int):
    from .train.policy_file import load_policy

    return load_policy(str(folder / f"{name}.pt"), obs_dim, actions, name)


def _run_one(kind: str, opt: dict, folder: Path, a, n: int) -> dict:
    if kind == "proactive":
        from .envs.proactive import ProactiveConfig, ProactiveEnv
        from .envs.settings import env_config
        from .evaluation import proactive_metrics
        from .heuristics import RandomProactive

        overrides = opt["env"]  # the trained brain's training throws (its policy.json's env overrides)
        env = ProactiveEnv(n, a.device, env_config(ProactiveConfig, overrides, hand=opt["hand"], seed=a.seed))
        brain = (RandomProactive(seed=a.seed) if opt.get("heuristic")
                 else _policy(folder, opt.get("file", f"proactive_{opt['hand']}"), env.obs_dim, env.num_actions))
        out = proactive_metrics(env, brain, a.throws)
        out["all"]["throws"] = _describe_throws(overrides)
        return out
    if kind == "reactive":
        from .train.evaluate import evaluate

        r = evaluate("reactive", str(folder / f"{opt['file']}.pt"), n, a.throws, a.device, seed=a.seed,
                     env_overrides=_train_env(folder, opt["file"]) or None)
        out = {s: {"episodes": v["episodes"], "success": v["success"]} for s, v in r["per_shape"].items()}
        out["all"] = {"episodes": r["episodes"], "success": r["success"],
                      "hit_angle_off_head_on_deg": r["hit_angle_off_head_on_deg"]["mean"],
                      "arm_jitter_per_s": r["arm_jitter_per_s"]}
        return out
    # the whole pipeline (6.6)
    from .catching import make_throws, run_catches
    from .evaluation import summarize
    from .policies import load_brains

    brains = load_brains(folder, "soft", "trained", opt["meta"], a.seed)
    run = run_catches(make_throws(a.throws, a.seed), *brains, hand="soft", device=a.device, record=1, seed=a.seed)
    rows = [{"shape": r["shape"], "success": float(r["caught"]), "held_s": r["held_s"],
             "first_contact_s": r["first_contact_s"] if r["first_contact_s"] is not None else float("nan"),
             "slip_mm": float("nan"), "jerk": float("nan"), "tremble_per_s": float("nan"),
             "penetration_mm": float("nan"), "arm_jitter_per_s": r["arm_jitter_per_s"]} for r in run["results"]]
    return summarize(rows)


def _write(a, results: dict, skipped: dict, videos: dict, video_dir: Path) -> None:
    import shutil

    out = Path(a.out)
    with staged_output(a.out) as tmp:
        if videos:
            (tmp / "videos").mkdir()
            for names in videos.values():
                for name in names:
                    shutil.move(str(video_dir / name), tmp / "videos" / name)
        doc = {"configs": results, "skipped": skipped, "throws": a.throws, "seed": a.seed, "device": a.device}
        (tmp / "results.json").write_text(json.dumps(doc, indent=1))
        with open(tmp / "results.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["config", "shape", "episodes", *METRICS, "hit_angle_off_head_on_deg"])
            for name, per in results.items():
                for shape, v in per.items():
                    w.writerow([name, shape, v.get("episodes"), *[v.get(m) for m in METRICS],
                                v.get("hit_angle_off_head_on_deg")])
        plots = _plots(tmp, results)
        (tmp / "REPORT.md").write_text(_report(a, results, skipped, plots, videos))
    if a.json:
        write_text_atomic(a.json, json.dumps({"configs": results, "skipped": skipped}, indent=1))
    print(f"eval: wrote {out}/REPORT.md, results.csv, results.json")


def _plots(folder: Path, results: dict) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [k for k in results if any(s in results[k] for s in SHAPES)]
    if not names:
        return []
    fig, ax = plt.subplots(figsize=(10, 4.5))
    width = 0.8 / len(names)
    for i, name in enumerate(names):
        vals = [results[name].get(s, {}).get("success") or 0.0 for s in SHAPES]
        ax.bar([k + i * width for k in range(4)], vals, width, label=name)
    ax.set_xticks([k + 0.4 - width / 2 for k in range(4)], SHAPES)
    ax.set_ylabel("success")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=7)
    ax.set_title("success per shape (held at the end; palm hit for 6.7)")
    fig.tight_layout()
    fig.savefig(folder / "success.png", dpi=110)
    plt.close(fig)
    return ["success.png"]


def _fmt(v, digits=3):
    return "-" if v is None else (f"{v:.{digits}f}" if isinstance(v, float) else str(v))


def _report(a, results: dict, skipped: dict, plots: list[str], videos: dict) -> str:
    lines = ["# warp-hand eval", "",
             f"{a.throws} throws per configuration, seed {a.seed}, device {a.device}; the same throws for every "
             "configuration of a section. Metrics: see `warp_hand/evaluation.py`.", ""]
    for sec in ("6.3", "6.4", "6.5", "6.6", "6.7"):
        lines += [f"## {sec}", "", f"Thesis: {THESIS[sec]}", ""]
        rows = {k: v for k, v in results.items() if k.startswith(sec)}
        for k, why in skipped.items():
            if k.startswith(sec):
                lines.append(f"- skipped {k[len(sec) + 1:]}: {why}")
        if rows:
            cols = ["success", "held_s", "first_contact_s", "slip_mm", "jerk", "tremble_per_s", "penetration_mm"]
            if sec == "6.6":  # the finger metrics are measured in the proactive environment only
                cols = ["success", "held_s", "first_contact_s", "arm_jitter_per_s"]
            if sec == "6.7":
                cols = ["success", "hit_angle_off_head_on_deg", "arm_jitter_per_s"]
            lines += ["", "| configuration | shape | episodes | " + " | ".join(cols) + " |",
                      "|---|---|---:|" + "---:|" * len(cols)]
            for k, per in rows.items():
                for shape, v in per.items():
                    lines.append(f"| {k[len(sec) + 1:]} | {shape} | {v.get('episodes')} | "
                                 + " | ".join(_fmt(v.get(c)) for c in cols) + " |")
            throws = sorted({per["all"]["throws"] for per in rows.values() if "throws" in per.get("all", {})})
            if throws:
                whose = "the skeleton brain's" if sec == "6.5" else "the trained brain's"
                lines += ["", f"Throws ({whose} training distribution, for both brains): " + "; ".join(throws) + "."]
        if videos.get(sec):
            lines += ["", "Side by side on the same throw (left, right as titled in the video):", ""]
            lines += [f"- [videos/{v}](videos/{v})" for v in videos[sec]]
        lines.append("")
    lines += ["Videos: side by side in `videos/` (`--videos K` per section): 6.3-6.5 two proactive brains on the "
              "same throw, 6.6 the whole pipeline with the trained (left) and the heuristic (right) meta brain."]
    if plots:
        lines += ["", *[f"![{p}]({p})" for p in plots]]
    return "\n".join(lines) + "\n"


def main_eval(a, error) -> int:
    if a.throws < 1:
        error(f"--throws must be at least 1, not {a.throws}")
    if a.num_envs is not None and a.num_envs < 1:
        error(f"--num-envs must be at least 1, not {a.num_envs}")
    if a.videos < 0:
        error(f"--videos must be 0 or more, not {a.videos}")
    if a.only:
        bad = set(a.only.split(",")) - {"6.3", "6.4", "6.5", "6.6", "6.7"}
        if bad:
            error(f"--only: unknown section(s) {', '.join(sorted(bad))}; choose among 6.3, 6.4, 6.5, 6.6, 6.7")
    why = check_out_dir(a.out)
    if why:
        error(why)
    return run_eval(a)
