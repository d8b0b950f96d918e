"""VesselNavVectorEnv: equal, step for step, to N single environments (autoreset included)."""

import gymnasium as gym
import numpy as np
import pytest

import endonav

# 20 steps per episode, random starts and targets: 50 steps cross two autoresets.
SPEC = {"task": {"duration": 0.004, "start": "random", "target": "random"}}


def single_rollouts(n, seed, actions):
    """What N independent `VesselNavEnv`s do under Gymnasium's next-step autoreset."""
    envs = [endonav.VesselNavEnv(spec=SPEC) for _ in range(n)]
    obs = np.array([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    done = np.zeros(n, bool)
    out = [(obs, np.zeros(n), np.zeros(n, bool), np.zeros(n, bool))]
    for a in actions:
        o, r, te, tr = [], [], [], []
        for i, e in enumerate(envs):
            if done[i]:
                ob, _ = e.reset()
                rew, term, trunc = 0.0, False, False
            else:
                ob, rew, term, trunc, _ = e.step(a[i])
            o.append(ob), r.append(rew), te.append(term), tr.append(trunc)
        done = np.array(te) | np.array(tr)
        out.append((np.array(o), np.array(r), np.array(te), np.array(tr)))
    return out


def test_vector_env_equals_n_single_envs():
    n, seed = 4, 100
    rng = np.random.default_rng(1)
    actions = rng.uniform(-0.5, 0.5, size=(50, n, 3))
    expected = single_rollouts(n, seed, actions)
    venv = endonav.VesselNavVectorEnv(num_envs=n, spec=SPEC)
    obs, _ = venv.reset(seed=seed)
    got = [(obs, np.zeros(n), np.zeros(n, bool), np.zeros(n, bool))]
    for a in actions:
        o, r, te, tr, _ = venv.step(a)
        got.append((o.copy(), r.copy(), te.copy(), tr.copy()))
    resets = 0
    for k, (g, e) in enumerate(zip(got, expected)):
        for name, x, y in zip(("obs", "reward", "terminated", "truncated"), g, e):
            assert np.array_equal(x, y), f"step {k}: {name} differs"
        resets += int(e[3].sum())
    assert resets >= 2 * n, "the episodes ended and were reset (20 steps each)"


def test_make_vec_uses_the_rust_vector_env():
    venv = gym.make_vec(endonav.ENV_ID, num_envs=3, vectorization_mode="vector_entry_point", spec=SPEC)
    assert isinstance(venv.unwrapped, endonav.VesselNavVectorEnv)
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (3, endonav.OBS_DIM)
    assert venv.action_space.shape == (3, 3)
    o, r, te, tr, _ = venv.step(np.zeros((3, 3)))
    assert o.shape == (3, endonav.OBS_DIM) and r.shape == (3,) and te.dtype == np.bool_


def assert_infos_equal(got, want, where):
    assert sorted(got) == sorted(want), f"{where}: keys {sorted(got)} vs {sorted(want)}"
    for k in want:
        assert got[k].dtype == want[k].dtype, f"{where}: {k} dtype {got[k].dtype} vs {want[k].dtype}"
        assert np.array_equal(got[k], want[k]), f"{where}: {k} {got[k]} vs {want[k]}"


def test_vector_infos_equal_gymnasiums_batching_of_the_single_envs():
    # Issue #18 item 3: the reference is Gymnasium's own SyncVectorEnv over N VesselNavEnvs
    # (next-step autoreset, its `_add_info` batching: dict of arrays with `_key` masks). Our
    # vector env must give the same keys, masks, values and dtypes on reset, on every step,
    # and on the steps that autoreset some sub-envs (50 steps, 20-step episodes).
    n, seed = 3, 40
    sync = gym.vector.SyncVectorEnv([lambda: endonav.VesselNavEnv(spec=SPEC) for _ in range(n)])
    venv = endonav.VesselNavVectorEnv(num_envs=n, spec=SPEC)
    o1, i1 = sync.reset(seed=seed)
    o2, i2 = venv.reset(seed=seed)
    assert np.array_equal(o1, o2)
    assert_infos_equal(i2, i1, "reset")
    rng = np.random.default_rng(3)
    resets = 0
    for k, a in enumerate(rng.uniform(-0.5, 0.5, size=(50, n, 3))):
        r1 = sync.step(a)
        r2 = venv.step(a)
        for x, y in zip(r1[:4], r2[:4]):
            assert np.array_equal(x, y), f"step {k}"
        assert_infos_equal(r2[4], r1[4], f"step {k}")
        resets += int(r1[4].get("_episode_seed", np.zeros(n, bool)).sum())
        assert "final_obs" not in r2[4], "next-step autoreset has no final_obs"
    assert resets >= 2 * n


def test_vector_outputs_are_writable_and_fresh():
    # Issue #18 item 3: `obs += 0` raised on the read-only buffers before.
    venv = endonav.VesselNavVectorEnv(num_envs=2, spec=SPEC)
    obs, info = venv.reset(seed=0)
    obs += 0
    o, r, te, tr, info = venv.step(np.zeros((2, 3)))
    o += 1.0
    r *= 2.0
    te |= True
    tr &= False
    info["d_target"] += 1.0
    o2, r2, te2, tr2, _ = venv.step(np.zeros((2, 3)))
    assert not te2.any(), "the env's state is not the caller's arrays"
    assert np.all(o2[:, 0] > 0) and np.all(o2[:, 0] < 1.0)


def test_normalized_vector_env_equals_normalized_single_envs():
    n = 2
    venv = endonav.VesselNavVectorEnv(num_envs=n, spec=SPEC, normalize=True, reward_scale=1e-3)
    envs = [endonav.VesselNavEnv(spec=SPEC, normalize=True, reward_scale=1e-3) for _ in range(n)]
    o, _ = venv.reset(seed=9)
    assert np.array_equal(o, [e.reset(seed=9 + i)[0] for i, e in enumerate(envs)])
    a = np.full((n, 3), 0.1)
    for _ in range(10):
        o, r, _, _, _ = venv.step(a)
        single = [e.step(a[i]) for i, e in enumerate(envs)]
        assert np.array_equal(o, [s[0] for s in single]) and np.array_equal(r, [s[1] for s in single])


def _vec_rollout(venv, actions):
    return [tuple(np.copy(x) for x in out[:4]) + ({k: v.copy() for k, v in out[4].items()},) for out in map(venv.step, actions)]


@pytest.mark.parametrize("trim", [1024, 4])
def test_a_pickled_vector_env_steps_identically(monkeypatch, trim):
    # Issue #18 item 3: pickled after 27 steps (sub-envs autoreset at different steps: random
    # starts and targets end some episodes early), the copy replays each sub-env's episode and
    # must then step bit for bit as the original, autoresets included. `trim = 4` drops the
    # logged actions no episode needs every 4 steps, so the replay starts mid-log.
    import pickle

    from endonav import vector

    monkeypatch.setattr(vector, "_TRIM_EVERY", trim)
    n = 3
    venv = gym.make_vec(endonav.ENV_ID, num_envs=n, vectorization_mode="vector_entry_point", spec=SPEC)
    venv.reset(seed=7, options={"target": [0.2, 0.0, 1.5e-3]})
    rng = np.random.default_rng(8)
    before = rng.uniform(-0.5, 0.5, size=(27, n, 3))
    after = rng.uniform(-0.5, 0.5, size=(30, n, 3))
    _vec_rollout(venv, before)
    if trim == 4:
        assert venv.unwrapped._log_base > 0, "the log was trimmed"
    copy = pickle.loads(pickle.dumps(venv))
    a, b = _vec_rollout(venv, after), _vec_rollout(copy, after)
    for k, (x, y) in enumerate(zip(a, b)):
        for u, v in zip(x[:4], y[:4]):
            assert np.array_equal(u, v), f"step {k}"
        assert_infos_equal(y[4], x[4], f"step {k}")


def test_async_vector_env_runs_the_env_in_subprocesses():
    # Subprocess vectorisation (Gymnasium's AsyncVectorEnv): equal to the in-process vector env.
    n = 2
    fns = [lambda: gym.make(endonav.ENV_ID, spec=SPEC) for _ in range(n)]
    avenv = gym.vector.AsyncVectorEnv(fns)
    try:
        venv = endonav.VesselNavVectorEnv(num_envs=n, spec=SPEC)
        o1, _ = avenv.reset(seed=3)
        o2, _ = venv.reset(seed=3)
        assert np.array_equal(o1, o2)
        a = np.full((n, 3), -0.1)
        for k in range(25):
            r1, r2 = avenv.step(a), venv.step(a)
            for x, y in zip(r1[:4], r2[:4]):
                assert np.array_equal(x, y), f"step {k}"
            assert_infos_equal(r2[4], r1[4], f"step {k}")
    finally:
        avenv.close()


def test_vector_env_rejects_bad_action_shapes():
    venv = endonav.VesselNavVectorEnv(num_envs=2, spec=SPEC)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((3, 3)))
