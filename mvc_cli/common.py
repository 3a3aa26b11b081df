"""What the `mvc` commands share: the app, the consoles, the one way to fail, input checks and
the helpers of the agent commands (env, checkpoint, progress, resume)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any, NoReturn

import typer
from rich.console import Console

app = typer.Typer(
    name="mvc",
    help="Perturbable-physics environments and the MVC agent: train, transfer, evaluate, benchmark.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def command(name: str | None = None) -> Any:
    """``app.command`` with the docstring's paragraphs reflowed into lines of their own, so that
    rich wraps the help text to the terminal instead of breaking it where the source does."""
    import inspect

    def register(fn: Any) -> Any:
        paragraphs = (inspect.getdoc(fn) or "").split("\n\n")
        text = "\n\n".join(" ".join(p.split()) for p in paragraphs)
        return app.command(name, help=text)(fn)

    return register


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import PackageNotFoundError, version

        try:
            print(f"mvc {version('mvc-transfer')}")
        except PackageNotFoundError:  # run from a checkout that was never installed
            print("mvc (not installed)")
        raise typer.Exit()


@app.callback()
def _main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """Perturbable-physics environments and the MVC agent: train, transfer, evaluate, benchmark."""


console = Console()
err_console = Console(stderr=True)


def plural(n: int, noun: str) -> str:
    """``1 run``, ``2 runs``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def fail(message: str) -> NoReturn:
    """Print one clear error line to stderr and exit with code 2 (a user mistake)."""
    err_console.print(f"[bold red]error:[/] {message}", highlight=False)
    raise typer.Exit(code=2)


def _summary(value: object, default: object = None) -> str:
    """A resolved parameter value in a few words: one number if all entries agree, the range of
    a mapping of more than three entries, and (with ``default``) only the entries that differ.
    `mvc envs --json` lists every element."""
    if isinstance(value, dict):
        if isinstance(default, dict):
            value = {k: v for k, v in value.items() if default.get(k) != v} or value
        values = {tuple(v) if isinstance(v, list) else v for v in value.values()}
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
    if isinstance(v, (list, tuple)):  # a vector entry: friction's three, solref's two
        return "[" + ", ".join(_num(x) for x in v) + "]"
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def _kwargs(xi: dict) -> str:
    import mvc_envs

    return ", ".join(f"{k}={_num(v) if not isinstance(v, list) else _summary(v)}"
                     for k, v in mvc_envs.flatten_xi(xi).items())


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

    from mvc_envs import make_env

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
        fail(unknown_id(env_id))
    try:
        env = make_env(env_id, variant, params)
    except (ValueError, gym.error.Error) as exc:
        fail(str(exc))
    return env


def unknown_id(env_id: str) -> str:
    """The error for an id nobody registered, with the closest registered ids."""
    import difflib

    import gymnasium as gym

    ids = {i.lower(): i for i in gym.registry}
    close = [ids[c] for c in difflib.get_close_matches(env_id.lower(), list(ids), n=3, cutoff=0.8)]
    hint = f"; did you mean {' or '.join(close)}?" if close else ""
    return (f"unknown env id {env_id!r}{hint} (`mvc envs` lists the Xi ids; any registered "
            "Gymnasium id works too)")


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
    # An existing file is replaced: what must be writable is the directory it is in.
    ancestor = path if path.exists() and directory else path.parent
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


_SET_HELP = ("Config field FIELD=VALUE over the preset (the value read as YAML), e.g. "
             "transfer_k=10 (repeatable).")


def _config(name: str | None, assignments: list[str] | None) -> Any:
    """The config a command runs with: a preset or file, its ``base:`` chain said, then ``--set``."""
    from mvc_agent.config import config_bases, load_config, with_overrides

    cfg = load_config(name)
    bases = config_bases(name)
    if bases:
        err_console.print(f"config: {name}, based on {' <- '.join(bases)}", highlight=False)
    return with_overrides(cfg, assignments or [])


def _load_model(path: Path, env: Any, device: str, update_threads: int = 1,
                assignments: list[str] | None = None) -> Any:
    """Load a checkpoint (``--set`` fields applied to its config, where the agent can take them)."""
    from mvc_agent import MVC, CheckpointError
    from mvc_agent.checkpoint import read_manifest
    from mvc_agent.config import MVCConfig, with_overrides

    try:
        config = None
        if assignments:
            config = with_overrides(MVCConfig.from_dict(read_manifest(path)["config"]), assignments)
        return MVC.load(path, env=env, device=device, config=config, update_threads=update_threads)
    except (CheckpointError, ValueError) as exc:
        fail(str(exc))


