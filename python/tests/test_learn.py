"""The learning example's core (examples/python/cem.py): one CEM iteration improves the policy."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

import endonav

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "python"))
import cem  # noqa: E402

# The example's task, cut to 0.2 s (20 decisions at 100 Hz): a tiny budget.
TINY = dict(cem.TASK, task=dict(cem.TASK["task"], duration=0.2))


def test_one_cem_iteration_improves_the_mean_return_on_fixed_seeds():
    # From the zero policy (no gradient beyond the levitation toggle's: the flow carries the
    # robot downstream, away from the target), one iteration of 12 candidates × 2 seeded episodes; the refitted mean must score
    # better than the old one on the same seeds. An update that took the worst candidates, or
    # ignored the scores, fails this (tried: reversing the sort order makes it fail).
    seeds = [0, 1]
    before, _ = cem.score(np.zeros(cem.N_PARAMS), seeds, TINY)
    venv = cem.make_env(12 * len(seeds), TINY)
    assert venv.control_dt == pytest.approx(0.01) and venv.control_dt == pytest.approx(50 * venv.dt)
    mean, std, scores = cem.cem_iteration(
        np.zeros(cem.N_PARAMS), cem.initial_std(), venv, seeds, np.random.default_rng(0)
    )
    after, _ = cem.score(mean, seeds, TINY)
    assert scores.shape == (12,) and np.all(std >= 0.02)
    assert after > before, (before, after, np.sort(scores))


def test_evaluate_takes_one_decision_per_control_period_and_stops_at_the_episode_end():
    # A policy that counts its calls: 0.2 s at 0.01 s per decision is 20 decisions per episode,
    # one call per decision for the whole batch; the returns are those of the single env's 20
    # decisions (each the sum of 50 physics steps' rewards, `[task] control_dt`).
    calls = []

    def policy(obs):
        calls.append(obs.copy())
        return np.zeros((len(obs), 3))

    venv = cem.make_env(2, TINY)
    returns, reached = cem.evaluate(venv, policy, [3, 4])
    assert len(calls) == 20 and not reached.any()
    env = endonav.VesselNavEnv(spec=TINY, normalize=True, reward_scale=cem.REWARD_SCALE)
    env.reset(seed=3)
    total, k = 0.0, 0
    while True:
        _, r, te, tr, _ = env.step(np.zeros(3))
        total, k = total + r, k + 1
        if te or tr:
            break
    assert k == 20 and returns[0] == pytest.approx(total, rel=1e-12)


def test_the_exported_onnx_policy_computes_the_policy_from_raw_observations(tmp_path, endonav_cli):
    onnx = pytest.importorskip("onnx")
    from onnx.reference import ReferenceEvaluator

    rng = np.random.default_rng(5)
    params = rng.normal(scale=0.5, size=cem.N_PARAMS)
    path = tmp_path / "policy.onnx"
    assert cem.export_onnx(params, str(path))
    env = endonav.VesselNavEnv(spec=TINY)
    raw, _ = env.reset(seed=2)
    (got,) = ReferenceEvaluator(onnx.load(str(path))).run(None, {"obs": raw[None, :].astype(np.float32)})
    want = cem.act(params[None, :], (raw / endonav.OBSERVATION_SCALE)[None, :])
    # float32 inference of a 20-term dot product then tanh: ~1e-7 relative.
    assert got.shape == (1, 3) and np.allclose(got, want, rtol=1e-5, atol=1e-6), (got, want)
    # And the CLI runs it: its first step's gradient is the policy's at the start state.
    spec = tmp_path / "spec.toml"
    spec.write_text(f'[task]\nduration = 0.002\n[controller]\nkind = "onnx"\npolicy = "{path}"\n')
    endonav_cli("run", "--spec", spec, "--seed", 2, "--out", tmp_path / "run")
    from conftest import read_dataset

    rows, _ = read_dataset(tmp_path / "run" / "dataset.csv")
    start = json.loads((tmp_path / "run" / "summary.json").read_text())["start_position"]
    env = endonav.VesselNavEnv(spec=spec.read_text().split("[controller]")[0])
    raw, _ = env.reset(seed=2)
    assert np.allclose(raw[1:4], start)
    want = cem.act(params[None, :], (raw / endonav.OBSERVATION_SCALE)[None, :])[0]
    assert rows[0, 8:11] == pytest.approx(want, rel=1e-5, abs=1e-6)
