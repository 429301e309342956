"""PPO settings of the three learners (thesis Table 6.1), as rsl-rl runner configurations."""
from __future__ import annotations

import copy
import json
from dataclasses import asdict, dataclass, field, fields

from .curriculum import SAMPLING

LEARNERS = ("reactive", "proactive", "timing")
ARENAS = ("own", "pipeline")


@dataclass
class PPOConfig:
    """One learner's PPO and rollout settings. Defaults from Table 6.1 where it gives them."""

    gamma: float = 0.9
    lam: float = 0.95
    clip_param: float = 0.2
    learning_rate: float = 5e-4
    num_learning_epochs: int = 3
    hidden: int = 256
    """Units in each of the 2 hidden layers (Table 6.1: 256 proactive, 64 reactive, 32 timing)."""
    num_layers: int = 2
    entropy_coef: float = 0.01
    """Table 6.1's beta: 0.01 proactive, 0.001 reactive, 0.01 timing."""
    obs_normalization: bool = True
    freeze_obs_normalizer: bool = False
    """True: the actor's observation normalizer keeps the statistics its --init or --resume checkpoint brought
    (rsl-rl's would otherwise go on averaging every observation of this run into them). For a brain carried
    into another arena: its actions are a function of the normalized observations, so a normalizer fitted anew
    to another distribution changes the policy whatever the learning rate (session 43: the shipped-level arm,
    trained in the pipeline arena at learning rate 0 for 26M env-steps, fell from 60% to 27% of seed 5's
    throws by its normalizer alone). The critic's normalizer still adapts."""
    init_noise_std: float = 1.0
    """Initial standard deviation of the Gaussian actions (rsl-rl's init_std)."""
    max_noise_std: float = 0.0
    """> 0: the Gaussian's standard deviation is clamped to at most this (rsl-rl's std_range), also when
    --init or --resume brings a larger one; 0: no cap. For the proactive brain, whose add-absolute actions
    turn any noise into closing (E|N(0, s)| x 60 degrees per decision), a learned std that grows with the
    entropy bonus makes the training episodes fists (TRAINING.md)."""
    noise_correlation: float = 0.0
    """> 0: each env's action noise is AR(1) across decisions with this correlation (train/noise.py): the same
    N(mean, std) per decision, correlated over about (1 + rho) / (1 - rho) decisions; 0: rsl-rl's independent
    draws."""
    num_steps_per_env: int = 24
    """Rollout length per env and iteration (ours: Table 6.1's buffer sizes are for one CPU env)."""
    num_mini_batches: int = 4
    max_grad_norm: float = 1.0
    schedule: str = "fixed"
    """rsl-rl's learning rate schedule: "fixed", or "adaptive" (scaled each update to keep the policy's KL step
    near desired_kl)."""
    desired_kl: float = 0.01
    """The adaptive schedule's KL target (rsl-rl's desired_kl): the rate is divided by 1.5 after an update whose KL
    exceeds twice this and multiplied by 1.5 below half of it, within [1e-5, 1e-2]. Unused by "fixed"."""
    checkpoint_every: int = 50
    """Iterations between checkpoints."""
    shape_sampling: str = "uniform"
    """Proactive: "uniform" throws the lesson's shapes equally often; "by_success" throws each the more often
    the less of it the brain held lately (train/curriculum.py)."""
    arena: str = "own"
    """Where the learner trains: "own", its environment; "pipeline" (the reactive learner only): inside the whole
    pipeline, paid for the catch (warp_hand.envs.pipeline_arm), with the frozen proactive and timing brains of
    --proactive-policy and --timing-policy (default the shipped ones)."""
    env: dict = field(default_factory=dict)
    """Overrides of the environment's settings (fields of ReactiveConfig, ProactiveConfig or TimingConfig),
    e.g. {"route_max": 0.5}; lists become tuples."""

    def rsl_rl(self) -> dict:
        mlp = {"class_name": "MLPModel", "hidden_dims": [self.hidden] * self.num_layers,
               "obs_normalization": self.obs_normalization}
        return {
            "num_steps_per_env": self.num_steps_per_env,
            "save_interval": self.checkpoint_every,
            "obs_groups": {"actor": ["policy"], "critic": ["policy"]},
            "algorithm": {"class_name": "PPO", "num_learning_epochs": self.num_learning_epochs,
                          "num_mini_batches": self.num_mini_batches, "clip_param": self.clip_param,
                          "gamma": self.gamma, "lam": self.lam, "entropy_coef": self.entropy_coef,
                          "learning_rate": self.learning_rate, "max_grad_norm": self.max_grad_norm,
                          "schedule": self.schedule, "desired_kl": self.desired_kl},
            "actor": {**copy.deepcopy(mlp), "distribution_cfg": self._distribution()},
            "critic": copy.deepcopy(mlp),
        }

    def _distribution(self) -> dict:
        # rsl-rl's Gaussian, sampled without a device wait (train/noise.py), correlated across decisions if rho > 0
        cfg = {"class_name": "warp_hand.train.noise:CorrelatedGaussianDistribution", "init_std": self.init_noise_std,
               "rho": self.noise_correlation}
        if self.max_noise_std > 0.0:
            cfg["std_range"] = (1e-6, self.max_noise_std)
        return cfg


