"""The `mvc` command line: thin Typer commands over `mvc_envs` and `mvc_agent`.

Each command parses and validates its input, calls library code, and prints with rich.
A user mistake ends in one red line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer
from rich.console import Console

app = typer.Typer(
    name="mvc",
    help="Perturbable-physics environments and the MVC agent: train, transfer, evaluate, benchmark.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()
err_console = Console(stderr=True)


def fail(message: str) -> NoReturn:
    """Print one clear error line to stderr and exit with code 2 (a user mistake)."""
    err_console.print(f"[bold red]error:[/] {message}", highlight=False)
    raise typer.Exit(code=2)


# --- environments -----------------------------------------------------------------------------


def _summary(value: object, default: object = None) -> str:
    """A resolved parameter value in a few words: one number if all entries agree, the range of
    a mapping of more than three entries, and (with ``default``) only the entries that differ.
    `mvc envs --json` lists every element."""
    if isinstance(value, dict):
        if isinstance(default, dict):
            value = {k: v for k, v in value.items() if default.get(k) != v} or value
        values = set(value.values())
        if len(values) == 1:
            n = len(value)
            each = "" if n == 1 else f" (each of {n})" if n > 3 else f" (each of {', '.join(value)})"
            return f"{_num(next(iter(values)))}{each}" if n > 1 else (
                f"{next(iter(value))} {_num(next(iter(values)))}")
        if len(value) > 3 and all(isinstance(v, (int, float)) for v in values):
            total = sum(value.values())
            return f"{_num(min(values))} to {_num(max(values))} ({len(value)} entries, total {_num(total)})"
        return ", ".join(f"{k} {_num(v)}" for k, v in value.items())
    if isinstance(value, list):
        return "[" + ", ".join(_num(v) for v in value) + "]"
    return _num(value)


def _num(v: object) -> str:
    return f"{v:.6g}" if isinstance(v, float) else str(v)


@app.command()
def envs(
    env_id: str = typer.Argument(None, help="Show one env (base or variant id); default: all."),
    xi: list[str] = typer.Option(
        None, "--xi", help="Physics keyword for ENV_ID, e.g. mass=2 or damping.bthigh=12."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON instead of tables."),
) -> None:
    """List the Xi envs: every id, its physics parameters, their meaning, units and defaults."""
    import json

    import gymnasium as gym
    from rich.table import Table

    import mvc_envs
    from mvc_envs.catalog import describe, variants

    if xi and not env_id:
        fail("--xi needs an ENV_ID")
    try:
        request = mvc_envs.parse_xi(xi or [])
        ids = [env_id] if env_id else list(mvc_envs.ENVS)
        infos = [describe(i, request) for i in ids]
    except ValueError as exc:
        fail(str(exc))
    except gym.error.Error as exc:  # unknown id
        fail(str(exc).splitlines()[0])
    if json_out:
        print(json.dumps([
            {"id": i.env_id, "base": i.base_id, "reference": i.reference_id, "kwargs": i.kwargs,
             "xi": {p.name: p.value for p in i.parameters},
             "default_xi": {p.name: p.default for p in i.parameters}} for i in infos
        ], indent=2))
        return
    for info in infos:
        if info.env_id == info.base_id and not info.kwargs:
            what = f"reproduces {info.reference_id} at default physics"
        else:
            what = f"{info.base_id} with {_kwargs(info.kwargs)}"
        table = Table(title=f"[bold]{info.env_id}[/]  ({what})", title_justify="left")
        for col in ("parameter", "scalar form", "unit", "default"):
            table.add_column(col, overflow="fold")
        changed = info.kwargs != {}
        if changed:
            table.add_column("this env", style="bold yellow", overflow="fold")
        for p in info.parameters:
            row = [p.name, p.scalar, p.unit, _summary(p.default)]
            if changed:
                row.append(_summary(p.value, p.default) if p.value != p.default else "=")
            table.add_row(*row)
        console.print(table)
        for param, reason in info.refused.items():
            console.print(f"  refused: [red]{param}[/] ({reason})")
        if not env_id:
            for vid, kwargs in variants(info.base_id).items():
                console.print(f"  variant [cyan]{vid}[/]: {_kwargs(kwargs)}")
        console.print()


@app.command()
def suite(
    name: str = typer.Argument("table2", help="A shipped suite name or the path of a suite YAML file."),
) -> None:
    """Show a transfer suite (default: the paper's Table 2) as read from its file."""
    from rich.table import Table

    from mvc_envs import suites

    try:
        data = suites.load(name)
    except ValueError as exc:
        fail(str(exc))
    title = f"suite [bold]{data.name}[/]: {data.description}"
    table = Table(title=title, title_justify="left")
    # One row per (env, target), so that env ids stay whole and the physics wrap at 80 columns.
    table.add_column("env", min_width=min(30, max(len(t) for t in data.tasks)), overflow="fold")
    table.add_column("target")
    table.add_column("physics", overflow="fold")
    for task in data.tasks.values():
        rows = [("source", _kwargs(task.source) or "defaults"),
                *((v, _kwargs(xi)) for v, xi in task.targets.items())]
        for i, (target, physics) in enumerate(rows):
            table.add_row(task.env_id if i == 0 else "", target, physics,
                          end_section=i == len(rows) - 1)
    console.print(table)
    _print_changes(data)


def _print_changes(data: Any) -> None:
    """Each target's changes to the model, default -> target, as read back from both models."""
    from mvc_envs.catalog import changes

    console.print("What each target changes in the model (default -> target, read back from it):")
    for task in data.tasks.values():
        try:
            source = changes(task.env_id, task.source)
            lines = {v: changes(task.env_id, task.xi(v)) for v in task.targets}
        except ValueError:  # a registered id that is not an mvc_envs env: its keywords say it all
            continue
        console.print(f"  [bold]{task.env_id}[/]", highlight=False)
        for name, diff in {**({"source": source} if task.source else {}), **lines}.items():
            text = ", ".join(f"{k} {_summary(a)} -> {_summary(b)}" for k, (a, b) in diff.items())
            console.print(f"    {name}: {text or 'no change'}", highlight=False)


def _kwargs(xi: dict) -> str:
    import mvc_envs

    return ", ".join(f"{k}={_num(v) if not isinstance(v, list) else _summary(v)}"
                     for k, v in mvc_envs.flatten_xi(xi).items())


# --- agent: train / transfer / eval / demo ------------------------------------------------------

_XI_HELP = ("Physics parameter NAME=VALUE or NAME.ELEMENT=VALUE, e.g. mass=2 or damping.bthigh=12 "
            "(repeatable).")
_VARIANT_HELP = ("Variant of the env, a target of its suite: hard or harder (Table 2, dmc/ ids), "
                 "gravity_half, friction_double, ... (the shift suite); a wrong name lists the valid ones.")
SEED_MAX = 2**32 - 1
"""The largest seed the commands take (numpy's and torch's generators take any seed in 0 .. SEED_MAX)."""
_DEVICE_HELP = "Where the networks run: auto (CUDA if available), cpu or cuda."
_THREADS_HELP = "CPU threads for torch (1 is fastest for these network sizes on a busy machine)."
_UPDATE_THREADS_HELP = ("2: each step's value and model updates run side by side on two threads, "
                        "with the same numbers as 1 to the bit and in less time on two free cores; "
                        "1: one after the other.")


def _torch_setup(threads: int, update_threads: int = 1) -> None:
    """The run settings (threads, denormal flushing) every command applies before a network runs,
    after checking --update-threads (MVC's own setting, applied where the model is made)."""
    if update_threads not in (1, 2):
        fail(f"--update-threads must be 1 or 2, got {update_threads}")
    from mvc_bench.runtime import apply_run_settings

    if threads <= 0:
        fail(f"--threads must be a positive number, got {threads}")
    apply_run_settings(threads)


def _agent_env(env_id: str, variant: str | None, xi: list[str] | None) -> Any:
    """Make the env a command acts on, turning bad ids, variants and parameters into fail()."""
    import gymnasium as gym

    from mvc_agent import make_env

    try:
        import mvc_envs

        params = mvc_envs.parse_xi(xi or [])
    except ImportError:
        if xi:
            fail("--xi needs the mvc_envs package, which is not importable")
        params = {}
    except ValueError as exc:
        fail(str(exc))
    if env_id not in gym.registry:
        fail(f"unknown env id {env_id!r}; `mvc envs` lists the Xi ids (any registered Gymnasium "
             "id works too)")
    try:
        env = make_env(env_id, variant, params)
    except (ValueError, gym.error.Error) as exc:
        fail(str(exc))
    return env


_TARGET_RULE = ("Which env: ENV_ID if given; otherwise --variant and --xi apply to the env the run "
                "started from (a transfer checkpoint's source env); with neither, the checkpoint's "
                "own env (eval only: transfer needs a target).")


def target_env_id(manifest: dict, env_id: str | None, variant: str | None,
                  xi: list[str] | None) -> str | None:
    """The one rule `transfer` and `eval` pick their env by (`_TARGET_RULE`): ``None`` when
    nothing names a target (the checkpoint's own env is then the answer for eval only)."""
    if env_id is not None:
        return env_id
    if variant is not None or xi:
        return manifest.get("source_env_id") or manifest["env_id"]
    return None


def _check_positive(name: str, value: int) -> None:
    if value <= 0:
        fail(f"{name} must be a positive number, got {value}")


def _check_schedule(steps: int, eval_every: int, eval_episodes: int) -> None:
    _check_positive("--steps", steps)
    _check_positive("--eval-episodes", eval_episodes)


def _check_writable(flag: str, path: Path, directory: bool = True) -> None:
    """Fail now, before any work, where ``path`` (a directory, or with ``directory=False`` a
    file) could not be written later: a file where a directory should be or the reverse, or a
    first existing ancestor that is a file or not writable."""
    import os

    if path.exists() and path.is_dir() != directory:
        fail(f"{flag} {path} is {'a file, not a directory' if directory else 'a directory, not a file'}")
    ancestor = path if path.exists() else path.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        fail(f"{flag} {path}: {ancestor} is a file, so {path} cannot be created")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        fail(f"{flag} {path}: {ancestor} is not writable")


def _check_out(out: Path, resume: bool, overwrite: bool) -> None:
    """Refuse to replace an existing run unless --overwrite; --resume needs one."""
    from mvc_agent.checkpoint import is_checkpoint

    _check_writable("--out", out)
    if resume:
        if not is_checkpoint(out):
            fail(f"--resume: {out} holds no checkpoint to resume from")
        return
    if is_checkpoint(out) and not overwrite:
        fail(f"{out} already holds a run; pass --resume to continue it or --overwrite to replace it")


RESUME_HINTS = {"physics": "; drop --xi and --variant, or name the run's own",
                "seed": "; drop --seed", "config": "; drop --config"}


def _check_resumed(model: Any, out: Path, env: Any, phase: str, seed: int | None = None,
                   config: Any = None) -> None:
    """--resume continues the run in ``out`` as it was: the same phase, env, physics, seed and
    config (`MVC.resume_mismatch`). Naming others is refused (the command that printed "Resume
    with" names the same)."""
    mismatch = model.resume_mismatch(env, phase, seed, config)
    if mismatch is not None:
        field, what = mismatch
        fail(f"--resume: {out} {what}{RESUME_HINTS.get(field, '')}")


def _warn_without_buffer(model: Any, out: Path) -> None:
    if not model.save_replay:
        err_console.print(f"[yellow]note:[/] {out} was saved without its replay buffer "
                          "(--save-buffer): the run goes on from an empty one, so it will not "
                          "repeat an uninterrupted run", highlight=False)


def _load_model(path: Path, env: Any, device: str, update_threads: int = 1) -> Any:
    from mvc_agent import MVC, CheckpointError

    try:
        return MVC.load(path, env=env, device=device, update_threads=update_threads)
    except (CheckpointError, ValueError) as exc:
        fail(str(exc))


def _learn_with_progress(model: Any, steps: int, eval_env: Any, eval_every: int,
                         eval_episodes: int, label: str, logdir: Path | None = None) -> None:
    """Run model.learn to `steps` phase steps under a live progress display; with `logdir`,
    every new episode and evaluation also goes to TensorBoard there."""
    from mvc_bench.progress import LiveProgress
    from mvc_bench.tblog import ScalarLog, log_metrics

    remaining = steps - model.agent.steps
    if eval_every == 0:  # --eval-every 0: at the start and the end of the phase only
        eval_every = steps
    elif eval_every < 0:  # as RL Zoo's --eval-freq -1: no evaluation
        eval_every = 0
    if remaining <= 0:
        console.print(f"{label}: already at {model.agent.steps} of {steps} steps; nothing to do")
        return
    done0 = model.agent.steps
    console.print(f"{label}: steps {done0} -> {steps}; Ctrl-C finishes the episode and saves",
                  highlight=False)

    def fmt(x: float | None) -> str:
        return "-" if x is None else f"{x:.1f}"

    logged = len(model.metrics)
    # A phase that starts at step 0 (a new run, or --overwrite) starts its log afresh; a resumed
    # one goes on in it.
    with LiveProgress(console) as live, ScalarLog(logdir, fresh=done0 == 0) as log:
        task = live.add(label, total=steps, done=done0)

        def callback(info: Any) -> None:
            nonlocal logged
            if len(model.metrics) > logged:
                log_metrics(log, model.metrics[logged:])
                logged = len(model.metrics)
            if info.step % 10 == 0 or info.step == info.target:
                live.update(task, done=info.step, note=(
                    f"return last {fmt(info.last_return)} mean {fmt(info.mean_return)}, "
                    f"eval {fmt(info.last_eval)}"))

        model.learn(remaining, callback=callback, reset_num_timesteps=False,
                    eval_env=eval_env, eval_every=eval_every, eval_episodes=eval_episodes)
        log_metrics(log, model.metrics[logged:])  # the evaluation after the last step


def _print_command(command: str) -> None:
    """A command to paste, on one line of its own on stderr, never wrapped to the terminal."""
    err_console.print(f"  {command}", highlight=False, soft_wrap=True, markup=False)


def _resume_command(name: str) -> str:
    """This command line as typed, with --resume added (once)."""
    import shlex
    import sys

    args = sys.argv[2:]
    return shlex.join(["mvc", name, *args, *([] if "--resume" in args else ["--resume"])])


def _finish(model: Any, out: Path, resume_command: str) -> None:
    if model.interrupted:
        # Resuming exactly needs the replay buffer, whatever --save-buffer said.
        model.save_replay = True
    model.save(out)
    if model.interrupted:
        err_console.print(f"[yellow]interrupted[/] at step {model.agent.steps}; checkpoint saved "
                          f"in {out}. Resume with:", highlight=False)
        _print_command(resume_command)
        raise typer.Exit(code=130)
    evals = [r for r in model.metrics if r["kind"] == "eval" and r["phase"] == model.agent.phase]
    last = f"; last evaluation {evals[-1]['eval_mean']:.1f}" if evals else ""
    console.print(f"saved {out} at step {model.agent.steps}{last}")


@app.command()
def train(
    env_id: Annotated[str, typer.Argument(help="Env id, e.g. PendulumXi-v0 or Pendulum-v1.")],
    steps: Annotated[int, typer.Option(help="Env steps to train (the total, also when resuming).")],
    out: Annotated[Path, typer.Option(help="Run directory for the checkpoint and metrics.csv.")],
    xi: Annotated[list[str] | None, typer.Option(help=_XI_HELP)] = None,
    variant: Annotated[str | None, typer.Option(help=_VARIANT_HELP)] = None,
    seed: Annotated[int | None, typer.Option(
        min=0, max=SEED_MAX, help="Random seed of the run (default 0).")] = None,
    config: Annotated[str | None, typer.Option(
        help="Preset name (paper, pendulum-short, halfcheetah, ...) or a YAML file; default: the "
             "env's task preset (presets/<task>.yaml) if there is one, else the paper's values.")] = None,
    device: Annotated[str, typer.Option(help=_DEVICE_HELP)] = "cpu",
    eval_every: Annotated[int, typer.Option(
        help="Evaluate every N steps (0: at the start and the end only; -1: never).")] = 5000,
    eval_episodes: Annotated[int, typer.Option(help="Episodes per evaluation.")] = 10,
    save_buffer: Annotated[bool, typer.Option("--save-buffer", help="Also save the replay buffer.")] = False,
    resume: Annotated[bool, typer.Option("--resume", help="Continue the run saved in --out.")] = False,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Replace a run already in --out.")] = False,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
    update_threads: Annotated[int, typer.Option(help=_UPDATE_THREADS_HELP)] = 2,
) -> None:
    """Train MVC from scratch on an env (Algorithm 1) and save a checkpoint directory."""
    _check_schedule(steps, eval_every, eval_episodes)
    _check_out(out, resume, overwrite)
    from mvc_agent import MVC, load_config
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
        cfg = load_config(config)
    except ValueError as exc:
        fail(str(exc))
    if resume:
        model = _load_model(out, env, device, update_threads)
        _check_resumed(model, out, env, "train", seed, cfg if config is not None else None)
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
                         logdir=out / "tensorboard")
    _finish(model, out, _resume_command("train"))


