"""`control_dt`: one env step is one decision of control_dt/dt physics steps (#18 item 1).

The expected numbers come from the command line run of the same spec and seed (the physics
step by step, `dataset.csv`): a decision's reward is the sum of its 10 steps' rewards, and the
`.npz` export of that run has the env's transitions.
"""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import endonav
from conftest import read_dataset

DT = 2e-4  # the physics step [s] (paper Section V-B)
CONTROL_DT = 10 * DT
SPEC = {"task": {"duration": 0.05}}  # 250 physics steps, 25 decisions


def _cli_run(endonav_cli, tmp_path, seed=4):
    spec = tmp_path / "s.toml"
    spec.write_text(f"[task]\nduration = 0.05\ncontrol_dt = {CONTROL_DT!r}\n")
    endonav_cli("run", "--scenario", "upstream", "--spec", spec, "--extended", "--seed", seed, "--out", tmp_path / "run")
    rows, names = read_dataset(tmp_path / "run" / "dataset.csv")
    return rows, names


def test_one_step_is_ten_physics_steps_and_sums_their_rewards(endonav_cli, tmp_path):
    rows, names = _cli_run(endonav_cli, tmp_path)
    col = {n: i for i, n in enumerate(names)}
    assert len(rows) == 250
    assert np.array_equal(rows[:, col["decision"]], (np.arange(250) % 10 == 0).astype(float))
    env = endonav.VesselNavEnv(scenario="upstream", spec=SPEC, control_dt=CONTROL_DT)
    assert env.control_dt == pytest.approx(CONTROL_DT, rel=1e-15) and env.dt == DT
    env.reset(seed=4)
    for k in range(25):
        block = rows[10 * k : 10 * k + 10]
        action = block[0, [col["grad_bx"], col["grad_by"], col["grad_bz"]]]
        obs, reward, term, trunc, _ = env.step(action)
        # One step advanced 10 physics steps: the time and state of the CSV's row 10k+9.
        assert env.state()["t"] == pytest.approx(block[-1, col["t"]], rel=1e-12)
        assert np.array_equal(obs[1:4], block[-1, 1:4])
        expected = block[:, col["reward"]].sum()
        assert reward == pytest.approx(expected, rel=1e-12, abs=1e-300)
        assert trunc == (k == 24) and not term


def test_npz_transitions_equal_the_envs(endonav_cli, tmp_path):
    _cli_run(endonav_cli, tmp_path, seed=6)
    endonav_cli("export", tmp_path / "run", "--out", tmp_path / "d.npz")
    z = np.load(tmp_path / "d.npz")
    assert z["rewards"].shape == (25,) and z["observations"].shape == (25, endonav.OBS_DIM)
    env = endonav.VesselNavEnv(scenario="upstream", spec=SPEC, control_dt=CONTROL_DT)
    obs, _ = env.reset(seed=6)
    for k in range(25):
        assert np.array_equal(np.float32(obs), z["observations"][k]), k
        # The applied gradient, kept exactly (float64), replays the decision.
        action = z["infos/applied_actions"][k]
        assert np.array_equal(np.float32(action), z["actions"][k])
        obs, reward, term, trunc, _ = env.step(action)
        assert np.array_equal(np.float32(obs), z["next_observations"][k]), k
        assert np.float32(reward) == z["rewards"][k], k
        assert bool(term) == bool(z["terminals"][k]) and bool(trunc) == bool(z["timeouts"][k])
    assert trunc


def test_vector_env_steps_decisions_like_the_single_env():
    single = endonav.VesselNavEnv(spec=SPEC, control_dt=CONTROL_DT)
    vec = endonav.VesselNavVectorEnv(num_envs=2, spec=SPEC, control_dt=CONTROL_DT)
    assert vec.control_dt == single.control_dt
    o1, _ = single.reset(seed=9)
    ov, _ = vec.reset(seed=9)
    assert np.array_equal(o1, ov[0])
    a = np.array([-0.2, 0.01, 0.05])
    for k in range(25):
        o1, r1, te1, tr1, _ = single.step(a)
        ov, rv, tev, trv, _ = vec.step(np.stack([a, a]))
        assert np.array_equal(o1, ov[0]) and r1 == rv[0] and te1 == tev[0] and tr1 == trv[0], k
    assert tr1, "25 decisions of 10 steps reach the 250-step limit"


def test_wrappers_and_the_checker_work_on_top():
    env = gym.make(endonav.ENV_ID, spec=SPEC, control_dt=CONTROL_DT)
    check_env(env.unwrapped, skip_render_check=True)
    env = gym.wrappers.RecordEpisodeStatistics(gym.wrappers.ClipAction(env))
    env.reset(seed=0)
    steps = 0
    done = False
    while not done:
        _, _, term, trunc, info = env.step(np.zeros(3))
        steps += 1
        done = term or trunc
    assert steps == 25 and info["episode"]["l"] == 25


@pytest.mark.parametrize("bad", [0.0, -CONTROL_DT, float("nan"), 1.5 * DT])
def test_bad_control_dt_is_a_value_error_naming_the_key(bad):
    with pytest.raises(ValueError, match="task.control_dt"):
        endonav.VesselNavEnv(control_dt=bad)
