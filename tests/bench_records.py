"""Bench records made by hand (no agent runs), for the statistics' and the figures' tests (a
helper module of the tests, not a test file)."""

from __future__ import annotations


def phase(env_id: str, returns: list[float], steps: int) -> dict:
    curve = [{"step": i * steps // (len(returns) - 1), "mean": r, "std": 0.0, "returns": [r]}
             for i, r in enumerate(returns)]
    return {"env_id": env_id, "steps": steps, "curve": curve, "final_return": returns[-1],
            "zero_shot_return": returns[0]}


def record(agent: str, seed: int, offset: float) -> dict:
    source = phase("PendulumXi-v0", [-1200.0, -400.0 + offset], 100)
    return {"env_id": "PendulumXi-v0", "agent": {"spec": agent, "kind": "module", "kwargs": {}},
            "seed": seed, "source_score": source["final_return"],
            "phases": {"source": source,
                       "hard": phase("PendulumXi-Hard-v0", [-900.0 + offset, -500.0 + offset], 50),
                       "harder": phase("PendulumXi-Harder-v0", [-1000.0, -700.0 + offset], 50)}}
