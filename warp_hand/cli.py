"""The `warp-hand` command: one entry point with subcommands."""
from __future__ import annotations

import argparse
import sys

from .asset_files import HAND_KINDS


def _device_ok(name: str) -> str | None:
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING  # no banner or module-load lines
    wp.init()
    try:
        wp.get_device(name)
    except (RuntimeError, ValueError):
        return f"unknown or unavailable device {name!r}; available: {', '.join(d.alias for d in wp.get_devices())}"
    return None


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    p = argparse.ArgumentParser(prog="warp-hand", description="Physics-based hand animation that learns to catch.")
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("throw", help="simulate one throw at the open palm and print what happened (writes nothing)")
    t.add_argument("--shape", default="sphere", choices=["sphere", "cube", "capsule", "prism"])
    t.add_argument("--speed", type=float, default=2.0, help="throw speed [m/s], default 2")
    t.add_argument("--duration", type=float, default=1.0, help="simulated seconds, default 1")
    t.add_argument("--device", default="cpu", help="cpu or cuda, default cpu")
    t.add_argument("--hand", default="soft", choices=HAND_KINDS, help="default soft (the thesis's model)")
    from .catch_cmd import add_parser as add_catch

    add_catch(sub)
    from .eval_cmd import add_parser as add_eval

    add_eval(sub)
    from .inspect_cmd import add_parser as add_inspect

    add_inspect(sub)
    from warp_hand.train.cli import add_parser as add_train

    add_train(sub)
    sub.add_parser("bench", help="benchmark the simulator (see `warp-hand bench --help`)", add_help=False)
    sub.add_parser("longrun", help="random actions for many episodes in each environment: faults and energy (see "
                                   "`warp-hand longrun --help`)", add_help=False)
    sub.add_parser("handover", help="what the proactive brain gets in the whole pipeline (see `warp-hand handover "
                                    "--help`)", add_help=False)
    if argv and argv[0] == "bench":
        from warp_hand.kernels.bench import main as bench_main

        return bench_main(argv[1:])
    if argv and argv[0] == "longrun":
        from .longrun import main as longrun_main

        return longrun_main(argv[1:])
    if argv and argv[0] == "handover":
        from .handover import main as handover_main

        return handover_main(argv[1:])
    a = p.parse_args(argv)
    # checks of the arguments alone come before the device check (which initialises Warp)
    if a.command == "throw":
        if not 0.0 < a.speed <= 20.0:
            p.error(f"--speed must be in (0, 20] m/s, not {a.speed}")
        if not 0.0 < a.duration <= 60.0:
            p.error(f"--duration must be in (0, 60] s, not {a.duration}")
    if a.command == "inspect":
        from .inspect_cmd import InspectError, check_args

        try:
            check_args(a)
        except InspectError as exc:
            p.error(str(exc))
    err = _device_ok(a.device)  # every command but bench (handled above) takes --device
    if err:
        p.error(err)
    if a.command == "throw":
        from .throw_demo import main_throw

        return main_throw(a)
    if a.command == "catch":
        from .catch_cmd import main_catch

        return main_catch(a, p.error)
    if a.command == "eval":
        from .eval_cmd import main_eval

        return main_eval(a, p.error)
    if a.command == "train":
        from warp_hand.train.cli import run as run_train

        return run_train(a, p.error)
    if a.command == "inspect":
        from .inspect_cmd import run_inspect

        return run_inspect(a)
    return 2


if __name__ == "__main__":
    sys.exit(main())
