"""VesselNavEnv: Gymnasium's checker, seeding, and equality with the command line."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import endonav
from conftest import read_dataset

SHORT = {"task": {"duration": 0.02}}  # 100 steps of 2e-4 s


def test_check_env_passes():
    # Gymnasium's own checker: spaces, reset/step signatures, seeding determinism.
    env = gym.make(endonav.ENV_ID, spec=SHORT)
    check_env(env.unwrapped, skip_render_check=True)


def test_registered_id_builds_the_env_with_its_spaces():
    env = gym.make(endonav.ENV_ID, spec=SHORT)
    assert isinstance(env.unwrapped, endonav.VesselNavEnv)
    # Coil limit 1 T/m (paper Section IV, `[actuation] max_gradient` default).
    assert env.action_space.shape == (3,) and np.all(env.action_space.high == 1.0)
    assert env.observation_space.shape == (endonav.OBS_DIM,) == (len(endonav.OBSERVATION_NAMES),)
    obs, info = env.reset(seed=3)
    # Default start: x = 0.01 m on the axis (y = 0, z = 1.5 mm), target x = 0.45 m (DESIGN.md).
    assert obs[0] == 0.0 and obs[1:4] == pytest.approx([0.01, 0.0, 1.5e-3], abs=1e-12)
    assert obs[11] == pytest.approx(0.44, abs=1e-12)


def test_seeded_resets_are_deterministic_and_seeds_differ():
    env = endonav.VesselNavEnv(spec=SHORT, start="random", target="random")
    a, _ = env.reset(seed=11)
    b, _ = env.reset(seed=11)
    c, _ = env.reset(seed=12)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c), "random starts differ between seeds"


def test_time_limit_truncates_after_duration_over_dt_steps():
    env = endonav.VesselNavEnv(spec=SHORT)
    env.reset(seed=0)
    for k in range(100):
        _, _, term, trunc, _ = env.step(np.zeros(3))
        assert not term
        assert trunc == (k == 99), f"step {k}: 0.02 s / 2e-4 s = 100 steps"


def test_reset_option_target_moves_the_target():
    env = endonav.VesselNavEnv(spec=SHORT)
    obs, _ = env.reset(seed=0, options={"target": [0.02, 0.0, 1.5e-3]})
    assert obs[11] == pytest.approx(0.01, abs=1e-12) and obs[14] == pytest.approx(0.01, abs=1e-12)
    obs, _ = env.reset(seed=0)
    assert obs[11] == pytest.approx(0.44, abs=1e-12), "the option lasts one episode"


def test_bad_spec_is_a_value_error_naming_the_key():
    with pytest.raises(ValueError, match="anatomy.diameter"):
        endonav.VesselNavEnv(anatomy={"diameter": -1.0})


def test_dicts_cross_through_serde_unknown_keys_and_nulls_are_named():
    # A dict layer is handed to the simulator as it is (no TOML written in Python): numpy
    # values become plain numbers, an unknown key is refused naming it, a None is refused
    # naming the layer.
    env = endonav.VesselNavEnv(spec={"task": {"duration": np.float64(0.02), "start": np.array([0.05, 0.0, 0.0015])}})
    obs, _ = env.reset(seed=0)
    assert obs[1] == 0.05 and env.spec_toml.count("duration = 0.02") == 1
    with pytest.raises(ValueError, match="radios"):
        endonav.VesselNavEnv(spec={"robot": {"radios": 1e-4}})
    with pytest.raises(ValueError, match="spec"):
        endonav.VesselNavEnv(spec={"robot": {"radius": None}})


def test_rollout_equals_the_cli_run_of_the_same_spec_and_actions(tmp_path, endonav_cli):
    # The same spec (random start and target, seed 7) and the same per-step gradients: the CLI
    # replays them from a CSV, the environment receives them as actions. Levitation is off by
    # default, so the replayed (applied) gradient equals the commanded one: every row of
    # dataset.csv must equal the environment's state after that step, bit for bit.
    rng = np.random.default_rng(0)
    actions = rng.uniform(-0.3, 0.3, size=(100, 3))
    actions_csv = tmp_path / "actions.csv"
    with open(actions_csv, "w") as f:
        f.write("grad_bx,grad_by,grad_bz\n")
        for a in actions:
            f.write(",".join(repr(float(x)) for x in a) + "\n")
    spec = tmp_path / "spec.toml"
    spec.write_text(
        '[task]\nduration = 0.02\nstart = "random"\ntarget = "random"\n'
        f'[controller]\nkind = "replay"\nreplay = "{actions_csv}"\n'
    )
    endonav_cli("run", "--spec", spec, "--seed", 7, "--out", tmp_path / "run")
    rows, names = read_dataset(tmp_path / "run" / "dataset.csv")
    assert names[:12] == "t,x,y,z,v_x,v_y,v_z,v_fluid,grad_bx,grad_by,grad_bz,reward".split(",")

    env = endonav.VesselNavEnv(spec_file=str(spec), dtype=np.float64)
    env.reset(seed=7)
    got = []
    for k, a in enumerate(actions):
        obs, reward, term, trunc, _ = env.step(a)
        # Observation components 0-10 are the dataset's first 11 columns (docs/python.md).
        got.append(np.concatenate([obs[:11], [reward]]))
        if term or trunc:
            break
    got = np.array(got)
    assert got.shape == rows[:, :12].shape
    assert np.array_equal(got, rows[:, :12]), np.abs(got - rows[:, :12]).max(axis=0)


def test_paths_in_a_spec_file_are_relative_to_its_folder(tmp_path, monkeypatch):
    # A spec kept next to its mesh (relative `file = "tube.stl"`), opened from another
    # working directory: the mesh is found beside the spec, as `endonav run --spec` does.
    import shutil
    from pathlib import Path

    shipped = Path(__file__).resolve().parents[2] / "meshes"
    exp = tmp_path / "exp"
    exp.mkdir()
    shutil.copy(shipped / "cylinder.stl", exp / "tube.stl")
    shutil.copy(shipped / "cylinder.centerline.json", exp / "tube.centerline.json")
    spec = exp / "spec.toml"
    spec.write_text(
        '[anatomy]\nkind = "mesh"\nfile = "tube.stl"\ncenterline = "tube.centerline.json"\n'
        "[task]\nduration = 0.02\n"
    )
    monkeypatch.chdir(tmp_path)
    env = endonav.VesselNavEnv(spec_file=spec)
    obs, _ = env.reset(seed=0)
    assert np.all(np.isfinite(obs))


# Everything off but the contact: the robot coasts at 2 m/s out through the inlet (x = 0)
# from x = 0.01 m, in 0.005 s (25 steps).
LEAVING = {
    "forces": {"magnetic": False, "drag": False, "weight": False, "electrostatic": False},
    "task": {"start": [0.01, 0.0, 0.0015], "start_velocity": [-2.0, 0.0, 0.0], "duration": 0.1},
}


def test_leaving_the_vessel_is_terminated_with_exit_terminate_and_truncated_by_default():
    # Issue #18: `task.exit = "terminate"` makes leaving the vessel a failure (terminated), in
    # the single env and in the vector env; the default keeps the time-out (truncated).
    for rule, want_term in [("terminate", True), ("truncate", False)]:
        spec = {"forces": LEAVING["forces"], "task": dict(LEAVING["task"], exit=rule)}
        env = endonav.VesselNavEnv(spec=spec)
        env.reset(seed=0)
        for k in range(100):
            _, _, term, trunc, info = env.step(np.zeros(3))
            if term or trunc:
                break
        assert k < 40 and info["exited"], (rule, k)
        assert (term, trunc) == (want_term, not want_term), rule
        venv = endonav.VesselNavVectorEnv(num_envs=2, spec=spec)
        venv.reset(seed=0)
        for k in range(100):
            _, _, term, trunc, _ = venv.step(np.zeros((2, 3)))
            if term.any() or trunc.any():
                break
        assert list(term) == [want_term] * 2 and list(trunc) == [not want_term] * 2, rule


def test_normalize_divides_by_the_observation_scale_and_reward_scale_multiplies():
    # Issue #18 item 2: the same seeded episode raw and scaled; `normalize=True` must be the raw
    # observation divided by OBSERVATION_SCALE exactly, `reward_scale` the raw reward times it.
    spec = {"task": {"duration": 0.01, "start": "random", "target": "random"}}
    # float64: the simulator's values, so that the division can be checked exactly.
    raw = endonav.VesselNavEnv(spec=spec, dtype=np.float64)
    scaled = endonav.VesselNavEnv(spec=spec, normalize=True, reward_scale=2e-4, dtype=np.float64)
    o, _ = raw.reset(seed=5)
    n, _ = scaled.reset(seed=5)
    assert np.array_equal(n, o / endonav.OBSERVATION_SCALE)
    # float32 (the default): the float64 quotient, rounded once.
    n32, _ = endonav.VesselNavEnv(spec=spec, normalize=True).reset(seed=5)
    assert n32.dtype == np.float32 and np.array_equal(n32, (o / endonav.OBSERVATION_SCALE).astype(np.float32))
    rng = np.random.default_rng(2)
    for a in rng.uniform(-0.3, 0.3, size=(50, 3)):
        o, r, te, tr, info = raw.step(a)
        n, rn, ten, trn, info_n = scaled.step(a)
        assert np.array_equal(n, o / endonav.OBSERVATION_SCALE)
        assert rn == r * 2e-4 and (te, tr) == (ten, trn) and info == info_n
    # The scales are the ones the env's metadata (and the datasets', test_minari.py) carry; the
    # vessel radius of Table I (D = 3 mm) scales the lumen radius, the coil limit (1 T/m) the
    # gradient: the normalised lumen radius of the paper's tube is 1, a full gradient 1.
    assert raw.metadata["observation_scale"] == tuple(endonav.OBSERVATION_SCALE)
    assert n[18] == 1.0 and endonav.OBSERVATION_SCALE[8] == 1.0
    with pytest.raises(ValueError):
        endonav.OBSERVATION_SCALE[0] = 1.0  # read-only


def _rollout(env, actions):
    out = []
    for a in actions:
        obs, r, te, tr, info = env.step(a)
        out.append((obs, r, te, tr, info))
        if te or tr:
            out.append(("reset", *env.reset()))
    return out


def test_a_pickled_env_steps_identically_mid_episode():
    # Issue #18 item 3: the copy is re-created from its arguments and replays the episode from
    # its seed; it must then step bit for bit as the original, through the next (unseeded)
    # reset, whose episode seed both draw from the same carried generator. Reset options that
    # rebuild the model (here a shorter duration: 20 steps) are carried too.
    import pickle

    env = gym.make(endonav.ENV_ID, spec={"task": {"start": "random", "target": "random"}}, normalize=True)
    env.reset(seed=21, options={"duration": 0.004})
    rng = np.random.default_rng(4)
    before = rng.uniform(-0.3, 0.3, size=(13, 3))
    after = rng.uniform(-0.3, 0.3, size=(30, 3))
    _rollout(env, before)
    copy = pickle.loads(pickle.dumps(env))
    a, b = _rollout(env, after), _rollout(copy, after)
    assert any(isinstance(x[0], str) for x in a), "the 20-step episode ended and was reset"
    for x, y in zip(a, b):
        assert len(x) == len(y)
        for u, v in zip(x, y):
            assert np.array_equal(u, v) if isinstance(u, np.ndarray) else u == v
    # A fresh env pickles too (nothing to replay).
    fresh = pickle.loads(pickle.dumps(endonav.VesselNavEnv(spec=SHORT)))
    assert fresh.reset(seed=0)[0][11] == pytest.approx(0.44, abs=1e-12)


def test_the_datasets_carry_the_same_scales(tmp_path, endonav_cli, monkeypatch):
    # Issue #18 item 2: one set of scales in the env's metadata, the `.npz` export
    # (`infos/observation_scale`) and the Minari dataset's metadata.
    minari = pytest.importorskip("minari")
    from endonav import datasets

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    endonav_cli("run", "--spec", _short_spec(tmp_path), "--seed", 1, "--out", tmp_path / "run")
    npz = tmp_path / "run.npz"
    endonav._endonav.export_npz(str(tmp_path / "run"), str(npz))
    with np.load(npz) as z:
        assert z["infos/observation_scale"].dtype == np.float64
        assert np.array_equal(z["infos/observation_scale"], endonav.OBSERVATION_SCALE)
    datasets.npz_to_minari(npz, "endonav/scales-v0")
    meta = minari.load_dataset("endonav/scales-v0").storage.metadata
    assert meta["observation_scale"] == list(endonav.OBSERVATION_SCALE)
    assert meta["observation_names"] == list(endonav.OBSERVATION_NAMES)
    assert endonav.VesselNavVectorEnv.metadata["observation_scale"] == tuple(endonav.OBSERVATION_SCALE)


def _short_spec(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text("[task]\nduration = 0.01\n")
    return spec