def default_config(learner: str) -> PPOConfig:
    if learner == "proactive":
        # Most finger actions add |a| * 60 degrees (Table 5.1's add-absolute DOFs), so with std 1 every
        # decision closes the fingers by about 48 degrees and the hand is a fist before the object arrives
        # (measured: every episode of the first 40 iterations dropped the object, r_inside about 0).
        # At 0.3 a random decision closes about 14 degrees.
        return PPOConfig(hidden=256, entropy_coef=0.01, init_noise_std=0.3)
    if learner == "reactive":
        return PPOConfig(hidden=64, entropy_coef=0.001)
    if learner == "timing":
        return PPOConfig(hidden=32, entropy_coef=0.01)
    raise ValueError(f"unknown learner {learner!r}; choose one of {', '.join(LEARNERS)}")


def load_overrides(cfg: PPOConfig, path: str | None) -> PPOConfig:
    """Override fields from a JSON file {field: value}; unknown keys and wrong types are errors."""
    return read_overrides(cfg, path)[0]


def read_overrides(cfg: PPOConfig, path: str | None) -> tuple[PPOConfig, frozenset[str]]:
    """load_overrides, and the names of the settings the file gives (e.g. whether it names a learning rate)."""
    if path is None:
        return cfg, frozenset()
    try:
        with open(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise ValueError(f"config file {path!r} not found") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"config file {path!r} is not valid JSON: {exc}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"config file {path!r} must hold a JSON object of settings")
    known = {f.name: f for f in fields(PPOConfig)}
    values = asdict(cfg)
    for key, value in doc.items():
        if key not in known:
            raise ValueError(f"config file {path!r}: unknown setting {key!r}; known: {', '.join(sorted(known))}")
        want = type(values[key])
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, want) or (want is int and isinstance(value, bool)):
            raise ValueError(f"config file {path!r}: {key} must be {want.__name__}, not {value!r}")
        values[key] = value
    if values["max_noise_std"] < 0.0:
        raise ValueError(f"config file {path!r}: max_noise_std must be >= 0 (0: no cap), not {values['max_noise_std']}")
    if not 0.0 <= values["noise_correlation"] < 1.0:
        raise ValueError(f"config file {path!r}: noise_correlation must lie in [0, 1), "
                         f"not {values['noise_correlation']}")
    if values["desired_kl"] <= 0.0:
        raise ValueError(f"config file {path!r}: desired_kl must be > 0, not {values['desired_kl']}")
    if values["schedule"] not in ("fixed", "adaptive"):
        raise ValueError(f"config file {path!r}: schedule must be fixed or adaptive (rsl-rl's learning rate "
                         f"schedules), not {values['schedule']!r}")
    if values["arena"] not in ARENAS:
        raise ValueError(f"config file {path!r}: arena must be one of {', '.join(ARENAS)}, not {values['arena']!r}")
    if values["freeze_obs_normalizer"] and not values["obs_normalization"]:
        raise ValueError(f"config file {path!r}: freeze_obs_normalizer needs obs_normalization")
    if values["shape_sampling"] not in SAMPLING:
        raise ValueError(f"config file {path!r}: shape_sampling must be one of {', '.join(SAMPLING)}, "
                         f"not {values['shape_sampling']!r}")
    return PPOConfig(**values), frozenset(doc)
