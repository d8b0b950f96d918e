"""endonav: a magnetic micro-robot in blood vessels, as Gymnasium environments.

- `VesselNavEnv`: one simulation (`gymnasium.make("endonav/VesselNav-v0", ...)`);
- `VesselNavVectorEnv`: N simulations stepped in Rust in one call with the GIL released
  (`gymnasium.make_vec("endonav/VesselNav-v0", num_envs=N, vectorization_mode="vector_entry_point")`);
- `endonav.datasets`: Minari datasets from our `.npz` export or recorded from the environment.

The observation vector is documented in `docs/python.md` (`OBSERVATION_NAMES`, and a
characteristic scale of each component, `OBSERVATION_SCALE`). Workers that have not imported
the package can name the environment `"endonav:endonav/VesselNav-v0"` (`ENV_ID_WITH_MODULE`):
Gymnasium imports `endonav` first, which registers it.
"""

import gymnasium

from . import _endonav
from ._endonav import OBS_DIM, SimulationError, scenarios
from .env import OBSERVATION_NAMES, OBSERVATION_SCALE, VesselNavEnv
from .vector import VesselNavVectorEnv

__version__ = _endonav.__version__

ENV_ID = "endonav/VesselNav-v0"
#: The id with its module prefix: `gymnasium.make` imports `endonav` before looking it up.
ENV_ID_WITH_MODULE = "endonav:" + ENV_ID

if ENV_ID not in gymnasium.registry:
    gymnasium.register(
        id=ENV_ID,
        entry_point="endonav.env:VesselNavEnv",
        vector_entry_point="endonav.vector:VesselNavVectorEnv",
        disable_env_checker=False,
    )

__all__ = [
    "ENV_ID",
    "ENV_ID_WITH_MODULE",
    "OBS_DIM",
    "OBSERVATION_NAMES",
    "OBSERVATION_SCALE",
    "SimulationError",
    "VesselNavEnv",
    "VesselNavVectorEnv",
    "scenarios",
]
