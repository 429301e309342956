"""The pipeline with a meta brain whose two actions come from different brains (session 48 check):
hybrid.py ARM_FROM PRO_FROM SEED, each FROM one of: shipped (assets/policies/timing), t48 (/tmp/pol_t48's), once
(ARM_FROM only: start the arm at once), h24 (PRO_FROM only: the 24 cm heuristic)."""
import json
import sys

import torch
import warp as wp

from warp_hand.catching import catching_config
from warp_hand.envs.timing import TimingEnv
from warp_hand.handover import measure, summarize
from warp_hand.heuristics import MetaHeuristic
from warp_hand.policies import load_brains

wp.config.log_level = wp.LOG_WARNING
arm_from, pro_from, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
reactive, proactive, shipped = load_brains(None, "soft", "trained", "trained", seed, None)
t48 = load_brains("/tmp/pol_t48", "soft", "trained", "trained", seed, None)[2]
src = {"shipped": shipped, "t48": t48, "h24": MetaHeuristic(0.24)}
def meta(obs):
    arm = torch.ones_like(obs[:, 1]) if arm_from == "once" else src[arm_from](obs)[:, 0]
    return torch.stack([arm, src[pro_from](obs)[:, 1]], dim=1)
env = TimingEnv(512, reactive, proactive, "cpu", catching_config(shipped, hand="soft", seed=seed))
out = summarize(measure(env, meta))
out.update(arm_from=arm_from, pro_from=pro_from, seed=seed)
print(json.dumps(out))
