"""Batched learning environments of Chapter 5 on the Warp simulator (rsl-rl VecEnv contract)."""
