"""The default gain of the scripted aim correction (warp_hand.envs.aim_assist) that `warp-hand catch --aim-gain` and
`warp-hand handover --aim-gain` run on top of the reactive brain, in a module of its own so that their command lines
can show it without importing torch. 0: off, the trained brains alone. Session 49 measured gains of 0.05 to 0.3 on
the CPU, 0.1 best (+0.9 points over 11 seeds, 9 up and 2 down; TRAINING.md session 49), not yet on the GPU's seeds,
so the default stays off until a GPU run confirms it."""

DEFAULT_AIM_GAIN = 0.0
