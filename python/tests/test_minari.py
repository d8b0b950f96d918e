"""Minari: our `.npz` export in, `minari.load_dataset` out; and DataCollector recordings."""

import numpy as np
import pytest

import endonav
from endonav import datasets

minari = pytest.importorskip("minari")

SPEC = {"task": {"duration": 0.01}}  # 50 steps


@pytest.fixture(autouse=True)
def local_minari(tmp_path, monkeypatch):
    # Offline and private: datasets live under this test's folder.
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))


def test_npz_export_round_trip_through_minari(tmp_path, endonav_cli):
    # A real run from the CLI, exported to the D4RL-style .npz by the library's exporter.
    spec = tmp_path / "spec.toml"
    spec.write_text('[task]\nduration = 0.01\n[controller]\nkind = "scripted"\nschedule = [[0.0, -0.2, 0.0, 0.06]]\n')
    endonav_cli("run", "--spec", spec, "--seed", 3, "--out", tmp_path / "run")
    npz = tmp_path / "run.npz"
    episodes, transitions = endonav._endonav.export_npz(str(tmp_path / "run"), str(npz))
    assert (episodes, transitions) == (1, 50)

    datasets.npz_to_minari(npz, "endonav/roundtrip-v0", env_kwargs={"spec_file": str(spec)})
    ds = minari.load_dataset("endonav/roundtrip-v0")
    assert ds.total_episodes == 1 and ds.total_steps == 50
    ep = next(ds.iterate_episodes())
    with np.load(npz) as z:
        # The same transitions: T observations + the last next_observation, T actions, ...
        assert np.array_equal(ep.observations[:-1], z["observations"])
        assert np.array_equal(ep.observations[1:], z["next_observations"])
        assert np.array_equal(ep.actions, z["actions"])
        assert np.array_equal(ep.rewards, z["rewards"])
        assert np.array_equal(ep.terminations, z["terminals"])
        assert np.array_equal(ep.truncations, z["timeouts"])
    assert ep.truncations[-1] and not ep.truncations[:-1].any(), "the time limit ends it"


def test_npz_with_several_episodes_splits_at_terminals_and_timeouts(tmp_path):
    # The key contract of the export (docs/datasets.md), written by hand: 3 episodes of 4, 2, 3.
    rng = np.random.default_rng(0)
    n, d = 9, endonav.OBS_DIM
    obs = rng.normal(size=(n, d)).astype(np.float32)
    nxt = rng.normal(size=(n, d)).astype(np.float32)
    ends = np.zeros(n, bool)
    term, tout = ends.copy(), ends.copy()
    term[3], tout[5], tout[8] = True, True, True
    np.savez(
        tmp_path / "x.npz",
        observations=obs,
        next_observations=nxt,
        actions=rng.uniform(-1, 1, size=(n, 3)).astype(np.float32),
        rewards=rng.normal(size=n).astype(np.float32),
        terminals=term,
        timeouts=tout,
    )
    ds = datasets.npz_to_minari(tmp_path / "x.npz", "endonav/split-v0")
    ds = minari.load_dataset("endonav/split-v0")
    eps = list(ds.iterate_episodes())
    assert [len(e.rewards) for e in eps] == [4, 2, 3]
    assert np.array_equal(eps[1].observations, np.concatenate([obs[4:6], nxt[5:6]]))
    assert eps[0].terminations[-1] and not eps[0].truncations.any()


def test_datacollector_recording_loads_back_with_the_same_transitions():
    policy = lambda obs: np.array([0.5 * obs[11], 0.0, 0.0522])  # noqa: E731
    datasets.record("endonav/collected-v0", policy, seeds=[1, 2], spec=SPEC)
    ds = minari.load_dataset("endonav/collected-v0")
    assert ds.total_episodes == 2 and ds.total_steps == 100
    env = endonav.VesselNavEnv(spec=SPEC)
    for ep, seed in zip(ds.iterate_episodes(), [1, 2]):
        o, _ = env.reset(seed=seed)
        assert np.array_equal(ep.observations[0], o)
        for k in range(len(ep.rewards)):
            a = policy(o)
            assert np.array_equal(ep.actions[k], a)
            o, r, te, tr, _ = env.step(a)
            assert np.array_equal(ep.observations[k + 1], o) and ep.rewards[k] == r
            assert ep.terminations[k] == te and ep.truncations[k] == tr


