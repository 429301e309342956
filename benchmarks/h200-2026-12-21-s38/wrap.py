"""Session 38's variants around a tool: wrap.py VARIANT SCRIPT ARGS (VARIANT: rsl, base, fused, tf32, both)."""
import os
import runpy
import sys

import torch

sys.path.insert(0, os.getcwd())
variant, script = sys.argv[1], sys.argv[2]
if variant in ("fused", "both"):
    class FusedAdam(torch.optim.Adam):
        def __init__(self, params, **kw):
            kw.setdefault("fused", True)
            super().__init__(params, **kw)
    torch.optim.Adam = FusedAdam
if variant == "rsl":  # rsl-rl's own sampler (torch.normal), as before commit 2d9b525
    from rsl_rl.modules.distribution import GaussianDistribution
    from warp_hand.train.noise import CorrelatedGaussianDistribution
    CorrelatedGaussianDistribution.sample = GaussianDistribution.sample
if variant in ("tf32", "both"):
    torch.backends.cuda.matmul.allow_tf32 = True
    torch.backends.cudnn.allow_tf32 = True
sys.argv = [script] + sys.argv[3:]
runpy.run_path(script, run_name="__main__")
