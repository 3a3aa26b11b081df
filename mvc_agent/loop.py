"""The training, transfer and evaluation loops of MVC, and `MVC`, its Stable-Baselines3 duck type.

`MVC` wraps an `MVCAgent` and an env the way an SB3 model does, so code written for SB3
(including `stable_baselines3.common.evaluation.evaluate_policy`) runs it unchanged:

    model = MVC(env, seed=0, config=load_config("pendulum-short"))
    model.learn(8_000)                               # train from scratch (Algorithm 1)
    model.save("runs/pendulum")                      # a checkpoint directory
    model = MVC.load("runs/pendulum", env=target)    # checks the spaces against `target`
    model.prepare_transfer()                         # empty B, fresh noise, k = transfer_k
    model.learn(4_000)                               # fine-tune in the target env
    action, _ = model.predict(obs, deterministic=True)   # obs (obs_dim,) or (n, obs_dim)

`learn` also takes `eval_env`, `eval_every` and `eval_episodes`; every episode and evaluation
goes into `model.metrics`, which the checkpoint stores and writes to `metrics.csv`.
`MVC(..., update_threads=2)` and `MVC.load(..., update_threads=2)` run each env step's value and
model updates side by side on two threads: the same numbers to the bit, in less wall time where
a second core is free.
Episodes are reset with seeds derived from (seed, episode index), so a run of one env
(`n_envs: 1`) saved with its replay buffer (`save_replay=True`, the CLI's `--save-buffer`, and
always on Ctrl-C) at an episode boundary and continued from that checkpoint repeats the
uninterrupted run exactly; without the buffer it goes on from an empty one. With n_envs > 1 a
save ends the other envs' episodes where they are, and the continued run starts them afresh. A first Ctrl-C
during `learn` finishes the current episode and returns (`model.interrupted` is then True); a
second one stops after the current step.
"""

from __future__ import annotations

import copy
import hashlib
import math
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from mvc_agent.agent import MVCAgent
from mvc_agent.checkpoint import (
    RunInfo,
    check_spaces,
    load_checkpoint,
    load_replay,
    save_checkpoint,
    save_replay,
    space_to_dict,
)
from mvc_agent.config import MVCConfig
from mvc_envs import env_id_of, env_xi, flatten_xi, same_physics
from mvc_envs.evaluation import evaluate_policy, evaluation_envs, side_by_side

TRAIN_STREAM, PLAN_STREAM = 0, 2  # stream 1 is mvc_envs.evaluation.EVAL_STREAM


def differences(saved: dict[str, Any], given: dict[str, Any]) -> str:
    """The entries where two flat dicts differ: ``name is saved, not given`` (floats to 6
    significant digits)."""
    def num(v: object) -> str:
        return f"{v:.6g}" if isinstance(v, float) else str(v)
    return ", ".join(f"{k} is {num(saved.get(k))}, not {num(given.get(k))}"
                     for k in {**saved, **given} if saved.get(k) != given.get(k))


def _check_one_env(env: Any) -> None:
    if not isinstance(env, gym.Env):
        raise ValueError(f"MVC trains on one gymnasium.Env, not a {type(env).__name__}; for several "
                         "envs side by side, set n_envs in the config")


def derived_seed(seed: int, stream: int, index: int) -> int:
    """A 32-bit seed for item `index` of a random stream, independent across seeds and streams."""
    return int(np.random.SeedSequence([seed, stream, index]).generate_state(1)[0])


def state_generators(key: int, obs: np.ndarray) -> list[torch.Generator]:
    """One generator per row of `obs`, seeded from `key` and the row's float32 bytes."""
    rows = np.ascontiguousarray(np.asarray(obs, dtype=np.float32).reshape(len(obs), -1))
    salt = int(key).to_bytes(8, "little")
    return [torch.Generator().manual_seed(int.from_bytes(
        hashlib.blake2b(row.tobytes(), digest_size=8, key=salt).digest(), "little") >> 1)
        for row in rows]


def evaluation_policy(agent: MVCAgent, seed: int = 0) -> Callable[[np.ndarray], np.ndarray]:
    """The agent's deterministic policy (planner only, no noise) for an evaluation seeded with
    `seed`: observations (n, obs_dim) -> env actions (n, action_dim).

    The planner's random starts at a state come from a generator seeded from `seed` and the
    state itself (`state_generators`), so the action is a function of the observation alone:
    the same in every episode and evaluation with that seed, whether the state is planned alone
    or in a batch beside others (up to float rounding). The agent's state is left untouched.
    """
    key = derived_seed(seed, PLAN_STREAM, 0)

    def policy(obs: np.ndarray) -> np.ndarray:
        return agent.to_env_action(agent.plan(obs, state_generators(key, obs)))

    return policy


