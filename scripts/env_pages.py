"""Write the env pages of the docs site: ``docs/envs/<family>.md``, one per env family, and
``docs/envs/index.md``, each generated from the envs themselves.

A family is one Gymnasium task (``HalfCheetahXi-v0``) or one dm_control domain (its tasks share a
model: ``dmc/CheetahRunXi-v0``). Each page gives the family's ids and variant ids, two pictures of
the model rendered off-screen by MuJoCo (at default physics and at the family's Harder target,
after the same seeded random actions), the env class's docstring, and a table of every physics
parameter read from a made env: meaning of the scalar form, unit, lower bound, default, and the
parameters the env refuses with the reason.

    MUJOCO_GL=egl .venv/bin/python scripts/env_pages.py docs/envs

``scripts/docs.sh`` runs it before ``mkdocs build``; the pages and pictures are not committed.
"""

from __future__ import annotations

import argparse
import inspect
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym  # noqa: E402
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402

import mvc_envs  # noqa: E402
from mvc_cli.common import _summary  # noqa: E402
from mvc_envs import suites  # noqa: E402
from mvc_envs.catalog import describe, variants  # noqa: E402
from mvc_envs.registration import reference_id  # noqa: E402
from mvc_envs.xi import _NON_NEGATIVE, _POSITIVE  # noqa: E402

PICTURE_SUITES = ("table2", "dmc", "shift")
"""Where a family's second picture comes from: the first of these suites with a task for it."""
PICTURE_STEPS = 40
"""Seeded random actions before each picture, so that physics that changes motion shows."""
WIDTH, HEIGHT = 480, 360
UNSUITED = {"SwimmerXi-v0": {"viscosity": 0.4}, "PusherXi-v0": {"gravity": -9.81}}
"""The pictured change of the families no suite has a target for (the shift suite's gravity and
friction do not act on the swimmer; the pusher's gravity is 0): a thicker medium, and gravity."""


@dataclass
class Family:
    slug: str
    title: str
    ids: list[str]
    """Base ids, the first the one pictured."""
    cls: type


def families() -> list[Family]:
    """Every env family: one per Gymnasium task, one per dm_control domain, in ``ENVS`` order."""
    out: dict[str, Family] = {}
    for env_id in mvc_envs.ENVS:
        cls = type(gym.make(env_id).unwrapped)
        if env_id.startswith("dmc/"):
            domain = cls.suite_task.domain
            slug, title, doc_cls = f"dmc-{domain.replace('_', '-')}", f"dm_control {domain}", cls.__mro__[1]
        else:
            slug, title, doc_cls = env_id.removesuffix("-v0").removesuffix("Xi").lower(), env_id, cls
        out.setdefault(slug, Family(slug, title, [], doc_cls)).ids.append(env_id)
    return list(out.values())


def target(env_id: str) -> tuple[str, str, dict]:
    """The family's pictured target: (suite, variant, keywords), Harder where a suite has it."""
    for name in PICTURE_SUITES:
        suite = suites.load(name)
        if env_id in suite.tasks:
            targets = suite.tasks[env_id].targets
            variant = "harder" if "harder" in targets else next(iter(targets))
            return name, variant, targets[variant]
    if env_id in UNSUITED:
        return "", "changed", UNSUITED[env_id]
    raise ValueError(f"no suite has a target for {env_id}; add it to UNSUITED")


def picture(env_id: str, xi: dict, path: Path) -> None:
    """Render ``env_id`` with ``xi`` after ``PICTURE_STEPS`` seeded random actions, to ``path``."""
    size = ({"render_kwargs": {"width": WIDTH, "height": HEIGHT}} if env_id.startswith("dmc/")
            else {"width": WIDTH, "height": HEIGHT})
    env = gym.make(env_id, render_mode="rgb_array", **size, **xi)
    env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(PICTURE_STEPS):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            break
    frame = np.asarray(env.render())
    env.close()
    if frame.ndim != 3 or frame.std() == 0:
        raise RuntimeError(f"{env_id} rendered a blank picture of shape {frame.shape}")
    matplotlib.image.imsave(path, frame)


