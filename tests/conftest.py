"""Fixtures the test files share: the tiny MVC config, and the markers."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

# rich fixes a console's width at its creation where COLUMNS is set (pytest-xdist's workers
# inherit one); the tests give each command its own COLUMNS, so the consoles must not be fixed.
os.environ.pop("COLUMNS", None)

TINY_YAML = """\
base: pendulum-short
transition_hidden: [16]
reward_hidden: [16]
termination_hidden: [16]
value_hidden: [16]
planner_starts: 8
model_batch_size: 16
value_batch_size: 16
buffer_size: 2000
transfer_k: 2
"""
"""A config small enough that a few hundred steps of MVC take a second or two."""


@pytest.fixture(scope="session")
def tiny(tmp_path_factory) -> Path:
    """The path of `TINY_YAML` as a config file (``--config``)."""
    path = tmp_path_factory.mktemp("config") / "tiny.yaml"
    path.write_text(TINY_YAML)
    return path


@pytest.fixture
def scalars():
    """A reader of a TensorBoard log directory: tag -> [(step, value), ...]."""
    pytest.importorskip("tensorboard")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    def read(logdir: Path) -> dict[str, list[tuple[int, float]]]:
        events = EventAccumulator(str(logdir))
        events.Reload()
        return {tag: [(e.step, e.value) for e in events.Scalars(tag)] for tag in events.Tags()["scalars"]}

    return read


def pytest_configure(config) -> None:
    config.addinivalue_line(
        "markers", "slow: a test of more than ~10 s; `pytest -m 'not slow'` leaves them out")
    config.addinivalue_line(
        "markers", "docs: the built site in Chromium (tests/test_docs_site.py); scripts/docs.sh runs them")
    config.addinivalue_line(
        "markers", "smoke: the subset CI also runs against the newest releases the ranges allow")