@app.command()
def transfer(
    checkpoint: Annotated[Path, typer.Argument(help="Checkpoint directory of the source run.")],
    steps: Annotated[int, typer.Option(help="Fine-tuning env steps on the target.")],
    out: Annotated[Path, typer.Option(help="Run directory for the fine-tuned checkpoint.")],
    env_id: Annotated[str | None, typer.Argument(
        help="Target env id; default: the checkpoint's source env, with --variant / --xi.")] = None,
    xi: Annotated[list[str] | None, typer.Option(help=_XI_HELP)] = None,
    variant: Annotated[str | None, typer.Option(help=_VARIANT_HELP)] = None,
    seed: Annotated[int | None, typer.Option(
        min=0, max=SEED_MAX, help="Random seed; default: the checkpoint's.")] = None,
    device: Annotated[str, typer.Option(help=_DEVICE_HELP)] = "cpu",
    eval_every: Annotated[int, typer.Option(
        help="Evaluate every N steps, step 0 (zero-shot) included (0: start and end only; "
             "-1: never).")] = 1000,
    eval_episodes: Annotated[int, typer.Option(help="Episodes per evaluation.")] = 10,
    save_buffer: Annotated[bool, typer.Option("--save-buffer", help="Also save the replay buffer.")] = False,
    keep_buffer: Annotated[bool, typer.Option(
        "--keep-buffer", help="Fine-tune with the checkpoint's replay buffer (saved with "
        "--save-buffer) instead of an empty one.")] = False,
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
        fail("give the target: an ENV_ID, or --variant hard|harder (and/or --xi) of the "
             f"checkpoint's env {manifest.get('source_env_id') or manifest['env_id']}")
    _check_out(out, resume, overwrite)
    _torch_setup(threads, update_threads)
    env, eval_env = _agent_env(target_id, variant, xi), _agent_env(target_id, variant, xi)
    if resume:
        model = _load_model(out, env, device, update_threads)
        _check_resumed(model, out, env, "transfer", seed)
    else:
        model = _load_model(checkpoint, env, device, update_threads)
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
                         f"transfer {env.spec.id}", logdir=out / "tensorboard")
    _finish(model, out, _resume_command("transfer"))


