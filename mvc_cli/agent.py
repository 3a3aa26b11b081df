"""`mvc train`, `mvc transfer`, `mvc eval` and `mvc demo`: the MVC agent's commands."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from mvc_cli.common import (
    _DEVICE_HELP,
    _SET_HELP,
    _TARGET_RULE,
    _THREADS_HELP,
    _UPDATE_THREADS_HELP,
    _VARIANT_HELP,
    _XI_HELP,
    SEED_MAX,
    _agent_env,
    _check_out,
    _check_positive,
    _check_resumed,
    _check_schedule,
    _check_writable,
    _command_line,
    _config,
    _finish,
    _kwargs,
    _learn_with_progress,
    _load_model,
    _locked,
    _resume_command,
    _torch_setup,
    _warn_without_buffer,
    command,
    console,
    err_console,
    fail,
    target_env_id,
)


@command()
def train(
    env_id: Annotated[str, typer.Option("--env", help="Env id, e.g. PendulumXi-v0 or Pendulum-v1.")],
    steps: Annotated[int, typer.Option(help="Env steps to train (the total, also when resuming).")],
    out: Annotated[Path, typer.Option(help="Run directory for the checkpoint and metrics.csv.")],
    xi: Annotated[list[str] | None, typer.Option(help=_XI_HELP)] = None,
    variant: Annotated[str | None, typer.Option(help=_VARIANT_HELP)] = None,
    seed: Annotated[int | None, typer.Option(
        min=0, max=SEED_MAX, show_default="0", help="Random seed of the run.")] = None,
    config: Annotated[str | None, typer.Option(
        show_default="the env's task preset (presets/<task>.yaml), else the paper's values",
        help="Preset name (paper, pendulum-short, halfcheetah, ...) or a YAML file (its base: key "
             "names the preset it starts from).")] = None,
    set_: Annotated[list[str] | None, typer.Option("--set", metavar="FIELD=VALUE", help=_SET_HELP)] = None,
    device: Annotated[str, typer.Option(help=_DEVICE_HELP)] = "cpu",
    eval_every: Annotated[int, typer.Option(
        help="Evaluate every N steps (0: at the start and the end only; -1: never).")] = 5000,
    eval_episodes: Annotated[int, typer.Option(help="Episodes per evaluation.")] = 10,
    checkpoint_every: Annotated[int, typer.Option(
        help="Also save a checkpoint at the first episode end after every N steps (one is "
             "saved after every evaluation anyway; 0: only then).")] = 0,
    save_buffer: Annotated[bool, typer.Option("--save-buffer", help="Also save the replay buffer.")] = False,
    resume: Annotated[bool, typer.Option("--resume", help="Continue the run saved in --out.")] = False,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Replace a run already in --out.")] = False,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
    update_threads: Annotated[int, typer.Option(help=_UPDATE_THREADS_HELP)] = 2,
) -> None:
    """Train MVC from scratch on an env (Algorithm 1) and save a checkpoint directory."""
    _check_schedule(steps, eval_every, eval_episodes)
    _check_writable("--out", out)
    from mvc_agent import MVC
    from mvc_agent.agent import resolve_device
    from mvc_agent.config import preset_for

    _torch_setup(threads, update_threads)
    env, eval_env = _agent_env(env_id, variant, xi), _agent_env(env_id, variant, xi)
    if config is None and not resume:
        config = preset_for(env.spec.id)
        console.print(f"config: the {config} preset for {env.spec.id} (--config picks another)"
                      if config else f"config: the paper's values (no preset for {env.spec.id})")
    try:
        resolve_device(device)
        cfg = _config(config, set_)
    except ValueError as exc:
        fail(str(exc))
    with _locked(out, _command_line()):
        _check_out(out, resume, overwrite)  # under the lock: no other writer can start a run there
        if resume:
            model = _load_model(out, env, device, update_threads)
            _check_resumed(model, out, env, "train", seed, cfg if config is not None or set_ else None)
        else:
            try:
                model = MVC(env, seed=0 if seed is None else seed, config=cfg, device=device,
                            save_replay=save_buffer, update_threads=update_threads)
            except ValueError as exc:
                fail(str(exc))
        if resume:
            _warn_without_buffer(model, out)
        model.save_replay = model.save_replay or save_buffer
        _learn_with_progress(model, steps, eval_env, eval_every, eval_episodes, f"train {env.spec.id}",
                             logdir=out / "tensorboard", out=out, checkpoint_every=checkpoint_every)
        _finish(model, out, _resume_command("train"))


@command()
def transfer(
    checkpoint: Annotated[Path, typer.Argument(help="Checkpoint directory of the source run.")],
    steps: Annotated[int, typer.Option(help="Fine-tuning env steps on the target.")],
    out: Annotated[Path, typer.Option(help="Run directory for the fine-tuned checkpoint.")],
    env_id: Annotated[str | None, typer.Option(
        "--env", show_default="the checkpoint's source env, with --variant / --xi",
        help="Target env id.")] = None,
    xi: Annotated[list[str] | None, typer.Option(help=_XI_HELP)] = None,
    variant: Annotated[str | None, typer.Option(help=_VARIANT_HELP)] = None,
    seed: Annotated[int | None, typer.Option(
        min=0, max=SEED_MAX, show_default="the checkpoint's", help="Random seed.")] = None,
    device: Annotated[str, typer.Option(help=_DEVICE_HELP)] = "cpu",
    eval_every: Annotated[int, typer.Option(
        help="Evaluate every N steps, step 0 (zero-shot) included (0: start and end only; "
             "-1: never).")] = 1000,
    eval_episodes: Annotated[int, typer.Option(help="Episodes per evaluation.")] = 10,
    checkpoint_every: Annotated[int, typer.Option(
        help="Also save a checkpoint at the first episode end after every N steps (one is "
             "saved after every evaluation anyway; 0: only then).")] = 0,
    save_buffer: Annotated[bool, typer.Option("--save-buffer", help="Also save the replay buffer.")] = False,
    keep_buffer: Annotated[bool, typer.Option(
        "--keep-buffer", help="Fine-tune with the checkpoint's replay buffer (saved with "
        "--save-buffer) instead of an empty one.")] = False,
    set_: Annotated[list[str] | None, typer.Option(
        "--set", metavar="FIELD=VALUE", help=_SET_HELP + " Only the planner's and the value "
        "update's fields can change on a trained agent.")] = None,
    resume: Annotated[bool, typer.Option(
        "--resume", help="Continue the transfer run saved in --out.")] = False,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Replace a run already in --out.")] = False,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
    update_threads: Annotated[int, typer.Option(help=_UPDATE_THREADS_HELP)] = 2,
) -> None:
    """Fine-tune a checkpoint on a target env: empty replay buffer (or the source's, with
    --keep-buffer), fresh noise, k = transfer_k.

    The target: ENV_ID if given; otherwise --variant and --xi apply to the env the run started
    from (for a checkpoint that is itself a transfer, its source env). One of them is needed.
    """
    _check_schedule(steps, eval_every, eval_episodes)
    from mvc_agent.agent import resolve_device
    from mvc_agent.checkpoint import CheckpointError, read_manifest

    try:
        manifest = read_manifest(checkpoint)
        resolve_device(device)
    except (CheckpointError, ValueError) as exc:
        fail(str(exc))
    if keep_buffer and not resume and not manifest.get("has_replay"):
        fail(f"--keep-buffer: {checkpoint} was saved without its replay buffer; save the source "
             "with --save-buffer, or fine-tune from an empty buffer without --keep-buffer")
    target_id = target_env_id(manifest, env_id, variant, xi)
    if target_id is None:
        fail("give the target: --env ENV_ID, or --variant hard|harder (and/or --xi) of the "
             f"checkpoint's env {manifest.get('source_env_id') or manifest['env_id']}")
    _check_writable("--out", out)
    _torch_setup(threads, update_threads)
    env, eval_env = _agent_env(target_id, variant, xi), _agent_env(target_id, variant, xi)
    with _locked(out, _command_line()):
        _check_out(out, resume, overwrite)
        if resume:
            model = _load_model(out, env, device, update_threads, set_)
            _check_resumed(model, out, env, "transfer", seed)
        else:
            model = _load_model(checkpoint, env, device, update_threads, set_)
            if seed is not None:
                model.set_random_seed(seed)
            model.prepare_transfer(keep_replay=keep_buffer)
            model.save_replay = save_buffer
            # A fresh run (prepare_transfer starts the metrics afresh): its episodes count from 0.
            model.run.episodes = 0
        if resume:
            _warn_without_buffer(model, out)
        model.save_replay = model.save_replay or save_buffer
        _learn_with_progress(model, steps, eval_env, eval_every, eval_episodes,
                             f"transfer {env.spec.id}", logdir=out / "tensorboard", out=out,
                             checkpoint_every=checkpoint_every)
        _finish(model, out, _resume_command("transfer"))


@command("eval")
def eval_(
    checkpoint: Annotated[Path, typer.Argument(
        help="An MVC checkpoint directory, or a bench phase directory (or its model file).")],
    env: Annotated[str | None, typer.Option(help="Env id. " + _TARGET_RULE)] = None,
    variant: Annotated[str | None, typer.Option(help=_VARIANT_HELP)] = None,
    xi: Annotated[list[str] | None, typer.Option(help=_XI_HELP)] = None,
    agent: Annotated[str | None, typer.Option(
        show_default="the one the bench recorded beside it, else mvc",
        help="Agent spec of the checkpoint (sb3:TD3, mypkg:make, ...).")] = None,
    episodes: Annotated[int, typer.Option(
        "--eval-episodes", help="Evaluation episodes (deterministic).")] = 10,
    seed: Annotated[int, typer.Option(min=0, max=SEED_MAX, help="Seed of the evaluation episodes.")] = 0,
    device: Annotated[str, typer.Option(help=_DEVICE_HELP)] = "cpu",
    json_out: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
) -> None:
    """Evaluate a checkpoint of any agent: returns of deterministic episodes (no exploration
    noise), by the same protocol as training and the bench."""
    import json

    from rich.table import Table

    from mvc_agent.loop import eval_summary
    from mvc_bench.agents import identify_checkpoint, load_checkpoint
    from mvc_bench.protocol import evaluate
    from mvc_envs import env_xi

    _check_positive("--eval-episodes", episodes)
    _torch_setup(threads)
    try:
        found = identify_checkpoint(checkpoint, agent, env)
    except ValueError as exc:
        fail(str(exc))
    named = target_env_id({"env_id": found.env_id, "source_env_id": found.source_env_id}, env,
                          variant, xi)
    target = _agent_env(named or found.env_id, variant, xi)
    if found.is_bench and named is None:
        from mvc_bench.stats import registered_physics

        if not registered_physics(found.env_id, found.recorded_xi):
            fail(f"{checkpoint} ran on {found.env_id} with other physics than its registered "
                 f"ones (a custom suite's target): give them with --xi, or name an env with --env")
    try:
        model = load_checkpoint(found, target, seed, device)
    except ValueError as exc:
        fail(str(exc))
    from mvc_envs.evaluation import evaluation_envs

    try:
        returns = evaluate(model, evaluation_envs(target, episodes), episodes, seed)
    except KeyboardInterrupt:
        err_console.print(f"[yellow]interrupted[/]: the evaluation of {checkpoint} was stopped; "
                          "nothing was written", highlight=False)
        raise typer.Exit(code=130) from None
    summary = eval_summary(returns)
    result = {"checkpoint": str(checkpoint), "agent": "mvc" if found.spec is None else found.spec.text,
              "env_id": target.spec.id, "xi": env_xi(target), "returns": returns, **summary}
    if json_out:
        print(json.dumps(result))
        return
    physics = f" ({_kwargs(_parse_xi(xi))})" if xi else ""
    table = Table(title=f"{checkpoint} on {target.spec.id}{physics}")
    for col in ("episodes", "mean", "std", "min", "max"):
        table.add_column(col, justify="right")
    table.add_row(str(episodes), *(f"{summary[c]:.1f}" for c in ("mean", "std", "min", "max")))
    console.print(table)


def _parse_xi(xi: list[str]) -> dict:
    import mvc_envs

    return mvc_envs.parse_xi(xi)


@command()
def demo(
    steps: Annotated[int, typer.Option(help="Training steps on PendulumXi-v0.")] = 5000,
    transfer_steps: Annotated[int | None, typer.Option(
        "--target-steps", show_default="three fifths of --steps",
        help="Fine-tuning steps on PendulumXi-Harder-v0.")] = None,
    seed: Annotated[int, typer.Option(min=0, max=SEED_MAX, help="Random seed.")] = 0,
    episodes: Annotated[int, typer.Option("--eval-episodes", help="Episodes per evaluation.")] = 5,
    out: Annotated[Path | None, typer.Option(
        show_default="a temporary directory", help="Keep both checkpoints under this directory.")] = None,
    overwrite: Annotated[bool, typer.Option("--overwrite", help="Replace runs already in --out.")] = False,
    config: Annotated[str, typer.Option(help="Preset name or YAML file.")] = "pendulum",
    set_: Annotated[list[str] | None, typer.Option("--set", metavar="FIELD=VALUE", help=_SET_HELP)] = None,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
    update_threads: Annotated[int, typer.Option(help=_UPDATE_THREADS_HELP)] = 2,
) -> None:
    """Train on PendulumXi-v0, transfer to PendulumXi-Harder-v0, print zero-shot vs fine-tuned."""
    import tempfile

    from rich.table import Table

    _check_positive("--steps", steps)
    _check_positive("--eval-episodes", episodes)
    from mvc_agent.demo import default_transfer_steps, run_demo

    transfer_steps = default_transfer_steps(steps) if transfer_steps is None else transfer_steps
    _check_positive("--target-steps", transfer_steps)
    _torch_setup(threads, update_threads)

    if out is not None:
        for d in (out / "source", out / "transfer"):
            _check_out(d, False, overwrite)
    try:
        cfg = _config(config, set_)
    except ValueError as exc:
        fail(str(exc))
    root = out or Path(tempfile.mkdtemp(prefix="mvc-demo-"))
    try:
        result = run_demo(root, steps=steps, transfer_steps=transfer_steps, seed=seed,
                          episodes=episodes, config=cfg, learn=_learn_with_progress,
                          update_threads=update_threads)
    except KeyboardInterrupt:
        kept = f"; {root / 'source'} holds the trained source" if (root / "source").exists() else ""
        err_console.print(f"[yellow]interrupted[/]: the unfinished phase was not saved{kept}",
                          highlight=False)
        raise typer.Exit(code=130) from None
    table = Table(title=f"MVC on Pendulum, seed {seed}: mean return over {episodes} episodes")
    for col, justify in (("agent", "left"), ("env", "left"), ("steps", "right"), ("return", "right")):
        table.add_column(col, justify=justify)
    for agent, env_id, n, value in result.rows():
        table.add_row(agent, env_id, str(n), f"{value:.1f}")
    console.print(table)
    console.print(f"checkpoints: {result.source_dir}, {result.target_dir}", soft_wrap=True)
