"""A learned guess of whether a hand-over will be held: P(held | the state at the hand-over), fitted to the
recorded hand-overs of a bank (handover_bank: each entry's state and whether the pipeline held it) and used by the
reactive environment as a reward for the hand-overs it makes (ReactiveConfig.handover_model_bonus).

The features are those of the hand's frame (x toward the thumb, y along the fingers, z out of the palm), so that the
same numbers come from a bank entry and from the reactive environment's state:
the object's position and velocity relative to the palm centre, the palm's own velocity, world-up, the shape.

A file of format 2 also keeps its fitting data's support (session 24): the features of the entries it was fitted
to, standardized, and the distance from each to its K-th nearest other entry. Support.weight(x) is 1 for a state
no further from its K-th nearest fitting entry than SUPPORT_QUANTILE of the fitting entries are, and falls
linearly to 0 at twice that distance. Paid as P x weight (ReactiveConfig.handover_model_support), the guess
pays nothing for a state the bank never saw, where it extrapolates: a reactive brain that turned the hand into
such a pose was rated 0.64 by the guess and had 21.7% of its hand-overs held (TRAINING.md, sessions 23-24).

    python -m warp_hand.handover_model BANK[:BANK...] OUT.pt [--hidden 64] [--seed 0] [--holdout BANK]
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import torch

from warp_hand.envs.reactive import quat_matrix

NUM_FEATURES = 16
FORMAT = 2
READABLE = (1, 2)
"""Format 1 (session 22): the network alone, no support."""
SUPPORT_K = 10
SUPPORT_QUANTILE = 0.95


def features(rel_pos, rel_vel, palm_vel, R, shape) -> torch.Tensor:
    """(n, 16): rel_pos, rel_vel, palm_vel (world, (n, 3)) in the hand frame of the rotations R (n, 3, 3; columns
    the hand's axes in the world), world-up in that frame and the shape one-hot (shape (n,) ints 0-3). Positions
    in decimetres, velocities in 5 m/s, so every feature is of order one."""
    to_hand = lambda v: (v[:, None] @ R)[:, 0]  # noqa: E731
    onehot = torch.nn.functional.one_hot(shape.long(), 4).to(R.dtype)
    return torch.cat([to_hand(rel_pos) * 10.0, to_hand(rel_vel) / 5.0, R[:, 1, :], onehot,
                      to_hand(palm_vel) / 5.0], dim=1)


def bank_features(bank: dict) -> tuple[torch.Tensor, torch.Tensor]:
    """Features and held labels (float) of a loaded bank (handover_bank.load: numpy arrays by key). A bank
    without the wrist's path was recorded with the arm stopped at the hand-over: its palm velocity is zero."""
    t = {k: torch.as_tensor(np.asarray(bank[k])) for k in ("wrist_rot", "rel_pos", "rel_vel", "shape")}
    n = len(t["shape"])
    t["palm_vel"] = torch.as_tensor(np.asarray(bank["palm_vel"])) if "palm_vel" in bank else torch.zeros(n, 3)
    R = quat_matrix(t["wrist_rot"].float())
    x = features(t["rel_pos"].float(), t["rel_vel"].float(), t["palm_vel"].float(), R, t["shape"].reshape(-1))
    return x, torch.as_tensor(np.asarray(bank["held"])).float()


def network(hidden: int) -> torch.nn.Module:
    return torch.nn.Sequential(torch.nn.Linear(NUM_FEATURES, hidden), torch.nn.Tanh(), torch.nn.Linear(hidden, hidden),
                               torch.nn.Tanh(), torch.nn.Linear(hidden, 1))


def fit(x: torch.Tensor, y: torch.Tensor, hidden: int = 64, seed: int = 0, iterations: int = 2000) -> torch.nn.Module:
    """Full-batch Adam on the logistic loss (a few thousand entries: seconds on one core)."""
    torch.manual_seed(seed)
    net = network(hidden)
    opt = torch.optim.Adam(net.parameters(), lr=3e-3, weight_decay=1e-4)
    for _ in range(iterations):
        loss = torch.nn.functional.binary_cross_entropy_with_logits(net(x)[:, 0], y)
        opt.zero_grad()
        loss.backward()
        opt.step()
    return net


class Support:
    """Where the fitting data lies: weight(x) (n,) in [0, 1] (module docstring)."""

    def __init__(self, mean: torch.Tensor, std: torch.Tensor, points: torch.Tensor, radius: float, k: int):
        self.mean, self.std, self.points, self.radius, self.k = mean, std, points, float(radius), int(k)

    @classmethod
    def of(cls, x: torch.Tensor, k: int = SUPPORT_K, quantile: float = SUPPORT_QUANTILE) -> Support:
        """The support of fitting features x (n, NUM_FEATURES), n > k: radius the quantile of each entry's
        distance to its k-th nearest other entry (in standard deviations of each feature)."""
        if len(x) <= k:
            raise ValueError(f"a support needs more than {k} entries, not {len(x)}")
        mean, std = x.mean(0), x.std(0).clamp(min=1e-3)
        z = (x - mean) / std
        d = torch.cdist(z, z)
        d.fill_diagonal_(float("inf"))
        radius = float(d.topk(k, dim=1, largest=False).values[:, -1].quantile(quantile))
        return cls(mean, std, z, radius, k)

    def to(self, device) -> Support:
        return Support(self.mean.to(device), self.std.to(device), self.points.to(device), self.radius, self.k)

    def distance(self, x: torch.Tensor) -> torch.Tensor:
        """(n,): each row's distance to its k-th nearest fitting entry."""
        d = torch.cdist((x - self.mean) / self.std, self.points)
        return d.topk(self.k, dim=1, largest=False).values[:, -1]

    def weight(self, x: torch.Tensor) -> torch.Tensor:
        return (2.0 - self.distance(x) / self.radius).clamp(0.0, 1.0)

    def state(self) -> dict:
        return {"mean": self.mean, "std": self.std, "points": self.points, "radius": self.radius, "k": self.k}


def auc(score: torch.Tensor, y: torch.Tensor) -> float:
    """Area under the ROC curve: the chance that a held entry scores above a dropped one (ties count half)."""
    pos, neg = score[y > 0.5], score[y <= 0.5]
    if len(pos) == 0 or len(neg) == 0:
        return float("nan")
    diff = pos[:, None] - neg[None, :]
    return float(((diff > 0).float() + 0.5 * (diff == 0).float()).mean())


class HandoverModel:
    """A fitted model on a device: __call__(rel_pos, rel_vel, palm_vel, R, shape) -> P(held) (n,), times the
    support weight where `support` (a format-2 file)."""

    def __init__(self, path: str, device: str = "cpu", support: bool = False):
        from warp_hand.envs.handover_bank import resolve

        try:  # "assets/..." also from an installed package, as the banks
            ck = torch.load(resolve(path), map_location="cpu", weights_only=True)
        except FileNotFoundError:
            raise ValueError(f"handover model {path!r} not found") from None
        except Exception as e:  # a truncated or foreign file
            raise ValueError(f"handover model {path!r} cannot be read: {e}") from None
        if not isinstance(ck, dict) or ck.get("format") not in READABLE or "state_dict" not in ck:
            raise ValueError(f"handover model {path!r} is not a warp_hand.handover_model file of format "
                             f"{' or '.join(map(str, READABLE))}")
        self.net = network(int(ck["hidden"]))
        self.net.load_state_dict(ck["state_dict"])
        self.net.to(device).eval()
        self.support = None
        if support:
            if "support" not in ck:
                raise ValueError(f"handover model {path!r} (format {ck['format']}) keeps no support of its fitting "
                                 f"data: refit it (python -m warp_hand.handover_model) for handover_model_support")
            self.support = Support(**ck["support"]).to(device)
        self.info = {k: v for k, v in ck.items() if k not in ("state_dict", "support")}

    @torch.no_grad()
    def __call__(self, rel_pos, rel_vel, palm_vel, R, shape, rows: torch.Tensor | None = None) -> torch.Tensor:
        """P(held) (n,) of every row; with a support and `rows` (a boolean mask (n,)), the support weight (a
        nearest-neighbour search over the fitting data, the costly part) is computed for those rows alone and the
        other rows get 0."""
        x = features(rel_pos, rel_vel, palm_vel, R, shape)
        p = torch.sigmoid(self.net(x)[:, 0])
        if self.support is None:
            return p
        if rows is None:
            return p * self.support.weight(x)
        w = torch.zeros_like(p)
        w[rows] = self.support.weight(x[rows])
        return p * w


def for_settings(path: str, bonus: float, device: str = "cpu", support: bool = False) -> HandoverModel | None:
    """The model a reactive config pays by (ReactiveConfig.handover_model, handover_model_bonus,
    handover_model_support): None where the bonus is 0; a ValueError where a bonus has no model file, or the file
    is missing or not a model, or keeps no support where one is asked for."""
    if not bonus:
        return None
    if not path:
        raise ValueError("handover_model_bonus needs handover_model, the model file it pays by")
    return HandoverModel(path, device, support)


def save(net: torch.nn.Module, hidden: int, path: str, support: Support | None = None, **info) -> None:
    """Write a fitted model (and the support of its fitting data) through a temporary file beside `path` and a
    rename: never half a file."""
    tmp = f"{path}.part"
    extra = {"support": support.state()} if support is not None else {}
    torch.save({"format": FORMAT, "hidden": hidden, "state_dict": net.state_dict(), **extra, **info}, tmp)
    os.replace(tmp, path)


def main(argv=None) -> int:
    from warp_hand.envs import handover_bank

    p = argparse.ArgumentParser(prog="python -m warp_hand.handover_model", description=__doc__.split("\n\n")[0])
    p.add_argument("bank", help="bank file(s) to fit, joined with ':'")
    p.add_argument("out", help="model file to write (.pt)")
    p.add_argument("--hidden", type=int, default=64)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--holdout", help="a bank to report the fit's AUC on (not fitted)")
    a = p.parse_args(argv)
    if a.hidden < 1:
        p.error(f"--hidden must be >= 1, not {a.hidden}")
    try:
        x, y = bank_features(handover_bank.load(a.bank))
        hold = bank_features(handover_bank.load(a.holdout)) if a.holdout else None
    except (OSError, ValueError, KeyError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:  # before the fit: a bank too small for its support is refused at once
        support = Support.of(x)
    except ValueError as e:
        print(f"error: bank {a.bank!r}: {e}", file=sys.stderr)
        return 2
    net = fit(x, y, a.hidden, a.seed)
    with torch.no_grad():
        report = {"bank": a.bank, "entries": len(y), "held": float(y.mean()), "auc_fit": auc(net(x)[:, 0], y),
                  "support_radius": support.radius}
        if hold is not None:
            far = support.distance(hold[0]) > support.radius
            report.update(holdout=a.holdout, auc_holdout=auc(net(hold[0])[:, 0], hold[1]),
                          holdout_outside_support=float(far.float().mean()))
    save(net, a.hidden, a.out, support, **report)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