@app.command("eval")
def eval_(
    checkpoint: Annotated[Path, typer.Argument(
        help="An MVC checkpoint directory, or a bench phase directory (or its model file).")],
    env: Annotated[str | None, typer.Option(help="Env id. " + _TARGET_RULE)] = None,
    variant: Annotated[str | None, typer.Option(help=_VARIANT_HELP)] = None,
    xi: Annotated[list[str] | None, typer.Option(help=_XI_HELP)] = None,
    agent: Annotated[str | None, typer.Option(
        help="Agent spec of the checkpoint (sb3:TD3, mypkg:make, ...); default: the one the "
             "bench recorded beside it, else mvc.")] = None,
    episodes: Annotated[int, typer.Option(help="Evaluation episodes (deterministic).")] = 10,
    seed: Annotated[int, typer.Option(min=0, max=SEED_MAX, help="Seed of the evaluation episodes.")] = 0,
    device: Annotated[str, typer.Option(help=_DEVICE_HELP)] = "cpu",
    json_out: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
) -> None:
    """Evaluate a checkpoint of any agent: returns of deterministic episodes (no exploration
    noise), by the same protocol as training and the bench."""
    import json

    from rich.table import Table

    from mvc_agent.loop import env_xi, eval_summary
    from mvc_bench import store
    from mvc_bench.agents import load_agent, parse_agent_spec
    from mvc_bench.protocol import evaluate

    _check_positive("--episodes", episodes)
    _torch_setup(threads)
    try:
        phase = store.find_phase(checkpoint)
        if phase is not None:  # a bench checkpoint: its spec and envs are recorded beside it
            phase_dir, metrics, start = phase
            manifest = {"env_id": metrics["env_id"], "source_env_id": start}
            spec = parse_agent_spec(agent or metrics["agent"]["spec"], metrics["agent"]["kwargs"])
            model_path = phase_dir / store.CHECKPOINT
        elif agent not in (None, "mvc"):
            spec = parse_agent_spec(agent)
            if env is None:
                fail(f"{checkpoint} has no bench record beside it: give its env with --env")
            manifest, model_path = {"env_id": env}, checkpoint
        else:
            spec = None
    except ValueError as exc:
        fail(str(exc))
    if spec is None:  # an MVC checkpoint directory of train / transfer
        from mvc_agent.checkpoint import CheckpointError, read_manifest

        try:
            manifest = read_manifest(checkpoint)
        except CheckpointError as exc:
            fail(str(exc))
    named = target_env_id(manifest, env, variant, xi)
    target = _agent_env(named or manifest["env_id"], variant, xi)
    if phase is not None and named is None:
        from mvc_bench.stats import registered_physics

        if not registered_physics(manifest["env_id"], metrics.get("xi")):
            fail(f"{checkpoint} ran on {manifest['env_id']} with other physics than its registered "
                 f"ones (a custom suite's target): give them with --xi, or name an env with --env")
    if spec is None:
        model = _load_model(checkpoint, target, device)
    else:
        try:
            model = load_agent(spec, str(model_path), target, seed)
        except Exception as exc:  # a third-party load can fail in any way; say which file
            fail(f"cannot load {checkpoint} as {spec.text}: {' '.join(str(exc).split())}")
    from mvc_envs.evaluation import evaluation_envs

    returns = evaluate(model, evaluation_envs(target, episodes), episodes, seed)
    summary = eval_summary(returns)
    result = {"checkpoint": str(checkpoint), "agent": "mvc" if spec is None else spec.text,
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


@app.command()
def demo(
    steps: Annotated[int, typer.Option(help="Training steps on PendulumXi-v0.")] = 5000,
    transfer_steps: Annotated[int | None, typer.Option(
        help="Fine-tuning steps on PendulumXi-Harder-v0; default: three fifths of --steps.")] = None,
    seed: Annotated[int, typer.Option(min=0, max=SEED_MAX, help="Random seed.")] = 0,
    episodes: Annotated[int, typer.Option(help="Episodes per evaluation.")] = 5,
    out: Annotated[Path | None, typer.Option(
        help="Keep both checkpoints under this directory (default: a temporary one).")] = None,
    overwrite: Annotated[bool, typer.Option("--overwrite", help="Replace runs already in --out.")] = False,
    config: Annotated[str, typer.Option(help="Preset name or YAML file.")] = "pendulum",
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
    update_threads: Annotated[int, typer.Option(help=_UPDATE_THREADS_HELP)] = 2,
) -> None:
    """Train on PendulumXi-v0, transfer to PendulumXi-Harder-v0, print zero-shot vs fine-tuned."""
    import tempfile

    from rich.table import Table

    _check_positive("--steps", steps)
    _check_positive("--episodes", episodes)
    from mvc_agent.demo import default_transfer_steps, run_demo

    transfer_steps = default_transfer_steps(steps) if transfer_steps is None else transfer_steps
    _check_positive("--transfer-steps", transfer_steps)
    _torch_setup(threads, update_threads)
    from mvc_agent import load_config

    if out is not None:
        for d in (out / "source", out / "transfer"):
            _check_out(d, False, overwrite)
    try:
        cfg = load_config(config)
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


# --- benchmark: bench / plot / report -----------------------------------------------------------


@app.command()
def bench(
    agent: Annotated[list[str], typer.Option(
        "--agent", metavar="SPEC",
        help="Repeatable: mvc, sb3:TD3, sb3-contrib:TRPO, mypkg.agents:make_agent.")],
    out: Annotated[Path, typer.Option("--out", metavar="DIR",
                                      help="Results directory (resumed if it exists).")],
    suite: Annotated[str, typer.Option(help="Suite name or suite YAML file.")] = "table2",
    env: Annotated[list[str] | None, typer.Option(
        "--env", metavar="ENV_ID", help="Repeatable env id of the suite (default: all).")] = None,
    variant: Annotated[list[str] | None, typer.Option(
        "--variant", metavar="NAME", help="Repeatable target of the task (default: all).")] = None,
    seeds: Annotated[int, typer.Option(help="Number of seeds: 0 .. seeds-1.")] = 3,
    source_steps: Annotated[int, typer.Option(help="Training steps on the source.")] = 20_000,
    target_steps: Annotated[int, typer.Option(help="Fine-tuning steps per target.")] = 20_000,
    eval_every: Annotated[int | None, typer.Option(
        help="Evaluate every this many steps (default: target steps / 10).")] = None,
    eval_episodes: Annotated[int, typer.Option(help="Episodes per evaluation.")] = 10,
    agent_config: Annotated[Path | None, typer.Option(
        help="YAML file: agent spec -> constructor keywords.")] = None,
    source_from: Annotated[Path | None, typer.Option(
        help="Results directory whose source checkpoints to start from.")] = None,
    keep_replay_buffer: Annotated[bool, typer.Option(
        "--keep-replay-buffer",
        help="Carry the source replay buffer to the targets.")] = False,
    backend: Annotated[str, typer.Option(help="local or ray.")] = "local",
    ray_address: Annotated[str | None, typer.Option(
        help="Join a Ray cluster: auto or HOST:PORT (implies --backend ray).")] = None,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP + " Per run, on every worker.")] = 1,
) -> None:
    """Run the transfer benchmark: train on the source, fine-tune on each target, evaluate."""
    from mvc_bench.agents import load_agent_config
    from mvc_bench.protocol import ProtocolConfig, plan_suite_bench, run_bench

    if ray_address is not None:
        backend = "ray"
    if backend not in ("local", "ray"):
        fail(f"--backend must be local or ray, not {backend!r}")
    if seeds < 1:
        fail(f"--seeds must be at least 1, got {seeds}")
    _check_positive("--target-steps", target_steps)
    _check_positive("--eval-episodes", eval_episodes)
    if eval_every is not None:
        _check_positive("--eval-every", eval_every)
    _check_writable("--out", out)
    _torch_setup(threads)
    if source_from is None and source_steps < 1:
        fail(f"--source-steps must be positive, got {source_steps}")
    try:
        config = ProtocolConfig(
            source_steps=0 if source_from is not None else source_steps,
            target_steps=target_steps,
            eval_every=eval_every if eval_every is not None else max(1, target_steps // 10),
            eval_episodes=eval_episodes,
            keep_replay_buffer=keep_replay_buffer,
            torch_threads=threads,
        )
        runs = plan_suite_bench(
            suite, env or [], agent, list(range(seeds)), config, variants=variant,
            agent_config=load_agent_config(None if agent_config is None else str(agent_config)),
            source_from=source_from,
        )
    except ValueError as exc:
        fail(str(exc))

    import shlex
    import sys

    from mvc_bench.progress import LiveProgress
    from mvc_bench.store import finished_phases

    total = sum(config.source_steps + config.target_steps * len(run.variants) for run in runs)
    with LiveProgress(console) as live:
        overall = live.add(f"bench {out}: {len(runs)} runs", total=total)
        current: dict[str, int] = {}
        finished: list[int] = [0]  # steps of the phases done, this call or before

        def progress(event: Any) -> None:
            label = (f"{event.env_id} · {event.agent} · seed {event.seed} · {event.phase} "
                     f"({event.phase_index + 1}/{event.phases})")
            if event.status in ("finished", "reused"):
                if "id" in current:
                    live.remove(current.pop("id"))
                finished[0] += event.total
                if event.status == "reused":
                    live.update(overall, skip=event.total)
                else:
                    live.update(overall, done=finished[0])
                return
            if "id" not in current:
                current["id"] = live.add(label, total=max(event.total, 1), done=event.done)
            live.update(current["id"], done=event.done, note=event.status)
            live.update(overall, done=finished[0] + event.done)

        def done(outcome: Any) -> None:
            rec = outcome.record
            order = ["source", *sorted(set(rec["phases"]) - {"source"})]
            scores = ", ".join(f"{p} {rec['phases'][p]['final_return']:.1f}" for p in order)
            console.print(f"done: {rec['env_id']} · {rec['agent']['spec']} · seed {rec['seed']}: "
                          f"final {scores} (computed: {', '.join(outcome.computed) or 'nothing'})",
                          highlight=False)
            if backend == "ray":  # no per-phase progress from the workers
                steps = sum(m["steps"] for m in rec["phases"].values())
                finished[0] += steps
                live.update(overall, done=finished[0])

        try:
            results = run_bench(runs, out, backend=backend, ray_address=ray_address,
                                on_run_done=done, on_progress=progress)
        except (ValueError, RuntimeError) as exc:
            fail(str(exc))
        except KeyboardInterrupt:
            interrupted = True
        else:
            interrupted = False
    if interrupted:
        err_console.print(
            f"[yellow]interrupted[/]: the {finished_phases(out)} finished phases in {out} are "
            "kept (a finished phase is never run again); the phase that was running starts over. "
            "Resume with:", highlight=False)
        _print_command(shlex.join(["mvc", "bench", *sys.argv[2:]]))
        raise typer.Exit(code=130)
    console.print(
        f"{len(results.records)} runs in {out}: {len(results.computed)} phases computed, "
        f"{len(results.reused)} reused",
    )


@app.command()
def plot(
    results: Annotated[Path, typer.Argument(help="A results directory written by `mvc bench`.")],
    out: Annotated[Path | None, typer.Option(
        help="Directory for the PNGs (default: the results directory).")] = None,
    metric: Annotated[str, typer.Option(
        help="Score of the interval and profile figures: final, auc or zero_shot.")] = "final",
    reps: Annotated[int, typer.Option(help="Bootstrap resamples per interval.")] = 2000,
    seed: Annotated[int, typer.Option(min=0, max=SEED_MAX, help="Seed of the bootstrap.")] = 0,
) -> None:
    """Draw a results directory: the curves (one PNG per env, one panel per phase), and rliable's
    interval estimates and performance profile of the normalised target scores."""
    from mvc_bench import stats
    from mvc_bench.plot import plot_results, plot_statistics
    from mvc_bench.store import load_records

    if metric not in stats.METRICS:
        fail(f"--metric must be one of {', '.join(stats.METRICS)}, not {metric!r}")
    _check_positive("--reps", reps)
    directory = out if out is not None else results
    try:
        records = load_records(results)
    except ValueError as exc:
        fail(str(exc))
    if not records:
        fail(f"no finished runs under {results}")
    _check_writable("--out" if out is not None else "RESULTS", directory)
    paths = plot_results(records, directory)
    paths += plot_statistics(records, directory, metric=metric, reps=reps, seed=seed)
    for path in paths:
        console.print(f"wrote {path}", soft_wrap=True)


@app.command()
def report(
    results: Annotated[Path, typer.Argument(help="A results directory written by `mvc bench`.")],
    threshold: Annotated[float, typer.Option(
        help="Steps-to-threshold level, as a fraction of each run's source score.")] = 0.9,
    metric: Annotated[list[str] | None, typer.Option(
        help="Repeatable: final, auc or zero_shot, for the interval estimates "
             "(default: final and auc).")] = None,
    reps: Annotated[int, typer.Option(help="Bootstrap resamples per interval.")] = 2000,
    seed: Annotated[int, typer.Option(
        min=0, max=SEED_MAX, help="Seed of the bootstrap (the same seed, the same intervals).")] = 0,
    out: Annotated[Path | None, typer.Option(
        help="Markdown file to write (default: RESULTS/report.md).")] = None,
) -> None:
    """Print and write the tables: IQM and mean of normalised scores with 95 % bootstrap
    intervals and the probability of improvement (rliable), per task and over tasks; then per
    seed from scratch (final, AUC) and transfer (zero-shot, final, AUC, steps to threshold)."""
    from mvc_bench import stats
    from mvc_bench.report import (
        markdown,
        rich_tables,
        stats_markdown,
        stats_tables,
        summarize,
        summarize_source,
    )
    from mvc_bench.store import load_records

    if not 0.0 < threshold <= 1.0:
        fail(f"--threshold must be in (0, 1], got {threshold}")
    metrics = metric or ["final", "auc"]
    for name in metrics:
        if name not in stats.METRICS:
            fail(f"--metric must be one of {', '.join(stats.METRICS)}, not {name!r}")
    _check_positive("--reps", reps)
    path = out if out is not None else results / "report.md"
    try:
        records = load_records(results)
    except ValueError as exc:
        fail(str(exc))
    if not records:
        fail(f"no finished runs under {results}")
    _check_writable("--out" if out is not None else "RESULTS", path, directory=False)
    summaries = [("from scratch", stats.summarize(records, m, targets=False, reps=reps, seed=seed))
                 for m in metrics if m != "zero_shot"]
    summaries += [("transfer", stats.summarize(records, m, reps=reps, seed=seed)) for m in metrics]
    summaries = [(phase, s) for phase, s in summaries if s.tasks]
    rows, sources = summarize(records, threshold), summarize_source(records)
    for table in [*stats_tables(summaries), *rich_tables(rows, sources)]:
        console.print(table)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(stats_markdown(summaries, reps, seed) + "\n" + markdown(rows, threshold, sources))
    console.print(f"wrote {path}", soft_wrap=True)


# --- the illustrative MDP ----------------------------------------------------------------------


@app.command("toy")
def toy(
    seeds: int = typer.Option(10, "--seeds", help="REINFORCE runs, seeds 0..N-1."),
    out: str = typer.Option(
        "docs", "--out", help="Folder for toy_transfer.png; the traces go to OUT/data/toy_transfer.json."
    ),
    pg_iterations: int = typer.Option(20_000, "--pg-iterations", help="REINFORCE iterations."),
    vi_iterations: int = typer.Option(10_000, "--vi-iterations", help="Value-iteration sweeps."),
    episodes: int = typer.Option(10, "--episodes", help="Episodes per REINFORCE iteration."),
    clip_actions: bool = typer.Option(
        False, "--clip-actions", help="Clip actions to [-1, 1] in the env (default: the reward bounds them)."
    ),
) -> None:
    """The illustrative MDP of Sec. 3: fine-tune by policy gradient and by value iteration (Fig. 2)."""
    from pathlib import Path

    for name, value in (
        ("--seeds", seeds), ("--pg-iterations", pg_iterations),
        ("--vi-iterations", vi_iterations), ("--episodes", episodes),
    ):
        if value < 1:
            fail(f"{name} must be at least 1, got {value}")
    out_dir = Path(out)
    _check_writable("--out", out_dir)

    from rich.table import Table

    from mvc_bench import toy as toy_mdp

    traces = toy_mdp.transfer_traces(
        seeds=seeds, pg_iterations=pg_iterations, vi_iterations=vi_iterations, episodes=episodes,
        source=toy_mdp.ToyMDP(0.7, 0.8, clip_actions=clip_actions),
        target=toy_mdp.ToyMDP(0.8, 0.7, clip_actions=clip_actions),
    )
    png, data = toy_mdp.write_results(traces, out_dir)

    table = Table(title="Optimal values and actions (Table 1)")
    for column in ("domain", "V*(s0)", "V*(s1)", "V*(s2)", "a*(s0)", "a*(s1)", "a*(s2)"):
        table.add_column(column, justify="right")
    for domain, optimum in (("source", traces.source_optimum), ("target", traces.target_optimum)):
        cells = [f"{optimum[k][s]:g}" for k in ("V", "a") for s in ("s0", "s1", "s2")]
        table.add_row(domain, *cells)
    console.print(table)
    final_mu = traces.pg.mu[:, -1, toy_mdp.S0]
    console.print(
        f"policy gradient: final mu(s0) over {seeds} seeds: mean {final_mu.mean():.3f}, "
        f"range [{final_mu.min():.3f}, {final_mu.max():.3f}]; "
        f"escaped to the new path (mu(s0) > 0): {int(traces.escaped().sum())}/{seeds}"
    )
    console.print(
        f"value iteration: greedy a(s0) on the new path from iteration {traces.vi_switch_iteration()}; "
        f"final V = {[round(float(v), 4) for v in traces.vi.values[-1]]}"
    )
    console.print(f"wrote {png} and {data}")


if __name__ == "__main__":
    app()
