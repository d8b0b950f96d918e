"""The RLlib recipe's env creator (examples/python/rllib_ppo.py), run without Ray."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "python"


def test_the_env_creator_needs_no_import_of_endonav_and_builds_the_rust_vector_env():
    # In a fresh interpreter, as in an RLlib worker: nothing has imported endonav when the
    # creator runs; the module prefix of the id must import it, and `vector_entry_point` must
    # give our vector env. RLlib then wraps it in DictInfoToList: the infos must survive that
    # as one dict per sub-env with the single env's keys.
    script = f"""
import sys
sys.path.insert(0, {str(EXAMPLES)!r})
import rllib_ppo
assert "endonav" not in sys.modules, "the example imported endonav itself"
env = rllib_ppo.make_env(rllib_ppo.env_config(duration=0.05), 4)
import endonav, numpy as np
assert isinstance(env.unwrapped, endonav.VesselNavVectorEnv), type(env.unwrapped)
assert env.unwrapped.normalize and env.unwrapped.reward_scale == 2e-4
obs, infos = env.reset(seed=0)
assert obs.shape == (4, endonav.OBS_DIM) and [i["episode_seed"] for i in infos] == [0, 1, 2, 3], infos
obs, r, te, tr, infos = env.step(np.zeros((4, 3)))
assert len(infos) == 4 and all(set(i) == {{"d_target", "contact_force", "exited"}} for i in infos), infos
print("ok")
"""
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip().endswith("ok"), p.stdout + p.stderr


def test_the_ppo_config_names_the_vector_entry_point():
    pytest.importorskip("ray.rllib")
    sys.path.insert(0, str(EXAMPLES))
    import rllib_ppo

    cfg = rllib_ppo.ppo_config(0, 8, rllib_ppo.env_config(duration=0.02))
    assert cfg.env == "endonav:endonav/VesselNav-v0" and cfg.num_envs_per_env_runner == 8
    assert str(cfg.gym_env_vectorize_mode).lower().endswith("vector_entry_point")
    assert np.isclose(cfg.env_config["reward_scale"], 2e-4)
