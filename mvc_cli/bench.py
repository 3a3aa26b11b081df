"""`mvc bench`, `mvc plot` and `mvc report`: the transfer benchmark for any agent."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from mvc_cli.common import (
    _THREADS_HELP,
    SEED_MAX,
    _check_positive,
    _check_writable,
    _command_line,
    _locked,
    _print_command,
    _torch_setup,
    command,
    console,
    err_console,
    fail,
    plural,
)


@command()
def bench(
    agent: Annotated[list[str], typer.Option(
        "--agent", metavar="SPEC",
        help="Repeatable: mvc, sb3:TD3, sb3-contrib:TRPO, mypkg.agents:make_agent.")],
    out: Annotated[Path, typer.Option("--out", metavar="DIR",
                                      help="Results directory (resumed if it exists).")],
    suite: Annotated[str, typer.Option(help="Suite name or suite YAML file.")] = "table2",
    split: Annotated[str | None, typer.Option(
        help="Instead of a suite: a split (NAME of the --env's shipped split file, or FILE:NAME). "
             "Each agent trains on its training contexts, then its checkpoint is swept over its "
             "test and training contexts (robustness and the generalisation gap in mvc report).")] = None,
    env: Annotated[list[str] | None, typer.Option(
        "--env", metavar="ENV_ID", show_default="all", help="Repeatable env id of the suite.")] = None,
    variant: Annotated[list[str] | None, typer.Option(
        "--variant", metavar="NAME", show_default="all", help="Repeatable target of the task.")] = None,
    seeds: Annotated[int, typer.Option(help="Number of seeds: 0 .. seeds-1.")] = 3,
    source_steps: Annotated[int, typer.Option(help="Training steps on the source.")] = 20_000,
    target_steps: Annotated[int, typer.Option(help="Fine-tuning steps per target.")] = 20_000,
    eval_every: Annotated[int | None, typer.Option(
        show_default="target steps / 10", help="Evaluate every this many steps.")] = None,
    eval_episodes: Annotated[int, typer.Option(help="Episodes per evaluation.")] = 10,
    agent_config: Annotated[Path | None, typer.Option(
        help="YAML file: agent spec -> constructor keywords.")] = None,
    source_from: Annotated[Path | None, typer.Option(
        help="Results directory whose source checkpoints to start from.")] = None,
    keep_replay_buffer: Annotated[bool, typer.Option(
        "--keep-buffer",
        help="Carry the source replay buffer to the targets.")] = False,
    backend: Annotated[str, typer.Option(help="local or ray.")] = "local",
    ray_address: Annotated[str | None, typer.Option(
        help="Join a Ray cluster: auto or HOST:PORT (implies --backend ray).")] = None,
    threads: Annotated[int, typer.Option(help=_THREADS_HELP + " Per run, on every worker.")] = 1,
    challenge: Annotated[str | None, typer.Option(
        metavar="LEVEL", help="RWRL's combined challenge (easy, medium or hard: delays, noise, "
                              "dummy dimensions, a perturbed mass) on every env.")] = None,
    safety: Annotated[bool, typer.Option(
        "--safety", help="Watch the safety constraints: every evaluation records its violation "
                         "rate, which mvc report tables.")] = False,
    change_at: Annotated[int | None, typer.Option(
        metavar="STEPS", help="Also meet each target within an episode: the source policy's "
                              "episodes start on the source physics and change live to the "
                              "target's after STEPS steps; mvc report and mvc plot give the "
                              "recovery and regret.")] = None,
) -> None:
    """Run the transfer benchmark: train on the source, fine-tune on each target, evaluate."""
    from mvc_bench.agents import load_agent_config
    from mvc_bench.protocol import ProtocolConfig, plan_split_bench, plan_suite_bench, run_bench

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
    if change_at is not None:
        _check_positive("--change-at", change_at)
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
            challenge=_challenge(challenge, safety),
            change_at=change_at,
        )
        agents = load_agent_config(None if agent_config is None else str(agent_config))
        if split is not None:
            if change_at is not None:
                fail("--split has no targets to change to within an episode: it takes no --change-at")
            if variant or source_from is not None:
                fail("--split trains each agent on the split's contexts: it takes no --variant "
                     "and no --source-from")
            runs = plan_split_bench(split, env or [], agent, list(range(seeds)), config, agents)
        else:
            runs = plan_suite_bench(suite, env or [], agent, list(range(seeds)), config,
                                    variants=variant, agent_config=agents, source_from=source_from)
            if change_at is not None:
                _check_change_at(change_at, runs)
    except ValueError as exc:
        fail(str(exc))

    import shlex
    import sys

    from mvc_bench.progress import BenchProgress, LiveProgress
    from mvc_bench.store import finished_phases

    total = sum(config.source_steps + config.target_steps * len(run.variants) for run in runs)
    with LiveProgress(console) as live:
        watch = BenchProgress(live, f"bench {out}: {plural(len(runs), 'run')}", total,
                              per_phase=backend != "ray")

        def done(outcome: Any) -> None:
            console.print(watch.run_done(outcome), highlight=False)

        progress = watch.phase_event
        try:
            with _locked(out, _command_line()):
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
            f"[yellow]interrupted[/]: {plural(finished_phases(out), 'finished phase')} in {out} "
            "kept (a finished phase is never run again); the phase that was running goes on from "
            "its last evaluation. Resume with:", highlight=False)
        _print_command(shlex.join(["mvc", "bench", *sys.argv[2:]]))
        raise typer.Exit(code=130)
    console.print(
        f"{plural(len(results.records), 'run')} in {out}: {plural(len(results.computed), 'phase')} computed, "
        f"{len(results.reused)} reused",
    )


@command()
def plot(
    results: Annotated[Path, typer.Argument(help="A results directory written by `mvc bench`.")],
    out: Annotated[Path | None, typer.Option(
        show_default="the results directory", help="Directory for the PNGs.")] = None,
    metric: Annotated[str, typer.Option(
        help="Score of the interval and profile figures: final, auc or zero_shot.")] = "final",
    reps: Annotated[int, typer.Option(help="Bootstrap resamples per interval.")] = 2000,
    seed: Annotated[int, typer.Option(min=0, max=SEED_MAX, help="Seed of the bootstrap.")] = 0,
    threshold: Annotated[float, typer.Option(
        help="Recovery level marked on each target, as a fraction of each run's source score "
             "(as `mvc report --threshold`).")] = 0.9,
) -> None:
    """Draw a results directory: the curves (one PNG per env, one panel per phase; each target
    marks the source score, the recovery threshold, the mean steps to it and the regret), and
    rliable's interval estimates and performance profile of the normalised target scores."""
    from mvc_bench import stats
    from mvc_bench.plot import plot_results, plot_statistics

    if metric not in stats.METRICS:
        fail(f"--metric must be one of {', '.join(stats.METRICS)}, not {metric!r}")
    _check_positive("--reps", reps)
    _check_threshold(threshold)
    directory = out if out is not None else results
    records = _records(results)
    _check_writable("--out" if out is not None else "RESULTS", directory)
    paths = plot_results(records, directory, threshold)
    figures = plot_statistics(records, directory, metric=metric, reps=reps, seed=seed)
    for path in paths + figures:
        console.print(f"wrote {path}", soft_wrap=True)
    if not figures:
        console.print("no interval_estimates.png or performance_profile.png: no target ran at a "
                      "physics with stated random and reference scores (the registered physics of "
                      "an id in mvc_bench/references.json; a challenged or custom target is not "
                      "normalised). `mvc report` gives its raw returns.", soft_wrap=True)