def _learn_with_progress(model: Any, steps: int, eval_env: Any, eval_every: int,
                         eval_episodes: int, label: str, logdir: Path | None = None,
                         out: Path | None = None, checkpoint_every: int = 0) -> None:
    """Run model.learn to `steps` phase steps under a live progress display; with `logdir`,
    every new episode and evaluation also goes to TensorBoard there. With `out`, a checkpoint
    is saved there (atomically, with the replay buffer) at the first episode end after every
    evaluation and every `checkpoint_every` steps: a run killed at any moment resumes from it
    (`--resume`) as the uninterrupted run goes on (for one env; with n_envs > 1 the other envs'
    episodes start afresh)."""
    from mvc_agent.loop import eval_period
    from mvc_bench.progress import LiveProgress
    from mvc_bench.tblog import ScalarLog, log_metrics

    remaining = steps - model.agent.steps
    eval_every = eval_period(eval_every, steps)
    if remaining <= 0:
        console.print(f"{label}: already at {model.agent.steps} of {steps} steps; nothing to do")
        return
    done0 = model.agent.steps
    console.print(f"{label}: steps {done0} -> {steps}; Ctrl-C finishes the episode and saves",
                  highlight=False)

    def fmt(x: float | None) -> str:
        return "-" if x is None else f"{x:.1f}"

    logged = len(model.metrics)
    saved = {"evals": _evals(model), "step": done0, "episodes": None}
    # A phase that starts at step 0 (a new run, or --overwrite) starts its log afresh; a resumed
    # one goes on in it.
    with LiveProgress(console) as live, ScalarLog(logdir, fresh=done0 == 0) as log:
        task = live.add(label, total=steps, done=done0)

        def callback(info: Any) -> None:
            nonlocal logged
            if len(model.metrics) > logged:
                log_metrics(log, model.metrics[logged:])
                logged = len(model.metrics)
            episode_ended = saved["episodes"] is not None and info.episodes > saved["episodes"]
            saved["episodes"] = info.episodes
            due = _evals(model) > saved["evals"] or (
                checkpoint_every > 0 and info.step - saved["step"] >= checkpoint_every)
            if out is not None and episode_ended and due and info.step < info.target:
                _checkpoint(model, out)
                saved["evals"], saved["step"] = _evals(model), info.step
            if info.step % 10 == 0 or info.step == info.target:
                live.update(task, done=info.step, note=(
                    f"return last {fmt(info.last_return)} mean {fmt(info.mean_return)}, "
                    f"eval {fmt(info.last_eval)}"))

        model.learn(remaining, callback=callback, reset_num_timesteps=False,
                    eval_env=eval_env, eval_every=eval_every, eval_episodes=eval_episodes)
        log_metrics(log, model.metrics[logged:])  # the evaluation after the last step


def _evals(model: Any) -> int:
    return sum(1 for r in model.metrics if r["kind"] == "eval")


def _checkpoint(model: Any, out: Path) -> None:
    """Save `model` in `out` with its replay buffer, whatever --save-buffer says, so that a
    resumed run goes on exactly; the final save keeps to --save-buffer."""
    keep = model.save_replay
    model.save_replay = True
    try:
        model.save(out)
    finally:
        model.save_replay = keep


@contextlib.contextmanager
def _locked(out: Path, command: str) -> Iterator[None]:
    """Hold `out`'s lock (`mvc_bench.lock`) while a command writes there: a second writer exits 2
    naming the holder; a lock left by a process that is gone is taken over, with a message."""
    from mvc_bench.lock import DirectoryLock, LockedError, describe

    lock = DirectoryLock(out, command)
    try:
        lock.__enter__()
    except LockedError as exc:
        fail(str(exc))
    try:
        if lock.taken_over:
            err_console.print(f"[yellow]note:[/] taking over {out}'s lock from "
                              f"{describe(lock.taken_over)}, which is no longer running", highlight=False)
        yield
    finally:
        lock.__exit__(None, None, None)


def _command_line(name: str | None = None) -> str:
    """This command line as typed (`name`, if given, in place of the command's word)."""
    import shlex
    import sys

    return shlex.join(["mvc", *([name] if name else sys.argv[1:2]), *sys.argv[2:]])


def _print_command(command: str) -> None:
    """A command to paste, on one line of its own on stderr, never wrapped to the terminal."""
    err_console.print(f"  {command}", highlight=False, soft_wrap=True, markup=False)


def _resume_command(name: str) -> str:
    """This command line as typed, with --resume added (once)."""
    import sys

    line = _command_line(name)
    return line if "--resume" in sys.argv[2:] else f"{line} --resume"


def _finish(model: Any, out: Path, resume_command: str) -> None:
    model.save(out)  # an interrupted run keeps its replay buffer, whatever --save-buffer said
    if model.interrupted:
        err_console.print(f"[yellow]interrupted[/] at step {model.agent.steps}; checkpoint saved "
                          f"in {out}. Resume with:", highlight=False)
        _print_command(resume_command)
        raise typer.Exit(code=130)
    evals = [r for r in model.metrics if r["kind"] == "eval" and r["phase"] == model.agent.phase]
    last = f"; last evaluation {evals[-1]['eval_mean']:.1f}" if evals else ""
    console.print(f"saved {out} at step {model.agent.steps}{last}")