def evaluate(
    agent: MVCAgent, env: gym.Env | list[gym.Env], episodes: int = 10, seed: int = 0
) -> list[float]:
    """Returns of `episodes` deterministic episodes by the shared protocol
    (`mvc_envs.evaluation.evaluate_policy`: resets seeded from (`seed`, episode index)); with a
    list of envs, that many episodes run side by side, one planner call per step for all."""
    return evaluate_policy(evaluation_policy(agent, seed), env, episodes, seed)


@dataclass
class StepInfo:
    """What a `learn` callback sees after each env step."""

    step: int
    target: int
    episodes: int
    last_return: float | None
    mean_return: float | None
    last_eval: float | None


def eval_period(eval_every: int, steps: int) -> int:
    """The period `learn` evaluates at, from the commands' `--eval-every`: N every N steps, 0 at
    the start and the end of the `steps`-step phase only, a negative value never (RL Zoo's
    `--eval-freq -1`)."""
    if eval_every == 0:
        return steps
    return max(eval_every, 0)


class _InterruptGuard:
    """First SIGINT: finish the episode; second: stop after the step; restores the handler."""

    def __init__(self):
        self.level = 0
        self._previous = None

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def _handle(self, signum, frame):
        self.level += 1

    def __exit__(self, *exc):
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
        return False


