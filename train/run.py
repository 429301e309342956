"""`warp-hand train reactive|proactive|timing`: PPO (rsl-rl) on the batched environments.

Writes into --out: TensorBoard logs (every reward term, episode length, success, curriculum lesson,
env-steps/s), checkpoints model_<it>.pt and latest.pt (written atomically: a .part file, then a
rename), and at the end policy.pt (TorchScript, obs -> actions) with policy.json describing it.
A killed run resumes from latest.pt with --resume, curriculum lesson included.
"""
from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import torch
from rsl_rl.runners import OnPolicyRunner

from warp_hand.envs.settings import check_settings, env_config
from warp_hand.evaluation import SHAPES

from .config import default_config, read_overrides
from .curriculum import LESSONS, ShapeCurriculum
from .policy_file import CheckpointError, load_policy, load_proactive_policy

FORMAT_VERSION = 1


class _TimeUp(Exception):
    """Raised by the iteration callback when --max-minutes has passed."""


def world() -> tuple[int, int, int]:
    """(world size, global rank, local rank) from torchrun's environment; (1, 0, 0) without it."""
    return int(os.getenv("WORLD_SIZE", "1")), int(os.getenv("RANK", "0")), int(os.getenv("LOCAL_RANK", "0"))


class Runner(OnPolicyRunner):
    """rsl-rl's runner with atomic checkpoints that carry our metadata and the curriculum state.

    Under torchrun (WORLD_SIZE > 1) rsl-rl runs data-parallel: one simulator per process, gradients
    all-reduced, logs and checkpoints from rank 0. rsl-rl only knows NCCL on CUDA; on the CPU this runner
    uses gloo, for dry runs of the distributed path."""

    meta: dict
    curriculum: ShapeCurriculum | None

    def _configure_multi_gpu(self) -> None:
        size, rank, local = world()
        if size > 1 and str(self.device) == "cpu":
            self.gpu_world_size, self.gpu_global_rank, self.gpu_local_rank = size, rank, local
            self.is_distributed = True
            self.cfg["multi_gpu"] = {"global_rank": rank, "local_rank": local, "world_size": size}
            if not torch.distributed.is_initialized():
                torch.distributed.init_process_group(backend="gloo", rank=rank, world_size=size)
            return
        super()._configure_multi_gpu()

    def save(self, path: str, infos: dict | None = None) -> None:
        saved = self.alg.save()
        saved["iter"] = self.current_learning_iteration
        saved["infos"] = {"format": FORMAT_VERSION, "meta": self.meta,
                          "curriculum": self.curriculum.state_dict() if self.curriculum else None}
        for target in (path, os.path.join(os.path.dirname(path), "latest.pt")):
            tmp = target + ".part"
            torch.save(saved, tmp)
            os.replace(tmp, target)


def read_checkpoint(path: str, learner: str) -> dict:
    """A checkpoint's infos, checked: readable, our format, the same learner."""
    return load_checkpoint(path, learner)["infos"]


def load_checkpoint(path: str, learner: str) -> dict:
    """The whole checkpoint (networks, optimizer, infos) on the CPU, checked as read_checkpoint checks it."""
    try:
        d = torch.load(path, weights_only=False, map_location="cpu")
    except FileNotFoundError:
        raise CheckpointError(f"checkpoint {path!r} not found") from None
    except Exception as exc:  # truncated or not a torch file
        raise CheckpointError(f"checkpoint {path!r} cannot be read ({type(exc).__name__}: {exc})") from None
    infos = d.get("infos") if isinstance(d, dict) else None
    if not isinstance(infos, dict) or infos.get("format") != FORMAT_VERSION:
        raise CheckpointError(f"checkpoint {path!r} is not a warp-hand checkpoint of format {FORMAT_VERSION}")
    if infos["meta"]["learner"] != learner:
        raise CheckpointError(f"checkpoint {path!r} is of the {infos['meta']['learner']} learner, not {learner}")
    return d


