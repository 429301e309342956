"""The defaults of the scripted aim correction (warp_hand.envs.aim_assist) that `warp-hand catch` and `warp-hand
handover` run on top of the reactive brain (--aim-gain, --aim-deadband), in a module of their own so that the command
lines can show them without importing torch. Session 49 (CPU, 512 throws a seed against the brains alone): gain 0.3
with a 5 cm deadband held more on 16 of 17 seeds (+1.4 points), gain 0.1 with none on 12 of 17 (+0.9), gain 0.3 with
none fewer on seed 5 (TRAINING.md session 49); not yet measured on the GPU's seeds."""

DEFAULT_AIM_GAIN = 0.3
DEFAULT_AIM_DEADBAND = 0.05