def _batch(tmp_path, endonav_cli, overrides="", dtype="float32"):
    """A batch of 2 seeds × the `upstream` controller at control_dt = 10 dt, exported."""
    b = tmp_path / "b.toml"
    b.write_text(
        "seeds = [0, 1]\nduration = 0.02\nnpz = true\ncontrollers = [\"upstream\"]\nanatomies = [\"cylinder\"]\n"
        "[spec.task]\ncontrol_dt = 0.002\n" + overrides
    )
    endonav_cli("batch", b, "--out", tmp_path / "batch")
    npz = tmp_path / f"batch-{dtype}.npz"
    endonav._endonav.export_npz(str(tmp_path / "batch"), str(npz), dtype)
    return npz


def test_a_batch_dataset_recovers_its_environment_without_arguments(tmp_path, endonav_cli):
    npz = _batch(tmp_path, endonav_cli)
    ds = datasets.npz_to_minari(npz, "endonav/recover-v0")
    ds = minari.load_dataset("endonav/recover-v0")
    env = ds.recover_environment()
    # The spaces, element type included (float32 by default), are the dataset's.
    assert env.observation_space == ds.observation_space
    assert env.action_space == ds.action_space
    assert env.observation_space.dtype == np.float32 == ds.observation_space.dtype
    assert env.unwrapped.control_dt == pytest.approx(0.002, rel=1e-12)
    # Replaying the exactly kept applied actions reproduces every episode.
    for ep in ds.iterate_episodes():
        o, _ = env.reset(seed=int(ep.id))
        assert np.array_equal(o, ep.observations[0])
        applied = ep.infos["applied_actions"]
        assert applied.dtype == np.float64 and np.isnan(applied[-1]).all()
        for k in range(len(ep.rewards)):
            assert np.array_equal(np.float32(applied[k]), ep.actions[k])
            o, r, te, tr, _ = env.step(applied[k])
            assert np.array_equal(o, ep.observations[k + 1]) and np.float32(r) == ep.rewards[k]
        assert tr and len(ep.rewards) == 10, "0.02 s in decisions of 0.002 s"


def test_float64_datasets_hold_the_environments_values_exactly(tmp_path, endonav_cli):
    npz = _batch(tmp_path, endonav_cli, dtype="float64")
    datasets.npz_to_minari(npz, "endonav/exact-v0", dtype=np.float64)
    ds = minari.load_dataset("endonav/exact-v0")
    env = ds.recover_environment()
    assert env.observation_space == ds.observation_space and ds.observation_space.dtype == np.float64
    assert env.action_space == ds.action_space and ds.action_space.dtype == np.float64
    ep = next(ds.iterate_episodes())
    o, _ = env.reset(seed=0)
    for k in range(len(ep.rewards)):
        o, r, *_ = env.step(ep.actions[k])
        assert np.array_equal(o, ep.observations[k + 1])


def test_a_mixed_spec_batch_records_each_episodes_spec(tmp_path, endonav_cli):
    npz = _batch(
        tmp_path,
        endonav_cli,
        '[[overrides]]\nname = "wide"\nspec.anatomy.diameter = 4e-3\n'
        '[[overrides]]\nname = "narrow"\nspec.anatomy.diameter = 3e-3\n',
    )
    with np.load(npz) as z:
        assert len(z["specs"]) == 2
    datasets.npz_to_minari(npz, "endonav/mixed-v0")
    ds = minari.load_dataset("endonav/mixed-v0")
    assert ds.total_episodes == 4
    specs = ds.storage.metadata[datasets.SPECS_KEY]
    assert len(specs) == 2 and ds.env_spec.kwargs["spec"] == specs[0], "recover uses the first"
    assert sum("diameter = 0.004" in s for s in specs) == 1, "one spec per override"
    seen = set()
    for ep in ds.iterate_episodes():
        spec = datasets.episode_spec(ds, ep)
        seen.add(spec)
        env = datasets.episode_env(ds, ep)
        # The episode's own spec, whole (the resolved spec round-trips through TOML).
        assert env.spec_toml == spec
        assert env.observation_space == ds.observation_space
    assert seen == set(specs)