class MVC:
    """An MVC run with Stable-Baselines3's interface (see the module docstring)."""

    def __init__(
        self,
        env: gym.Env,
        seed: int = 0,
        config: MVCConfig | None = None,
        device: str = "cpu",
        save_replay: bool = False,
        update_threads: int = 1,
    ):
        self.agent = MVCAgent(env.observation_space, env.action_space, config, seed, device)
        self.agent.update_threads = update_threads
        self.run = RunInfo(env_id=env_id_of(env), xi=env_xi(env), seed=seed)
        self.seed = seed
        self.set_env(env)
        self.save_replay = save_replay
        self.num_timesteps = 0
        self.interrupted = False
        self._predict_generator = torch.Generator().manual_seed(derived_seed(seed, PLAN_STREAM, 1))
        self._start_time = time.time()

    # --- SB3 interface ------------------------------------------------------------------------

    @property
    def config(self) -> MVCConfig:
        """The agent's hyper-parameters."""
        return self.agent.config

    def resume_mismatch(self, env: gym.Env, phase: str, seed: int | None = None,
                        config: MVCConfig | None = None) -> tuple[str, str] | None:
        """Why this loaded run cannot go on as it was on `env`, in `phase` ("train" or
        "transfer"), with `seed` and `config` (None: not checked): the field that differs
        ("phase", "env", "physics", "seed" or "config") and what differs, e.g. ("seed", "runs
        with seed 1, not 7"); None when it can."""
        run = self.run
        if self.agent.phase != phase:
            return "phase", f"is a {self.agent.phase} run, not a {phase} run"
        if run.env_id != env.spec.id:
            return "env", f"runs on {run.env_id}, not on {env.spec.id}"
        if not same_physics(run.xi, env_xi(env)):
            saved, given = flatten_xi(run.xi), flatten_xi(env_xi(env))
            return "physics", f"runs with other physics: {differences(saved, given)}"
        if seed is not None and seed != run.seed:
            return "seed", f"runs with seed {run.seed}, not {seed}"
        if config is not None and config != self.config:
            return "config", ("runs with another config: "
                              f"{differences(asdict(self.config), asdict(config))}")
        return None

    @property
    def metrics(self) -> list[dict[str, Any]]:
        """Every episode and evaluation of this run (rows of `metrics.csv`)."""
        return self.run.metrics

    def get_env(self) -> gym.Env:
        """The env the model trains on."""
        return self.env

    def set_env(self, env: gym.Env, transfer: bool = False) -> None:
        """Train on `env` from the next `learn` on (spaces must fit); with `n_envs` > 1, on it
        and `n_envs` - 1 copies made from its spec (`mvc_envs.evaluation.side_by_side`).

        `transfer=True` also calls `prepare_transfer`, for SB3-style code that only knows set_env.
        """
        _check_one_env(env)
        check_spaces(self._manifest_spaces(), env)
        if transfer:
            self.prepare_transfer()
        self.env = env
        self._make_envs()

    def _make_envs(self) -> None:
        n = self.config.n_envs
        envs = side_by_side(self.env, n) if self.env is not None else []
        if self.env is not None and len(envs) < n:
            raise ValueError(f"n_envs = {n} needs copies of the env, and this one cannot be "
                             "copied (not made by gym.make, a wrapper Gymnasium cannot recreate, "
                             "or physics edited after construction); use n_envs = 1")
        self.envs = envs
        self._obs: list[np.ndarray | None] = [None] * n
        self._episode_return, self._episode_length = [0.0] * n, [0] * n

    def prepare_transfer(self, keep_replay: bool = False) -> None:
        """Fine-tune from here: empty replay buffer (unless `keep_replay`), reset noise, k fixed
        to `transfer_k`, and `metrics` started afresh (the source's stay in its checkpoint; a
        second transfer's evaluations are then not taken for the first one's)."""
        if self.agent.phase == "train":
            self.run.source_env_id = self.run.env_id
        self.agent.prepare_transfer(keep_replay)
        self.run.metrics = []
        self.num_timesteps = 0
        self._obs = [None] * len(self._obs)

    def learn(
        self,
        total_timesteps: int,
        callback: Callable[[StepInfo], bool | None] | None = None,
        log_interval: int = 100,
        tb_log_name: str = "MVC",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
        *,
        eval_env: gym.Env | None = None,
        eval_every: int = 0,
        eval_episodes: int = 10,
    ) -> MVC:
        """Run `total_timesteps` more env steps of Algorithm 1 on the current env.

        SB3's signature: `callback(info)` is a function called after every step with a
        `StepInfo`; returning False stops (SB3's `BaseCallback` objects are refused).
        `log_interval`, `tb_log_name` and `progress_bar` are accepted and unused (metrics go
        to `model.metrics`; the CLI draws its own bar and TensorBoard log through `callback`).
        With `eval_every > 0` the agent is evaluated at every multiple of it (step 0 included:
        the zero-shot score of a transfer) and at the end, on `eval_env`, which must not be the
        env it trains on.
        """
        if total_timesteps < 0:
            raise ValueError(f"total_timesteps must be >= 0, got {total_timesteps}")
        if callback is not None and not callable(callback):
            raise ValueError(f"callback must be a function of a StepInfo, got {type(callback).__name__} "
                             "(SB3's BaseCallback objects are not supported)")
        if eval_env is not None and any(eval_env is e or eval_env.unwrapped is e.unwrapped
                                        for e in self.envs):
            raise ValueError("eval_env is the env MVC trains on: evaluating on it would cut its "
                             "training episodes; pass another instance, e.g. gym.make of its id")
        if reset_num_timesteps:
            self.num_timesteps = 0
        if self.env is None:
            raise ValueError("this model has no env: pass env= to MVC.load or call set_env")
        if eval_every > 0 and eval_env is None:
            if self.env.spec is None:
                raise ValueError("eval_every needs eval_env for an env not made by gym.make")
            eval_env = gym.make(self.env.spec)
            # The spec has the physics the env was made with; set_xi may have changed them since.
            request = getattr(self.env.unwrapped, "xi_request", None)
            if request is not None and not same_physics(env_xi(self.env), env_xi(eval_env)):
                eval_env.unwrapped.set_xi(request)
        eval_envs = evaluation_envs(eval_env, eval_episodes) if eval_every > 0 else []
        self.run.env_id, self.run.xi = env_id_of(self.env), env_xi(self.env)
        if len(self.envs) != self.config.n_envs:  # n_envs changed by a new config
            self._make_envs()
        agent = self.agent
        target = agent.steps + total_timesteps
        evals = [int(r["step"]) for r in self.metrics
                 if r["kind"] == "eval" and r["phase"] == agent.phase]
        # An evaluation is due when a multiple of eval_every has been reached since the last one
        # (with n_envs > 1 a round can step past the multiple itself).
        evaluated_blocks = {step // eval_every for step in evals} if eval_every > 0 else set()
        self.interrupted = False
        self._info_rows = -1
        with _InterruptGuard() as guard:
            while agent.steps < target:
                if eval_every > 0 and agent.steps // eval_every not in evaluated_blocks:
                    self._evaluate(eval_envs, eval_episodes)
                    evaluated_blocks.add(agent.steps // eval_every)
                    evals.append(agent.steps)
                for i, obs in enumerate(self._obs):
                    if obs is None:
                        self._start_episode(i)
                actions = agent.act_many(np.stack(self._obs), explore=True)
                steps = [env.step(action) for env, action in zip(self.envs, actions, strict=True)]
                next_obs = np.stack([s[0] for s in steps])
                rewards = np.array([float(s[1]) for s in steps])
                terminated = np.array([bool(s[2]) for s in steps])
                agent.observe_many(np.stack(self._obs), actions, rewards, next_obs, terminated)
                self.num_timesteps += len(steps)
                ended = False
                for i, (obs, reward, term, trunc, _) in enumerate(steps):
                    self._episode_return[i] += float(reward)
                    self._episode_length[i] += 1
                    self._obs[i] = obs
                    if term or trunc:
                        self._end_episode(i)
                        ended = True
                if callback is not None and callback(self._info(target)) is False:
                    break
                if guard.level >= 2 or (guard.level == 1 and ended):
                    self.interrupted = True
                    break
        if eval_every > 0 and not self.interrupted and (not evals or evals[-1] != agent.steps):
            self._evaluate(eval_envs, eval_episodes)
        return self

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, None]:
        """Actions for one observation (obs_dim,) or a batch (n, obs_dim), as SB3's `predict`.

        `deterministic=True` is the greedy policy the evaluations play
        (`evaluation_policy(self.seed)`): a function of the observation, alone or in a batch.
        `deterministic=False` (SB3's default) adds exploration noise as training would now (same
        sigma, theta and decay scale) from an OU process of its own, one per batch row, so
        predicting never changes what training does next.
        """
        obs = np.asarray(observation, dtype=np.float32)
        batch = obs[None] if obs.ndim == 1 else obs
        if deterministic:  # a function of the observation: `evaluation_policy(self.seed)`'s
            key = derived_seed(self.seed, PLAN_STREAM, 0)
            action = self.agent.plan(batch, state_generators(key, batch)).cpu()
        else:
            action = self.agent.plan(batch, self._predict_generator).cpu()
            action = (action + self._predict_noise(len(batch))).clamp(-1.0, 1.0)
        env_action = self.agent.to_env_action(action)
        return (env_action[0] if obs.ndim == 1 else env_action), None

    def evaluation_policy(self, seed: int) -> Callable[[np.ndarray], np.ndarray]:
        """The policy `mvc_bench` evaluates with (the same as `learn`'s own evaluations):
        deterministic, with planner starts seeded from `seed`; see `evaluation_policy`."""
        return evaluation_policy(self.agent, seed)

    def _predict_noise(self, n: int) -> torch.Tensor:
        train = self.agent.noise
        processes = getattr(self, "_predict_processes", [])
        while len(processes) < n:
            processes.append(copy.deepcopy(train))
            processes[-1].reset()
        self._predict_processes = processes
        samples = []
        for process in processes[:n]:
            process.steps = train.steps  # the training noise's current decay scale
            samples.append(process.sample(self._predict_generator))
        return torch.stack(samples)

    def set_random_seed(self, seed: int) -> None:
        """Reseed the run (SB3's method): the resets of its next episodes, the agent's generator
        (noise, planner starts, minibatches, random warm-up) and `predict`'s, as a new run with
        `seed` would have them."""
        self.seed = self.run.seed = seed
        self.agent.generator.manual_seed(seed)
        self._predict_generator.manual_seed(derived_seed(seed, PLAN_STREAM, 1))

    def save_replay_buffer(self, path: str | Path) -> Path:
        """Save the replay buffer alone to the file `path` (Stable-Baselines3's method)."""
        return save_replay(path, self.agent.replay)

    def load_replay_buffer(self, path: str | Path) -> None:
        """Fill the replay buffer from a file `save_replay_buffer` wrote (Stable-Baselines3's
        method), e.g. to fine-tune with the source's transitions after `prepare_transfer`.
        Raises `mvc_agent.checkpoint.CheckpointError` for a file that does not fit."""
        load_replay(path, self.agent.replay)

    def save(self, path: str | Path) -> Path:
        """Save a checkpoint directory at `path` (the replay buffer if `save_replay`, and always
        after an interrupted `learn`, which `--resume` then continues exactly)."""
        if self.interrupted:
            self.save_replay = True
        return save_checkpoint(path, self.agent, self.run, include_replay=self.save_replay)

    @classmethod
    def load(cls, path: str | Path, env: gym.Env | None = None, device: str = "cpu",
             config: MVCConfig | None = None, update_threads: int = 1) -> MVC:
        """Load a checkpoint directory; with `env`, check its spaces and train on it next.

        With `config`, go on with it (`MVCAgent.reconfigure`: only the planner's and the value
        update's fields may differ from the checkpoint's). Raises
        `mvc_agent.checkpoint.CheckpointError` for a missing, corrupt, foreign or unfitting
        checkpoint, `ValueError` for a config the trained agent cannot take.
        """
        agent, run, manifest = load_checkpoint(path, device=device)
        agent.update_threads = update_threads
        if config is not None:
            agent.reconfigure(config)
        model = cls.__new__(cls)
        model.agent, model.run, model.seed = agent, run, run.seed
        model.save_replay = bool(manifest.get("has_replay", False))
        model.num_timesteps = agent.steps
        model.interrupted = False
        model._predict_generator = torch.Generator().manual_seed(
            derived_seed(run.seed, PLAN_STREAM, 1)
        )
        model._start_time = time.time()
        model.env = None
        if env is not None:
            _check_one_env(env)
            check_spaces(manifest, env)
            model.env = env
        model._make_envs()
        return model

    # --- internals ----------------------------------------------------------------------------

    def _manifest_spaces(self) -> dict[str, Any]:
        return {"env_id": self.run.env_id,
                "observation_space": space_to_dict(self.agent.observation_space),
                "action_space": space_to_dict(self.agent.action_space)}

    def _start_episode(self, i: int) -> None:
        # Episodes are numbered in the order they start; with one env, that is run.episodes.
        index = self.run.episodes + sum(obs is not None for obs in self._obs)
        self._obs[i], _ = self.envs[i].reset(seed=derived_seed(self.seed, TRAIN_STREAM, index))
        self.agent.noises[i].reset_episode()
        self._episode_return[i], self._episode_length[i] = 0.0, 0

    def _end_episode(self, i: int) -> None:
        self.metrics.append({
            "kind": "episode", "phase": self.agent.phase, "step": self.agent.steps,
            "total_step": self.agent.total_steps, "episode": self.run.episodes,
            "return": self._episode_return[i], "length": self._episode_length[i],
            "env_id": self.run.env_id, "wall_time": round(time.time() - self._start_time, 3),
        })
        self.run.episodes += 1
        self._obs[i] = None

    def _evaluate(self, envs: list[gym.Env] | gym.vector.VectorEnv, episodes: int) -> None:
        returns = evaluate(self.agent, envs, episodes, self.seed)
        self.metrics.append({
            "kind": "eval", "phase": self.agent.phase, "step": self.agent.steps,
            "total_step": self.agent.total_steps, "episode": self.run.episodes,
            "eval_mean": float(np.mean(returns)), "eval_std": float(np.std(returns)),
            "env_id": env_id_of(envs.envs[0] if isinstance(envs, gym.vector.VectorEnv) else envs[0]),
            "wall_time": round(time.time() - self._start_time, 3),
        })

    def _info(self, target: int) -> StepInfo:
        # Rebuilt only when a row was added: scanning the metrics every step would grow O(n^2).
        if self._info_rows != len(self.metrics):
            phase = self.agent.phase
            episodes = [r["return"] for r in self.metrics
                        if r["kind"] == "episode" and r["phase"] == phase]
            evals = [r["eval_mean"] for r in self.metrics if r["kind"] == "eval" and r["phase"] == phase]
            self._info_cache = (
                len(episodes), episodes[-1] if episodes else None,
                float(np.mean(episodes[-10:])) if episodes else None, evals[-1] if evals else None,
            )
            self._info_rows = len(self.metrics)
        episodes, last, mean, last_eval = self._info_cache
        return StepInfo(self.agent.steps, target, episodes, last, mean, last_eval)


def eval_summary(returns: list[float]) -> dict[str, float]:
    """Mean, std, min and max of evaluation returns."""
    arr = np.asarray(returns, dtype=float)
    return {"mean": float(arr.mean()), "std": float(arr.std()), "min": float(arr.min()),
            "max": float(arr.max()), "episodes": len(returns)} if len(arr) else {"mean": math.nan}
