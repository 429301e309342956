"""Training entry points of warp-hand, installed as ``warp_hand.train`` (a package-dir mapping in
pyproject.toml, so no top-level ``train`` module is installed): PPO from rsl-rl on the three
environments, the proactive shape curriculum, atomic checkpoints with resume. Run with
``warp-hand train reactive|proactive|timing`` or ``python -m warp_hand.train ...``."""
