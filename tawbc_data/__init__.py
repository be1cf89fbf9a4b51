"""TA-WBC toolkit: simulation, expert rollouts and datasets for terrain-aware whole-body control.

Importing the package registers the gymnasium env ``tawbc/B2Z1-v0``.
"""

from gymnasium.envs.registration import register

__version__ = "0.1.0"

register(id="tawbc/B2Z1-v0", entry_point="tawbc_data.sim.env:B2Z1Env")