def bound(param: str) -> str:
    if param in _POSITIVE:
        return "> 0"
    if param in _NON_NEGATIVE:
        return ">= 0"
    return "any finite"


def docstring(cls: type) -> str:
    """The class docstring as Markdown: headings one level down, under the page's sections."""
    text = inspect.getdoc(cls) or ""
    return re.sub(r"^(#+) ", lambda m: "#" * (len(m.group(1)) + 2) + " ", text, flags=re.M)


def cell(text: object) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def page(family: Family, image_dir: Path) -> str:
    first = family.ids[0]
    suite, variant, xi = target(first)
    picture(first, {}, image_dir / f"{family.slug}-default.png")
    picture(first, xi, image_dir / f"{family.slug}-{variant}.png")
    info = describe(first)
    kwargs = ", ".join(f"{k}={v}" for k, v in xi.items())
    lines = [f"# {family.title}", ""]
    lines += ["| id | reproduces at default physics | variant ids |", "|---|---|---|"]
    for env_id in family.ids:
        named = ", ".join(f"`{v}`" for v in variants(env_id)) or "-"
        lines.append(f"| `{env_id}` | `{reference_id(env_id)}` | {named} |")
    lines += ["", '<div class="env-pictures" markdown>', "",
              f"![{first} at default physics]({image_dir.name}/{family.slug}-default.png)"
              f"{{ width=\"{WIDTH // 1.5:.0f}\" }}",
              f"![{first} at {kwargs}]({image_dir.name}/{family.slug}-{variant}.png)"
              f"{{ width=\"{WIDTH // 1.5:.0f}\" }}", "", "</div>", "",
              f"`{first}` after {PICTURE_STEPS} steps of the same seeded random actions: at default "
              f"physics (left) and " + (f"at the `{suite}` suite's `{variant}` target" if suite else
                                        "(no suite has a target for it) with") + f" `{kwargs}` (right).", ""]
    lines += ["## Physics parameters", "",
              "Every keyword takes absolute values in SI units; a scalar sets what the second "
              "column says, a mapping sets elements by name (see "
              "[the parameters' semantics](../guide/physics.md)).", "",
              "| parameter | scalar form | unit | bound | default |", "|---|---|---|---|---|"]
    for p in info.parameters:
        lines.append(f"| `{p.name}` | {cell(p.scalar)} | {cell(p.unit)} | {bound(p.name)} | "
                     f"{cell(_summary(p.default))} |")
    mapped = [p for p in info.parameters if isinstance(p.default, dict)]
    if mapped:
        lines += ["", "Mapping keys and their defaults:", ""]
        for p in mapped:
            entries = ", ".join(f"`{k}` {_summary(v)}" for k, v in p.default.items())
            lines.append(f"- `{p.name}`: {entries}")
    if info.refused:
        lines += ["", "## Refused parameters", "",
                  "Asking for these raises `ValueError` with the reason:", ""]
        lines += [f"- `{param}`: {cell(reason)}" for param, reason in info.refused.items()]
    lines += ["", "## The env", "", docstring(family.cls), ""]
    return "\n".join(lines)


def index(families_: list[Family]) -> str:
    lines = ["# Environments", "",
             f"{sum(len(f.ids) for f in families_)} ids in {len(families_)} families, each exact "
             "against the env it reproduces at default physics. A page per family gives its "
             "parameters, defaults, units and bounds, what it refuses and why, its variants, and "
             "two pictures of its model.", "",
             "| family | ids | reproduces |", "|---|---|---|"]
    for f in families_:
        lines.append(f"| [{f.title}]({f.slug}.md) | {', '.join(f'`{i}`' for i in f.ids)} | "
                     f"{', '.join(f'`{reference_id(i)}`' for i in f.ids)} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="Folder for the pages (docs/envs).")
    args = parser.parse_args(argv)
    image_dir = args.out / "img"
    image_dir.mkdir(parents=True, exist_ok=True)
    found = families()
    for family in found:
        (args.out / f"{family.slug}.md").write_text(page(family, image_dir))
        print(f"env_pages: {family.slug}.md ({', '.join(family.ids)})", file=sys.stderr)
    (args.out / "index.md").write_text(index(found))


if __name__ == "__main__":
    main()