def _check_change_at(change_at: int, runs: list[Any]) -> None:
    import gymnasium as gym

    for env_id in dict.fromkeys(run.task.env_id for run in runs):
        horizon = gym.spec(env_id).max_episode_steps
        if horizon is not None and change_at >= horizon:
            fail(f"--change-at {change_at} leaves no step of {env_id}'s {horizon}-step episodes "
                 f"after the change; give 1 .. {horizon - 1}")


def _check_threshold(threshold: float) -> None:
    if not 0.0 < threshold <= 1.0:
        fail(f"--threshold must be in (0, 1], got {threshold}")


@command()
def report(
    results: Annotated[Path, typer.Argument(help="A results directory written by `mvc bench`.")],
    threshold: Annotated[float, typer.Option(
        help="Steps-to-threshold level, as a fraction of each run's source score.")] = 0.9,
    metric: Annotated[list[str] | None, typer.Option(
        show_default="final and auc",
        help="Repeatable: final, auc or zero_shot, for the interval estimates.")] = None,
    reps: Annotated[int, typer.Option(help="Bootstrap resamples per interval.")] = 2000,
    seed: Annotated[int, typer.Option(
        min=0, max=SEED_MAX, help="Seed of the bootstrap (the same seed, the same intervals).")] = 0,
    out: Annotated[Path | None, typer.Option(
        show_default="RESULTS/report.md", help="Markdown file to write.")] = None,
) -> None:
    """Print and write the tables: IQM and mean of normalised scores with 95 % bootstrap
    intervals and the probability of improvement (rliable), per task and over tasks; then per
    seed from scratch (final, AUC) and transfer (zero-shot, final, AUC, steps to threshold)."""
    from mvc_bench import stats
    from mvc_bench.report import build_report

    _check_threshold(threshold)
    metrics = metric or ["final", "auc"]
    for name in metrics:
        if name not in stats.METRICS:
            fail(f"--metric must be one of {', '.join(stats.METRICS)}, not {name!r}")
    _check_positive("--reps", reps)
    path = out if out is not None else results / "report.md"
    records = _records(results)
    _check_writable("--out" if out is not None else "RESULTS", path, directory=False)
    tables, text = build_report(records, metrics, threshold, reps, seed)
    for table in tables:
        console.print(table)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    console.print(f"wrote {path}", soft_wrap=True)


def _records(results: Path) -> list[dict]:
    """The finished runs under a results directory, or fail() saying why there are none."""
    from mvc_bench.store import load_records

    try:
        records = load_records(results)
    except ValueError as exc:
        fail(str(exc))
    if not records:
        fail(f"no finished runs under {results}")
    return records


def _challenge(level: str | None, safety: bool) -> dict[str, Any] | None:
    """The bench's challenge keywords of ``--challenge`` and ``--safety``."""
    from mvc_envs.challenges import COMBINED

    if level is not None and level not in COMBINED:
        fail(f"--challenge must be one of {', '.join(COMBINED)}, not {level!r}")
    specs = {**({"combined_challenge": level} if level else {}),
             **({"safety_spec": {"enable": True}} if safety else {})}
    return specs or None
