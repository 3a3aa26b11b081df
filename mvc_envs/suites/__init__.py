"""Transfer suites as data: a source env and named target perturbations per task.

A suite is a YAML file::

    name: table2
    description: ...
    tasks:
      PendulumXi-v0:              # a registered env id
        source: {}                # gym.make keywords of the source env ({} = defaults)
        targets:
          hard: {mass: 2.0}       # gym.make keywords of each target
          harder: {mass: 2.0, length: 2.0}

``load("table2")`` reads a suite shipped with the package; ``load("my_suite.yaml")`` a user's file.
The ``<Name>-Hard-v0`` / ``<Name>-Harder-v0`` ids are registered from ``table2.yaml`` itself, and
the ``shift`` suite's (gravity and friction at 0.5x and 2x their defaults) from ``shift.yaml``:
``<Name>-GravityHalf-v0``, ``-GravityDouble-v0``, ``-FrictionHalf-v0``, ``-FrictionDouble-v0``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym

SUITE_DIR = Path(__file__).parent
_VARIANT = re.compile(r"^[a-z][a-z0-9_]*$")


def available() -> list[str]:
    """Names of the suites shipped with the package."""
    return sorted(p.stem for p in SUITE_DIR.glob("*.yaml"))


def variant_env_id(env_id: str, variant: str) -> str:
    """The id a variant is registered under: ``("PendulumXi-v0", "harder") -> "PendulumXi-Harder-v0"``."""
    namespace, name, version = gym.envs.registration.parse_env_id(env_id)
    camel = "".join(part.capitalize() for part in variant.split("_"))
    return gym.envs.registration.get_env_id(namespace, f"{name}-{camel}", version)


@dataclass(frozen=True)
class Task:
    """One env of a suite: its source parameters and its named targets."""

    env_id: str
    source: dict[str, Any] = field(default_factory=dict)
    targets: dict[str, dict[str, Any]] = field(default_factory=dict)

    def xi(self, variant: str | None = None) -> dict[str, Any]:
        """The ``gym.make`` keywords of the source (``None``) or of a target."""
        if variant is None:
            return dict(self.source)
        if variant not in self.targets:
            raise ValueError(
                f"{self.env_id} has no variant {variant!r}; valid: {', '.join(self.targets)}"
            )
        return dict(self.targets[variant])

    def make(self, variant: str | None = None, **kwargs: Any) -> gym.Env:
        """Make the source env (``variant=None``) or a target env; extra keywords go to ``gym.make``."""
        return gym.make(self.env_id, **{**self.xi(variant), **kwargs})

    def variant_id(self, variant: str) -> str:
        """The registered id of a target, e.g. ``PendulumXi-Harder-v0`` (``table2`` and ``shift``)."""
        self.xi(variant)
        return variant_env_id(self.env_id, variant)


@dataclass(frozen=True)
class Suite:
    """A named set of tasks, keyed by env id."""

    name: str
    tasks: dict[str, Task]
    description: str = ""

    def task(self, env_id: str) -> Task:
        """The task of one env; ``ValueError`` listing the suite's envs if it has none."""
        if env_id not in self.tasks:
            raise ValueError(
                f"suite {self.name!r} has no task for {env_id!r}; valid: {', '.join(self.tasks)}"
            )
        return self.tasks[env_id]


def load(name_or_path: str | Path) -> Suite:
    """Load a shipped suite by name (``"table2"``) or a suite YAML file by path."""
    from mvc_envs.making import read_yaml_file

    data = read_yaml_file(name_or_path, SUITE_DIR, available(), "suite")
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = SUITE_DIR / f"{name_or_path}.yaml"
    return parse(data, origin=str(path))


def parse(data: Any, origin: str = "<suite>") -> Suite:
    """Build a ``Suite`` from already-loaded YAML data, checking its structure."""

    def bad(msg: str) -> ValueError:
        return ValueError(f"malformed suite {origin}: {msg}")

    if not isinstance(data, Mapping):
        raise bad("the top level must be a mapping with 'name' and 'tasks'")
    unknown = set(data) - {"name", "description", "tasks"}
    if unknown:
        raise bad(f"unknown top-level keys {sorted(unknown)}; valid: name, description, tasks")
    name, tasks = data.get("name"), data.get("tasks")
    if not isinstance(name, str) or not name:
        raise bad("'name' must be a non-empty string")
    if not isinstance(tasks, Mapping) or not tasks:
        raise bad("'tasks' must be a non-empty mapping of env id -> {source, targets}")
    parsed = {}
    for env_id, entry in tasks.items():
        if not isinstance(env_id, str) or env_id not in gym.registry:
            raise bad(f"task {env_id!r} is not a registered env id")
        if not isinstance(entry, Mapping) or set(entry) - {"source", "targets"}:
            raise bad(f"task {env_id!r} must be a mapping with keys 'source' and 'targets'")
        source = entry.get("source") or {}
        targets = entry.get("targets")
        if not isinstance(source, Mapping):
            raise bad(f"{env_id}: 'source' must be a mapping of gym.make keywords")
        if not isinstance(targets, Mapping) or not targets:
            raise bad(f"{env_id}: 'targets' must be a non-empty mapping of variant -> keywords")
        for variant, xi in targets.items():
            if not isinstance(variant, str) or not _VARIANT.match(variant):
                raise bad(f"{env_id}: variant name {variant!r} must be lower_snake_case")
            if not isinstance(xi, Mapping):
                raise bad(f"{env_id}: target {variant!r} must be a mapping of gym.make keywords")
        parsed[env_id] = Task(
            env_id=env_id,
            source=dict(source),
            targets={v: dict(xi) for v, xi in targets.items()},
        )
    return Suite(name=name, tasks=parsed, description=str(data.get("description", "")))
