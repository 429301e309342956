"""The episode rates logged to TensorBoard are shares of finished episodes (envs/common.py)."""
import torch

from warp_hand.envs.common import EPISODE_WINDOW, step_extras


def test_episode_rate_counts_only_finished_episodes_and_ignores_steps_where_none_ended():
    terms, names, tallies = torch.zeros(4, 1), ("x",), {}
    no = torch.zeros(4, dtype=torch.bool)
    flag = torch.tensor([True, True, False, True])  # env 3's flag is up, but its episode goes on
    done = torch.tensor([True, True, True, False])
    rates = []
    for step in range(6):
        d = done if step % 3 == 0 else no  # episodes end only every third step
        rates.append(float(step_extras(terms, names, d, no, {"hit": flag}, tallies)["log"]["/episode/hit"]))
    # 2 of every 3 finished episodes had the flag, on every step, including those where none ended
    assert all(abs(r - 2 / 3) < 1e-6 for r in rates), rates


def test_episode_rate_forgets_old_episodes():
    terms, names, tallies = torch.zeros(100, 1), ("x",), {}
    done, no = torch.ones(100, dtype=torch.bool), torch.zeros(100, dtype=torch.bool)
    for _ in range(5 * EPISODE_WINDOW // 100):  # 5 windows of failures, then 5 of successes
        step_extras(terms, names, done, no, {"hit": no}, tallies)
    for _ in range(5 * EPISODE_WINDOW // 100):
        rate = float(step_extras(terms, names, done, no, {"hit": done}, tallies)["log"]["/episode/hit"])
    assert 0.98 < rate < 1.0
