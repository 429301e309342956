"""Training entry points of warp-hand, installed as ``warp_hand.train``.

The PPO learners (reactive, proactive, timing) arrive with issue 5; this package is mapped into
the ``warp_hand`` namespace by pyproject.toml so that no top-level ``train`` module is installed.
"""
