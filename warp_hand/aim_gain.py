"""The defaults of the scripted aim correction (warp_hand.envs.aim_assist) that `warp-hand catch` and `warp-hand
handover` run on top of the reactive brain (--aim-gain, --aim-deadband), in a module of their own so that the command
lines can show them without importing torch. Session 49 (CPU, 512 throws a seed against the brains alone, 17 seeds):
with a 5 cm deadband gain 0.5 held more on all 17 (+1.7 points), 0.3 on 16 (+1.4), 1.0 on 15 (+1.8); gain 0.1 with
none on 12 (+0.9), 0.3 with none fewer on seed 5 (TRAINING.md session 49). Session 50 (GPU, 2,048 throws a seed):
+1.9 points over the brains alone on seeds 15-17; with the aim point moved to (+1, +1) cm (envs.aim_assist.AIM_POINT)
deadbands of 3 and 7 cm held 3.7-4.0 and 2.1-2.3 points fewer than 5 cm, gains 0.3 and 0.7 about as much as 0.5 (seeds
28-33), 1.0 0.7-0.9 points fewer (seeds 15-21)."""

DEFAULT_AIM_GAIN = 0.5
DEFAULT_AIM_DEADBAND = 0.05
AIM_GAIN_RANGE = (0.0, 1.0)
AIM_DEADBAND_RANGE = (0.0, 0.3)
"""The allowed gains and deadbands [m] (TimingConfig's and PipelineArmConfig's LIMITS, the command lines' checks)."""


def add_aim_arguments(p) -> None:
    """--aim-gain and --aim-deadband on an argparse parser (`warp-hand catch`, `warp-hand handover`)."""
    p.add_argument("--aim-gain", type=float, default=DEFAULT_AIM_GAIN, metavar="G",
                   help="the scripted aim correction on top of the reactive brain (TimingConfig.aim_gain): the share "
                        "of the palm's aim error it removes a tick until the object touches the palm (default "
                        f"{DEFAULT_AIM_GAIN:g}; 0: off, the trained brains alone, as every figure before session 49; "
                        "TRAINING.md sessions 49-50)")
    p.add_argument("--aim-deadband", type=float, default=DEFAULT_AIM_DEADBAND, metavar="M",
                   help=f"the correction acts on the aim error beyond this [m] only (default {DEFAULT_AIM_DEADBAND:g})")


def aim_arguments_error(a) -> str | None:
    """What is wrong with the parsed --aim-gain / --aim-deadband of `a`, or None."""
    if not AIM_GAIN_RANGE[0] <= a.aim_gain <= AIM_GAIN_RANGE[1]:
        return f"--aim-gain must be within {AIM_GAIN_RANGE[0]:g} to {AIM_GAIN_RANGE[1]:g}, not {a.aim_gain}"
    if not AIM_DEADBAND_RANGE[0] <= a.aim_deadband <= AIM_DEADBAND_RANGE[1]:
        return (f"--aim-deadband must be within {AIM_DEADBAND_RANGE[0]:g} to {AIM_DEADBAND_RANGE[1]:g} m, "
                f"not {a.aim_deadband}")
    return None