def _check_fits(what: str, meta: dict, env, widen: bool = False) -> None:
    """A checkpoint's networks fit the env: the same observation and action sizes (with widen, at most as many
    actions: _widen_actor appends the rest)."""
    fewer = widen and meta["num_actions"] < env.num_actions
    if meta["obs_dim"] != env.obs_dim or (meta["num_actions"] != env.num_actions and not fewer):
        raise CheckpointError(f"{what} has {meta['obs_dim']} observations and {meta['num_actions']} actions; "
                              f"this env has {env.obs_dim} and {env.num_actions}")


def _widen_actor(ckpt: dict, num_actions: int, std: float) -> dict:
    """ckpt with its actor's output layer and noise grown to num_actions: the new outputs have zero weights and
    bias (mean 0: the new action moves its DOF by its noise only, until PPO learns otherwise) and noise std.
    Lets --init start a brain with an added action (ProactiveConfig.thumb_x_action) from one without it."""
    actor = dict(ckpt["actor_state_dict"])
    old = actor["distribution.std_param"].shape[0]
    layers = sorted((k for k in actor if k.startswith("mlp.") and k.endswith(".weight")),
                    key=lambda k: int(k.split(".")[1]))
    out_w, out_b = layers[-1], layers[-1].replace(".weight", ".bias")
    w, b, s = actor[out_w], actor[out_b], actor["distribution.std_param"]
    extra = num_actions - old
    actor[out_w] = torch.cat([w, w.new_zeros(extra, w.shape[1])])
    actor[out_b] = torch.cat([b, b.new_zeros(extra)])
    actor["distribution.std_param"] = torch.cat([s, s.new_full((extra,), std)])
    return {**ckpt, "actor_state_dict": actor}


def _set_learning_rate(alg, lr: float) -> None:
    """Set PPO's learning rate after its optimizer state was loaded (which brings the saved rate along)."""
    for group in alg.optimizer.param_groups:
        group["lr"] = lr
    alg.learning_rate = lr


def _freeze_actor_normalizer(actor) -> None:
    """Stop the actor's observation normalizer where its loaded statistics stand (PPOConfig.freeze_obs_normalizer):
    rsl-rl's EmpiricalNormalization learns only until its count reaches `until`."""
    norm = actor.obs_normalizer
    norm.until = int(norm.count.item())


def env_config_class(learner: str, arena: str = "own"):
    """The config class of a learner's environment (in its arena: train/config.py's PPOConfig.arena)."""
    from warp_hand.envs.pipeline_arm import PipelineArmConfig
    from warp_hand.envs.proactive import ProactiveConfig
    from warp_hand.envs.reactive import ReactiveConfig
    from warp_hand.envs.timing import TimingConfig

    if arena == "pipeline":
        if learner != "reactive":
            raise ValueError(f'arena "pipeline" trains the reactive learner, not {learner}')
        return PipelineArmConfig
    return {"reactive": ReactiveConfig, "proactive": ProactiveConfig, "timing": TimingConfig}[learner]


def _frozen_proactive(path: str, hand: str):
    """A frozen proactive brain for the timing learner or the pipeline arena, checked against the hand's sizes."""
    from warp_hand.envs.proactive import ProactiveEnv
    from warp_hand.model import HandBuilder

    return load_proactive_policy(path, ProactiveEnv.obs_size(HandBuilder(hand).finalize(1, "cpu")))


def frozen_policy_paths(learner: str, arena: str, hand: str, policies: dict) -> dict:
    """The frozen brains a learner trains beside, by role: the pipeline arena's proactive and timing brains (the
    shipped ones unless given) and the timing learner's reactive and proactive ones; {} for the others."""
    if arena == "pipeline":
        from warp_hand.policies import PolicyError, policy_file

        try:
            return {"proactive": policies.get("proactive") or str(policy_file(None, f"proactive_{hand}")),
                    "timing": policies.get("timing") or str(policy_file(None, "timing"))}
        except PolicyError as exc:
            raise ValueError(str(exc)) from None
    if learner == "timing":
        if not policies.get("reactive") or not policies.get("proactive"):
            raise ValueError("the timing learner needs --reactive-policy and --proactive-policy (policy.pt files)")
        return {"reactive": policies["reactive"], "proactive": policies["proactive"]}
    return {}


