"""The demo pipeline of `mvc demo`: train MVC on PendulumXi-v0, transfer to PendulumXi-Harder-v0.

    result = run_demo(Path("runs/demo"), steps=5000)
    print(result.trained, result.zero_shot, result.fine_tuned)

Four numbers, each a mean return over deterministic episodes: before and after training on the
source, then on the target before (zero-shot) and after fine-tuning. Both checkpoints are saved.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mvc_agent.config import MVCConfig, load_config
from mvc_agent.loop import MVC
from mvc_envs import make_env

SOURCE_ENV = "PendulumXi-v0"
TARGET_ENV = "PendulumXi-Harder-v0"
CONFIG = "pendulum"
"""The demo's default preset."""
STEPS = 5000
"""The demo's default training steps on the source."""


def default_transfer_steps(steps: int) -> int:
    """The demo's fine-tuning steps for ``steps`` on the source: three fifths (3000 for 5000)."""
    return steps * 3 // 5


@dataclass
class DemoResult:
    """What `run_demo` measured and where it saved the two checkpoints."""

    seed: int
    steps: int
    transfer_steps: int
    episodes: int
    untrained: float
    trained: float
    zero_shot: float
    fine_tuned: float
    source_dir: Path
    target_dir: Path

    def rows(self) -> list[tuple[str, str, int, float]]:
        """(agent, env, steps, return) for the four evaluations, in order."""
        return [("untrained", SOURCE_ENV, 0, self.untrained),
                ("trained", SOURCE_ENV, self.steps, self.trained),
                ("zero-shot", TARGET_ENV, 0, self.zero_shot),
                ("fine-tuned", TARGET_ENV, self.transfer_steps, self.fine_tuned)]


Learn = Callable[[MVC, int, Any, int, int, str], None]
"""``learn(model, steps, eval_env, eval_every, eval_episodes, label)``: runs ``model.learn``."""


def _plain_learn(model: MVC, steps: int, eval_env: Any, eval_every: int, eval_episodes: int,
                 label: str) -> None:
    model.learn(steps - model.agent.steps, reset_num_timesteps=False, eval_env=eval_env,
                eval_every=eval_every, eval_episodes=eval_episodes)


def _stop_if_interrupted(model: MVC) -> None:
    # Ctrl-C made learn return early, without its last evaluation: the phase is not the demo's.
    if model.interrupted:
        raise KeyboardInterrupt


def run_demo(root: Path, steps: int = STEPS, transfer_steps: int | None = None, seed: int = 0,
             episodes: int = 5, config: str | MVCConfig = CONFIG,
             learn: Learn | None = None, update_threads: int = 1) -> DemoResult:
    """Train on the source for ``steps``, fine-tune on the target for ``transfer_steps``
    (default ``default_transfer_steps``: three fifths of ``steps``); save ``root/source`` and
    ``root/transfer``.

    Each phase is evaluated once before and once after it (``eval_every`` = the phase's steps).
    ``learn`` runs each phase (the CLI passes one that draws a progress bar).
    ``update_threads`` is `MVC`'s (2: the same numbers in less wall time on two free cores).
    Ctrl-C (``MVC.learn`` finishes the episode) raises ``KeyboardInterrupt`` and saves nothing of
    the unfinished phase.
    """
    transfer_steps = default_transfer_steps(steps) if transfer_steps is None else transfer_steps
    for name, value in (("steps", steps), ("transfer_steps", transfer_steps),
                        ("episodes", episodes)):
        if value <= 0:
            raise ValueError(f"{name} must be a positive number, got {value}")
    root = Path(root)
    source_dir, target_dir = root / "source", root / "transfer"
    model, untrained, trained = train_source(source_dir, steps, seed, episodes, config, learn,
                                             update_threads)
    zero_shot, fine_tuned = fine_tune(model, target_dir, transfer_steps, episodes, learn)
    return DemoResult(seed=seed, steps=steps, transfer_steps=transfer_steps, episodes=episodes,
                      untrained=untrained, trained=trained, zero_shot=zero_shot,
                      fine_tuned=fine_tuned, source_dir=source_dir, target_dir=target_dir)


def train_source(source_dir: Path, steps: int, seed: int = 0, episodes: int = 5,
                 config: str | MVCConfig = CONFIG, learn: Learn | None = None,
                 update_threads: int = 1) -> tuple[MVC, float, float]:
    """The demo's first phase: train on the source for ``steps``, save ``source_dir``; returns
    the model and its evaluations before and after (untrained, trained)."""
    cfg = load_config(config) if not isinstance(config, MVCConfig) else config.validate()
    learn = learn or _plain_learn
    model = MVC(make_env(SOURCE_ENV), seed=seed, config=cfg, update_threads=update_threads)
    learn(model, steps, make_env(SOURCE_ENV), steps, episodes, f"train {SOURCE_ENV}")
    _stop_if_interrupted(model)
    model.save(source_dir)
    return model, model.metrics[0]["eval_mean"], model.metrics[-1]["eval_mean"]


def fine_tune(model: MVC, target_dir: Path, transfer_steps: int, episodes: int,
              learn: Learn | None = None) -> tuple[float, float]:
    """The demo's second phase on a trained `model`: transfer to the target, fine-tune for
    ``transfer_steps``, save ``target_dir``; returns (zero-shot, fine-tuned)."""
    learn = learn or _plain_learn
    model.set_env(make_env(TARGET_ENV), transfer=True)
    model.run.metrics, model.run.episodes = [], 0  # the source's episodes stay in its checkpoint
    learn(model, transfer_steps, make_env(TARGET_ENV), transfer_steps, episodes,
          f"transfer {TARGET_ENV}")
    _stop_if_interrupted(model)
    model.save(target_dir)
    return model.metrics[0]["eval_mean"], model.metrics[-1]["eval_mean"]
