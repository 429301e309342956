"""Argument parsing of `warp-hand train`."""
from __future__ import annotations

from warp_hand.asset_files import HAND_KINDS
from warp_hand.module_doc import module_doc

from .config import LEARNERS


def add_parser(sub) -> None:
    t = sub.add_parser("train", help="train a brain with PPO (writes TensorBoard logs, checkpoints, policy.pt)",
                       description=module_doc("warp_hand.train.run"))
    t.add_argument("learner", choices=LEARNERS)
    t.add_argument("--out", default=None, help="output folder (default runs/<learner>)")
    t.add_argument("--device", default="cpu", help="cpu or cuda, default cpu")
    t.add_argument("--num-envs", type=int, default=64)
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--max-iterations", type=int, default=100,
                   help="iterations to train in this call (with --resume: this many more than the checkpoint's)")
    t.add_argument("--resume", default=None, metavar="CHECKPOINT",
                   help="continue from a checkpoint (e.g. OUT/latest.pt)")
    t.add_argument("--init", default=None, metavar="CHECKPOINT",
                   help="start a new run from another run's networks (e.g. a skeleton-hand run for the soft hand, "
                        "or a run on other throws); iteration and curriculum start afresh, the optimizer's state "
                        "comes along where the checkpoint has it (same hand and actions)")
    t.add_argument("--fresh-optimizer", action="store_true",
                   help="with --init: start the optimizer afresh even where the checkpoint has its state")
    t.add_argument("--config", default=None, metavar="FILE", help="JSON file overriding PPO settings (train/config.py)")
    t.add_argument("--hand", default="soft", choices=HAND_KINDS)
    t.add_argument("--curriculum", default="100,200,300", help="iterations at which cube, capsule, prism join "
                                                                "(proactive), default 100,200,300")
    t.add_argument("--reactive-policy", default=None, help="policy.pt of the reactive brain (timing learner)")
    t.add_argument("--proactive-policy", default=None,
                   help="policy.pt of the proactive brain (timing learner; the reactive learner in the \"pipeline\" "
                        "arena: default the shipped one)")
    t.add_argument("--timing-policy", default=None,
                   help="policy.pt of the timing brain (the reactive learner in the \"pipeline\" arena; default the "
                        "shipped one)")
    t.add_argument("--max-minutes", type=float, default=None,
                   help="stop after this much wall time (then save and export as at --max-iterations)")
    t.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(a, error) -> int:
    from .policy_file import CheckpointError
    from .run import train

    if a.num_envs < 1 or a.max_iterations < 1:
        error("--num-envs and --max-iterations must be at least 1")
    if a.fresh_optimizer and not a.init:
        error("--fresh-optimizer goes with --init")
    if a.max_minutes is not None and a.max_minutes <= 0:
        error("--max-minutes must be positive")
    try:
        starts = tuple(int(x) for x in a.curriculum.split(","))
    except ValueError:
        error(f"--curriculum must be three comma-separated iterations, not {a.curriculum!r}")
    if len(starts) != 3 or list(starts) != sorted(starts) or min(starts) < 0:
        error(f"--curriculum must be three increasing iterations, not {a.curriculum!r}")
    try:
        summary = train(a.learner, a.out or f"runs/{a.learner}", a.device, a.num_envs, a.seed, a.max_iterations,
                        a.resume, a.config, a.hand, {"reactive": a.reactive_policy, "proactive": a.proactive_policy,
                                                         "timing": a.timing_policy},
                        starts, progress=not a.no_progress, max_minutes=a.max_minutes, init=a.init,
                        fresh_optimizer=a.fresh_optimizer)
    except (CheckpointError, ValueError) as exc:
        error(str(exc))
    if summary.get("rank", 0) != 0:  # torchrun: rank 0 reports
        return 0
    done = summary["iterations"] - summary["start_iteration"]  # a resumed run counts on from its checkpoint
    first = summary["start_iteration"]
    upto = f" (iterations {first} to {summary['iterations']})" if first else ""
    print(f"trained {summary['learner']} for {done} iterations{upto} ({summary['env_steps']:,} env-steps "
          f"in {summary['wall_s']:.1f} s); wrote {a.out or 'runs/' + a.learner}/policy.pt")
    return 0