def _file_ids(paths: dict) -> dict:
    """Each frozen brain's path and the first 16 hex digits of its file's SHA-256 (a path such as the shipped
    assets/policies/proactive_soft.pt names another brain once a new one is shipped; the digest does not)."""
    import hashlib

    return {role: {"path": str(path), "sha256": hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]}
            for role, path in paths.items()}


def make_env(learner: str, num_envs: int, device: str, seed: int, hand: str, curriculum, policies: dict,
             overrides: dict | None = None, arena: str = "own"):
    frozen = frozen_policy_paths(learner, arena, hand, policies)
    if arena == "pipeline":  # the reactive brain in the whole pipeline, with the frozen proactive and meta brains
        from warp_hand.envs.pipeline_arm import PipelineArmConfig, PipelineArmEnv

        return PipelineArmEnv(num_envs, _frozen_proactive(frozen["proactive"], hand),
                              load_policy(frozen["timing"], 12, 2, "timing"), device,
                              env_config(PipelineArmConfig, overrides, hand=hand, seed=seed))
    if learner == "reactive":
        from warp_hand.envs.reactive import ReactiveConfig, ReactiveEnv

        return ReactiveEnv(num_envs, device, env_config(ReactiveConfig, overrides, seed=seed))
    if learner == "proactive":
        from warp_hand.envs.proactive import ProactiveConfig, ProactiveEnv

        return ProactiveEnv(num_envs, device, env_config(ProactiveConfig, overrides, hand=hand, seed=seed,
                                                         shapes=curriculum.shapes()))
    from warp_hand.envs.reactive import ReactiveEnv
    from warp_hand.envs.timing import TimingConfig, TimingEnv

    reactive = load_policy(frozen["reactive"], ReactiveEnv.obs_size(), 7, "reactive")
    proactive = _frozen_proactive(frozen["proactive"], hand)
    return TimingEnv(num_envs, reactive, proactive, device, env_config(TimingConfig, overrides, hand=hand, seed=seed))


