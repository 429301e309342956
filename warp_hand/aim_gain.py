"""The defaults of the scripted aim correction (warp_hand.envs.aim_assist) that `warp-hand catch` and `warp-hand
handover` run on top of the reactive brain (--aim-gain, --aim-deadband), in a module of their own so that the command
lines can show them without importing torch. Session 49 (CPU, 512 throws a seed against the brains alone, 17 seeds):
with a 5 cm deadband gain 0.5 held more on all 17 (+1.7 points), 0.3 on 16 (+1.4), 1.0 on 15 (+1.8); gain 0.1 with
none on 12 (+0.9), 0.3 with none fewer on seed 5 (TRAINING.md session 49); not yet measured on the GPU's seeds."""

DEFAULT_AIM_GAIN = 0.5
DEFAULT_AIM_DEADBAND = 0.05
