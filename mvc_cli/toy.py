"""`mvc toy`: the illustrative MDP of the paper's Sec. 3."""

from __future__ import annotations

import typer

from mvc_cli.common import (
    _check_writable,
    command,
    console,
    fail,
)


@command("toy")
def toy(
    seeds: int = typer.Option(10, "--seeds", help="REINFORCE runs, seeds 0..N-1."),
    out: str = typer.Option(
        "runs/toy", "--out", help="Folder for toy_transfer.png; the traces go to OUT/data/toy_transfer.json."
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