def train(learner: str, out: str, device: str = "cpu", num_envs: int = 64, seed: int = 0, max_iterations: int = 100,
          resume: str | None = None, config: str | None = None, hand: str = "soft", policies: dict | None = None,
          curriculum_starts: tuple[int, ...] = (100, 200, 300), progress: bool = True,
          max_minutes: float | None = None, init: str | None = None, fresh_optimizer: bool = False) -> dict:
    """Train one learner; returns a summary (also written to out/policy.json). With max_minutes, training
    stops after the first iteration that ends past that wall time, and is saved and exported as if
    max_iterations had been reached. With init, the optimizer's state comes along where the checkpoint has it
    and the networks carry on unchanged (the same hand, no widened actor) unless fresh_optimizer; its learning
    rate is this run's."""
    cfg, given = read_overrides(default_config(learner), config)
    size, rank, local = world()
    if size > 1:  # torchrun: one simulator per process and GPU, different throws on each
        if device.startswith("cuda"):
            device = f"cuda:{local}"
        seed += 1000 * rank
        progress = progress and rank == 0
    if resume and init:
        raise ValueError("give --resume (continue a run) or --init (start a new run from its weights), not both")
    if cfg.freeze_obs_normalizer and not (resume or init):
        raise ValueError(f"config file {config!r}: freeze_obs_normalizer keeps the statistics of a checkpoint: "
                         "give --init or --resume")
    # the checkpoints are checked before anything is written or built
    infos = read_checkpoint(resume, learner) if resume else None
    init_ckpt = load_checkpoint(init, learner) if init else None  # on the CPU: load_state_dict moves it
    init_meta = init_ckpt["infos"]["meta"] if init else None
    try:  # and so are the config file's env settings
        check_settings(env_config_class(learner, cfg.arena), cfg.env)
    except ValueError as exc:
        raise ValueError(f"config file {config!r}, \"env\": {exc}") from None
    if learner == "proactive" and cfg.env and cfg.env.get("handover_bank"):
        from warp_hand.envs.handover_bank import load as load_bank

        load_bank(cfg.env["handover_bank"])  # a bad bank is an error before anything is written
    if learner == "reactive" and cfg.arena == "own" and cfg.env:
        from warp_hand.handover_model import for_settings

        try:  # likewise a bonus without a model, or a bad model file
            for_settings(cfg.env.get("handover_model", ""), cfg.env.get("handover_model_bonus", 0.0))
        except ValueError as exc:
            raise ValueError(f"config file {config!r}, \"env\": {exc}") from None
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    if not os.access(out_dir, os.W_OK):
        raise ValueError(f"--out {out!r} is not writable")
    torch.manual_seed(seed)
    curriculum = ShapeCurriculum(starts=tuple(curriculum_starts)) if learner == "proactive" else None
    if curriculum is not None:
        curriculum.update(0)  # --curriculum 0,0,0: every shape from the first iteration
    if resume:
        if curriculum is not None and infos["curriculum"]:
            curriculum = ShapeCurriculum.from_state(infos["curriculum"])
        hand = infos["meta"]["hand"]
    if curriculum is not None:  # the config file's choice, also on --resume
        curriculum.by_success = cfg.shape_sampling == "by_success"
    env = make_env(learner, num_envs, device, seed, hand, curriculum, policies or {}, cfg.env, cfg.arena)
    meta = {"learner": learner, "hand": hand, "obs_dim": env.obs_dim, "num_actions": env.num_actions,
            "seed": seed, "ppo": cfg.__dict__, "device": device, "num_envs": num_envs, "world_size": size}
    frozen = frozen_policy_paths(learner, cfg.arena, hand, policies or {})
    if frozen:  # session 47: which brains this run trained beside (a resumed run: this segment's)
        meta["frozen_policies"] = _file_ids(frozen)
    if resume:  # where the run came from: the checkpoint resumed, and the --init its first segment started from
        meta["resumed_from"] = str(resume)
        if "init" in infos["meta"]:
            meta["init"] = infos["meta"]["init"]
    torch_device = str(env.device)
    runner = Runner(env, cfg.rsl_rl(), log_dir=str(out_dir), device=torch_device)
    runner.meta, runner.curriculum = meta, curriculum
    if resume:
        _check_fits(f"checkpoint {resume!r}", infos["meta"], env)
        runner.load(resume, map_location=torch_device)
        if cfg.schedule == "fixed" and "learning_rate" in given:
            _set_learning_rate(runner.alg, cfg.learning_rate)  # the file's rate; else the run's own goes on
    if init:  # a new run (iteration 0, its own curriculum) from another run's networks
        _check_fits(f"--init {init!r}", init_meta, env, widen=learner == "proactive")
        ckpt = init_ckpt
        widened = init_meta["num_actions"] < env.num_actions
        if widened:  # e.g. a Table 5.1 brain given the thumb_x_action
            ckpt = _widen_actor(ckpt, env.num_actions, cfg.init_noise_std)
        # A fresh Adam's first steps move every weight by about the learning rate whatever its gradient (the
        # moments start at zero): session 40 measured one such iteration of a trained soft brain costing 20-54 of
        # its 241 held training hand-overs, where the carried state lost none (TRAINING.md). So it comes along.
        carry = (not fresh_optimizer and "optimizer_state_dict" in ckpt and not widened
                 and init_meta["hand"] == hand)
        runner.alg.load(ckpt, {"actor": True, "critic": True, "optimizer": carry}, strict=True)
        if carry:
            _set_learning_rate(runner.alg, cfg.learning_rate)  # this run's rate, not the checkpoint's
        meta["init"] = {"checkpoint": str(init), "hand": init_meta["hand"], "num_actions": init_meta["num_actions"],
                        "optimizer": "carried" if carry else "fresh"}
        if curriculum is not None and curriculum.lesson < len(curriculum.starts) and rank == 0:
            print(f"note: --init starts the shape curriculum afresh: shapes {list(curriculum.shapes())} until "
                  f"iteration {curriculum.starts[curriculum.lesson]}; --curriculum 0,0,0 trains on every shape from "
                  "the start", file=sys.stderr)
    if cfg.freeze_obs_normalizer:
        _freeze_actor_normalizer(runner.alg.actor)
    start_it = 0 if runner.current_learning_iteration is None else runner.current_learning_iteration + 1
    steps_per_it = cfg.num_steps_per_env * num_envs
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=max_iterations, desc=f"train {learner}", unit="it", dynamic_ncols=True)
    t_last = [time.perf_counter()]

    def on_iteration(r, it, loss, stats):
        now = time.perf_counter()
        rate = steps_per_it / max(now - t_last[0], 1e-9)
        t_last[0] = now
        writer = r.logger.writer
        if writer is not None:
            writer.add_scalar("Perf/env_steps_per_s", rate, it)
            if curriculum is not None:
                writer.add_scalar("Curriculum/lesson", curriculum.lesson, it)
        if curriculum is not None:
            ended, held = env.take_shape_tallies()
            if size > 1:  # every rank's episodes, so that the ranks keep one curriculum
                tally = torch.tensor([ended, held], device=torch_device)
                torch.distributed.all_reduce(tally)
                ended, held = tally.tolist()
            curriculum.observe(ended, held)
            if writer is not None:
                for s, name in enumerate(SHAPES):
                    if ended[s] > 0:
                        writer.add_scalar(f"Curriculum/held_{name}", held[s] / ended[s], it)
            if curriculum.update(it + 1) or curriculum.by_success:
                table = curriculum.shapes()
                env.set_shapes(table)
                if writer is not None and curriculum.by_success:
                    for s in LESSONS[curriculum.lesson]:
                        writer.add_scalar(f"Curriculum/share_{SHAPES[s]}", table.count(s) / len(table), it)
        if bar is not None:
            bar.set_postfix(env_steps_s=f"{rate:,.0f}", lesson=curriculum.lesson if curriculum else "-")
            bar.update(1)
        if max_minutes is not None:
            up = torch.tensor([float(now - t0 > 60.0 * max_minutes)], device=torch_device)
            if size > 1:  # every rank stops at the same iteration, or the next all-reduce would hang
                torch.distributed.all_reduce(up, op=torch.distributed.ReduceOp.MAX)
            if up.item() > 0:
                raise _TimeUp

    runner.iteration_callbacks.append(on_iteration)
    t0 = time.perf_counter()
    try:
        runner.learn(max_iterations)
    except _TimeUp:
        pass
    wall = time.perf_counter() - t0
    done_its = runner.current_learning_iteration + 1 - start_it
    if bar is not None:
        bar.close()
    if size > 1:
        if torch.distributed.is_initialized():
            torch.distributed.barrier()
        if rank != 0:  # rank 0 saves and exports
            _leave_process_group()
            return {**meta, "iterations": runner.current_learning_iteration + 1, "start_iteration": start_it,
                    "env_steps": steps_per_it * done_its * size, "wall_s": wall, "rank": rank}
    runner.save(str(out_dir / f"model_{runner.current_learning_iteration}.pt"))
    runner.export_policy_to_jit(str(out_dir), "policy.pt.part")  # written, then renamed: never half a file
    os.replace(out_dir / "policy.pt.part", out_dir / "policy.pt")
    summary = {**meta, "iterations": runner.current_learning_iteration + 1, "start_iteration": start_it,
               "env_steps": steps_per_it * done_its * size, "wall_s": wall,
               "curriculum": curriculum.state_dict() if curriculum else None}
    tmp = out_dir / "policy.json.part"
    tmp.write_text(json.dumps(summary, indent=1))
    os.replace(tmp, out_dir / "policy.json")
    if size > 1:
        _leave_process_group()
    return summary


def _leave_process_group() -> None:
    """Every rank waits for rank 0's files, then leaves the group: a gloo process that exits while still in it
    may abort in teardown ("terminate called without an active exception", seen on rank 1 in 1 of 10 CPU dry
    runs)."""
    if torch.distributed.is_initialized():
        torch.distributed.barrier()
        torch.distributed.destroy_process_group()
