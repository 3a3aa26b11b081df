"""mvc_agent: the Model-based Value-Centric agent (paper Sec. 4.3, Algorithm 1) and its tooling.

Public entry points:

- `MVC`: the agent with Stable-Baselines3's interface (`learn`, `predict`, `save`, `load`,
  `set_env`, `num_timesteps`) plus `prepare_transfer()`; see `mvc_agent.loop`.
- `MVCAgent`: the algorithm's state and one step of Algorithm 1; see `mvc_agent.agent`.
- `MVCConfig`, `load_config`: hyper-parameters and the shipped presets; see `mvc_agent.config`.
- `CheckpointError`: raised for a missing, corrupt, foreign or unfitting checkpoint.
"""

from mvc_agent.agent import MVCAgent
from mvc_agent.checkpoint import CheckpointError
from mvc_agent.config import MVCConfig, load_config, preset_names
from mvc_agent.loop import MVC, evaluate

__all__ = ["MVC", "CheckpointError", "MVCAgent", "MVCConfig", "evaluate", "load_config",
           "preset_names"]
