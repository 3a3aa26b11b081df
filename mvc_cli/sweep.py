"""`mvc sweep`: one policy over every context of a split or a grid."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from mvc_cli.common import (
    _DEVICE_HELP,
    _THREADS_HELP,
    SEED_MAX,
    _check_positive,
    _check_writable,
    _command_line,
    _locked,
    _torch_setup,
    command,
    console,
    err_console,
    fail,
    plural,
    unknown_id,
)


@command()
def sweep(
    policy: Annotated[Path, typer.Argument(
        help="An MVC checkpoint directory, an SB3 .zip (with --agent sb3:TD3), a module:make "
             "agent's file (with --agent), or a bench phase directory.")],
    env: Annotated[str, typer.Option(
        "--env", help="Env id the policy acts on, e.g. HalfCheetahXi-v0.")],
    out: Annotated[Path, typer.Option(
        help="Results directory (a rerun computes only the missing contexts).")],
    split: Annotated[str | None, typer.Option(
        help="A split: NAME of the env's shipped split file (iid, interpolation, extrapolation, "
             "combinatorial, grid), or FILE:NAME (a shipped file's name or a .yaml path).")] = None,
    grid: Annotated[list[str] | None, typer.Option(
        metavar="P=LO:HI:N",
        help="Repeatable grid axis, e.g. gravity=-20:-5:9; add :log for log spacing and "
             ":relative for a factor of every element's default, e.g. damping=0.25:4:9 with "
             "both.")] = None,
    episodes: Annotated[int, typer.Option("--episodes",
                                          help="Evaluation episodes per context.")] = 10,
    agent: Annotated[str | None, typer.Option(
        show_default="the one the bench recorded beside it, else mvc",
        help="Agent spec of the policy (sb3:TD3, mypkg:make, ...).")] = None,
    seed: Annotated[int, typer.Option(min=0, max=SEED_MAX, help="Seed of the evaluation episodes.")] = 0,
    max_contexts: Annotated[int, typer.Option(help="Refuse a sweep of more contexts than this.")] = 1000,
    train_draws: Annotated[int, typer.Option(
        help="Training contexts drawn to measure the generalisation gap on, where the split "
             "trains on a distribution.")] = 20,
    batch: Annotated[int, typer.Option(
        help="Sub-envs stepped together (contexts x episodes per chunk).")] = 256,
    policy_calls: Annotated[str, typer.Option(
        help="per-context: one policy call a step per context, so each context's returns are "
             "mvc eval's bit for bit; one: one call a step for all sub-envs (faster for a "
             "costly policy; a torch network's rounding then varies with the batch).")] = "per-context",
    backend: Annotated[str, typer.Option(help="local or ray (chunks of contexts as Ray tasks).")] = "local",
    ray_address: Annotated[str | None, typer.Option(
        help="Join a Ray cluster: auto or HOST:PORT (implies --backend ray).")] = None,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Replace a sweep of other settings already in --out.")] = False,
    device: Annotated[str, typer.Option(help=_DEVICE_HELP)] = "cpu",
    threads: Annotated[int, typer.Option(help=_THREADS_HELP)] = 1,
) -> None:
    """Evaluate a policy on every context of a split or a grid of physics, with the one
    evaluation protocol: context C's figure is what `mvc eval POLICY --env ID --xi C` gives with
    the same episodes and seed.

    The episodes of many contexts run at once on the batched vector env (one policy call a
    step for all), where the id has one. Writes sweep.json (every context's physics and
    per-episode returns, the split's id, the robustness metrics with intervals), sweep.csv and
    sweep.png (a heatmap over two axes, a line over one).
    """
    import gymnasium as gym

    import mvc_envs  # noqa: F401  (registers the ids)
    from mvc_bench import sweep as sweeps
    from mvc_envs import splits

    if ray_address is not None:
        backend = "ray"
    if backend not in ("local", "ray"):
        fail(f"--backend must be local or ray, not {backend!r}")
    for name, value in (("--episodes", episodes), ("--max-contexts", max_contexts),
                        ("--batch", batch), ("--train-draws", train_draws)):
        _check_positive(name, value)
    if (split is None) == (not grid):
        fail("give the contexts: --split NAME or --grid P=LO:HI:N (one of them)")
    if env not in gym.registry:
        fail(unknown_id(env))
    _check_writable("--out", out)
    _torch_setup(threads)
    try:
        if split is not None:
            chosen = splits.get(split, env)
        else:
            probe = gym.make(env)
            default_xi = getattr(probe.unwrapped, "default_xi", None)
            probe.close()
            if default_xi is None:
                fail(f"{env} has no settable physics: it cannot be swept")
            chosen = splits.grid_split(env, grid, default_xi)
        contexts = sweeps.plan_contexts(chosen, env, train_draws)
    except ValueError as exc:
        fail(str(exc))
    if len(contexts) > max_contexts:
        fail(f"the sweep has {len(contexts)} contexts (test and training), more than "
             f"--max-contexts {max_contexts}; raise it, or sweep fewer")
    found, record, act = _policy(policy, agent, env, seed, device)
    try:
        settings = sweeps.settings_of(env, chosen, record, episodes, seed, policy_calls)
    except ValueError as exc:
        fail(f"--policy-calls: {exc}")
    with _locked(out, _command_line()):
        try:
            existing = sweeps.read_sweep(out)
            if existing is not None and overwrite:
                (out / sweeps.SWEEP_FILE).unlink()
                existing = None
            sweeps.check_resumable(existing, settings, out)
        except ValueError as exc:
            fail(str(exc))
        data = _run(found, act, env, chosen, contexts, episodes, seed, out, settings, batch,
                    threads, backend, ray_address)
        paths = sweeps.write_outputs(data, out, chosen)
    _print_summary(data, chosen, out, paths)


def _policy(policy: Path, agent: str | None, env: str, seed: int, device: str
            ) -> tuple[Any, dict, Any]:
    """The checkpoint, its record, and its deterministic policy, checked now against the env
    (its spaces and one action)."""
    import gymnasium as gym
    import numpy as np

    from mvc_bench.agents import identify_checkpoint, load_checkpoint, policy_of

    try:
        found = identify_checkpoint(policy, agent, env)
    except ValueError as exc:
        fail(str(exc))
    probe = gym.make(env)
    try:
        act = policy_of(load_checkpoint(found, probe, seed, device), seed)
        obs, _ = probe.reset(seed=seed)
        action = np.asarray(act(np.asarray(obs)[None]))
        if action.shape[1:] != probe.action_space.shape:
            raise ValueError(f"{policy} acts with shape {action.shape[1:]}, and {env}'s actions "
                             f"have shape {probe.action_space.shape}")
    except ValueError as exc:
        fail(f"{policy} does not fit {env}: {exc}")
    finally:
        probe.close()
    spec = "mvc" if found.spec is None else found.spec.text
    return found, {"path": str(policy), "agent": spec}, act


def _run(found: Any, act: Any, env: str, chosen: Any, contexts: list, episodes: int, seed: int,
         out: Path, settings: dict, batch: int, threads: int, backend: str,
         ray_address: str | None) -> dict:
    """Sweep with the policy ``_policy`` loaded and checked (a function of the observation: the
    one call it answered changed nothing), or on Ray workers that load the checkpoint."""
    from mvc_bench import sweep as sweeps
    from mvc_bench.progress import LiveProgress

    runner = None
    if backend == "ray":
        from mvc_bench.ray_backend import map_with_ray

        files = sweeps.policy_files(found.path)
        is_dir = Path(found.path).is_dir()

        def runner(chunks: list) -> Any:
            per_context = settings["policy_calls"] == "per-context"
            calls = [(found, files, is_dir, env, chunk, episodes, seed, per_context) for chunk in chunks]
            for index, (returns, random_returns) in map_with_ray(sweeps.remote_chunk, calls, ray_address):
                yield index, returns, random_returns

    label = f"sweep {env}: {chosen.file}:{chosen.name} ({chosen.id}), {plural(episodes, 'episode')} a context"
    try:
        with LiveProgress(console) as live:
            task = live.add(label, total=len(contexts), unit="contexts")

            first = [True]

            def on_chunk(done: int, total: int) -> None:
                if first[0]:  # the contexts found done: counted, not toward the rate
                    first[0] = False
                    live.update(task, skip=done)
                else:
                    live.update(task, done=done)

            return sweeps.run_sweep(lambda: act, env, chosen, contexts, episodes, seed, out, settings,
                                    batch=batch, num_threads=threads if backend == "local" else 1,
                                    on_chunk=on_chunk, chunk_runner=runner)
    except KeyboardInterrupt:
        existing = sweeps.read_sweep(out)
        kept = len(existing["contexts"]) if existing else 0
        err_console.print(f"[yellow]interrupted[/]: {plural(kept, 'context')} kept in {out}; "
                          "the same command computes the others", highlight=False)
        raise typer.Exit(code=130) from None
    except (ValueError, RuntimeError) as exc:
        fail(str(exc))


def _print_summary(data: dict, chosen: Any, out: Path, paths: list[Path]) -> None:
    from rich.table import Table

    from mvc_bench.sweep import summary_rows

    tests = sum(1 for c in data["contexts"] if c["set"] == "test")
    table = Table(title=f"{data['env_id']}, {chosen.file}:{chosen.name}: {plural(tests, 'test context')}, "
                        f"{plural(data['episodes'], 'episode')} each (95 % bootstrap CI)")
    table.add_column("metric")
    table.add_column("value", justify="right")
    for row in summary_rows(data):
        table.add_row(*row)
    console.print(table)
    console.print(f"wrote {out / 'sweep.json'}, " + ", ".join(str(p) for p in paths), soft_wrap=True)
