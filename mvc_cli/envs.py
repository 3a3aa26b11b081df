"""`mvc envs` and `mvc suite`: the Xi envs and the transfer suites."""

from __future__ import annotations

from typing import Any

import typer

from mvc_cli.common import _kwargs, _summary, command, console, fail


@command()
def envs(
    env_id: str = typer.Argument(None, help="Show one env (base or variant id); default: all."),
    xi: list[str] = typer.Option(
        None, "--xi", help="Physics keyword for ENV_ID, e.g. mass=2 or damping.bthigh=12."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON instead of tables."),
    details: bool = typer.Option(False, "--details", help="A table per env (as for one ENV_ID)."),
) -> None:
    """List the Xi envs: one line each (its physics parameters, variants, and whether it has a
    batched vector env); with ENV_ID or --details, the env it reproduces and a table of every
    parameter with its meaning, unit and default."""
    import json

    import gymnasium as gym
    from rich.markup import escape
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
    if not env_id and not details:
        _compact(infos)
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
            table.add_row(*(escape(cell) for cell in row))  # "[0.02, 1]" is not markup
        console.print(table)
        for param, reason in info.refused.items():
            console.print(f"  refused: [red]{param}[/] ({reason})")
        if not env_id:
            for vid, kwargs in variants(info.base_id).items():
                console.print(f"  variant [cyan]{vid}[/]: {_kwargs(kwargs)}")
        console.print()


@command()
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


def _compact(infos: list[Any]) -> None:
    """One line per env: id, parameters, variants, batched; the commands to see more."""
    from rich.table import Table

    from mvc_envs.batched import batched_ids
    from mvc_envs.catalog import variants
    from mvc_envs.xi import UNIVERSAL

    batched = set(batched_ids())
    table = Table(box=None, show_header=True, header_style="bold", pad_edge=False)
    table.add_column("id", no_wrap=True)
    for col in ("physics", "variants"):
        table.add_column(col, overflow="fold", ratio=1)
    table.add_column("batched", no_wrap=True)
    for info in infos:
        names = variants(info.base_id)
        suffixes = ", ".join(v.removeprefix(info.base_id.removesuffix("-v0")).strip("-").removesuffix("-v0")
                             for v in names)
        own = [p.name for p in info.parameters if p.name not in UNIVERSAL]
        table.add_row(info.env_id, ", ".join(own), suffixes or "-",
                      "yes" if info.env_id in batched else "-")
    console.print(table)
    console.print(f"{len(infos)} envs. Every one also takes {', '.join(UNIVERSAL)}, where its model "
                  "lets them act (the others are refused, with the reason). `mvc envs ID` shows one "
                  "env's parameters, units and defaults; `--details` all of them; `--json` for a "
                  "program.", highlight=False)
