"""The transfer benchmark: run any SB3-duck-typed agent through the source -> target protocol.

    from mvc_bench import run_transfer
    results = run_transfer("sb3:TD3", task, seeds=3, source_steps=20_000, target_steps=20_000)
"""

from mvc_bench.agents import Agent, AgentSpec, parse_agent_spec
from mvc_bench.protocol import BenchResults, ProtocolConfig, run_transfer

__all__ = ["Agent", "AgentSpec", "BenchResults", "ProtocolConfig", "parse_agent_spec",
           "run_transfer"]
