"""Minari datasets: from our D4RL-style `.npz` export, or recorded from the environment.

Both go through Minari's own API (`minari.create_dataset_from_buffers`,
`minari.DataCollector`), so `minari.load_dataset(dataset_id)` reads the result offline. Set
`MINARI_DATASETS_PATH` to choose where datasets are stored (Minari's default is
`~/.minari/datasets`).
"""

from __future__ import annotations

from typing import Any, Callable, Iterable, List, Optional

import numpy as np
from gymnasium import spaces

from .env import DEFAULT_DTYPE, OBSERVATION_NAMES, OBSERVATION_SCALE, VesselNavEnv, space_dtype

#: The keys the `.npz` export writes (D4RL's), all of them needed by the converter.
NPZ_KEYS = ("observations", "actions", "rewards", "terminals", "timeouts", "next_observations")

#: The environment id a dataset's env spec names: with the module prefix, so that
#: `gymnasium.make` (and `dataset.recover_environment()`) imports `endonav` itself.
ENV_SPEC_ID = "endonav:endonav/VesselNav-v0"

#: The dataset metadata key holding every distinct spec (TOML) of its episodes, in the order
#: of their `infos["spec_index"]`.
SPECS_KEY = "endonav_specs"


def npz_episodes(path) -> List[dict]:
    """Splits a D4RL-style `.npz` into episodes.

    An episode ends at a transition with `terminals` or `timeouts` set, where
    `infos/episode_id` changes (if present), or at the end of the file. Each episode is a dict
    with `observations` (T+1 rows: the T observations and the last `next_observations`),
    `actions`, `rewards`, `terminations`, `truncations` (T rows), `seed` (from
    `infos/seed` if present, else None), `applied_actions` (float64, T rows, from
    `infos/applied_actions`, else None) and `spec` (the episode's spec TOML from `specs`, else
    None).
    """
    with np.load(path, allow_pickle=False) as z:
        missing = [k for k in NPZ_KEYS if k not in z.files]
        if missing:
            raise ValueError(f"{path}: not a D4RL-style export, missing {missing} (has {z.files})")
        d = {k: z[k] for k in NPZ_KEYS}
        episode_id = z["infos/episode_id"] if "infos/episode_id" in z.files else None
        seed = z["infos/seed"] if "infos/seed" in z.files else None
        applied = z["infos/applied_actions"] if "infos/applied_actions" in z.files else None
        spec_index = z["infos/spec_index"] if "infos/spec_index" in z.files else None
        specs = [str(x) for x in z["specs"]] if "specs" in z.files else []
    n = len(d["rewards"])
    for k in NPZ_KEYS:
        if len(d[k]) != n:
            raise ValueError(f"{path}: `{k}` has {len(d[k])} rows, `rewards` has {n}")
    ends = np.asarray(d["terminals"], bool) | np.asarray(d["timeouts"], bool)
    if episode_id is not None and n > 1:
        ends[:-1] |= episode_id[1:] != episode_id[:-1]
    if n:
        ends[-1] = True
    out = []
    start = 0
    for e in np.flatnonzero(ends):
        sl = slice(start, e + 1)
        out.append(
            {
                "observations": np.concatenate([d["observations"][sl], d["next_observations"][e : e + 1]]),
                "actions": d["actions"][sl],
                "rewards": d["rewards"][sl],
                "terminations": np.asarray(d["terminals"][sl], bool),
                "truncations": np.asarray(d["timeouts"][sl], bool),
                "seed": None if seed is None else int(seed[start]),
                "applied_actions": None if applied is None else applied[sl],
                "spec": None if spec_index is None else specs[int(spec_index[start])],
            }
        )
        start = e + 1
    return out


def npz_to_minari(
    path,
    dataset_id: str,
    *,
    dtype: Any = DEFAULT_DTYPE,
    max_gradient: Optional[float] = None,
    algorithm_name: Optional[str] = None,
    author: Optional[str] = None,
    description: Optional[str] = None,
    env_kwargs: Optional[dict] = None,
):
    """Converts our `.npz` export into the Minari dataset `dataset_id` and returns it.

    Observations and actions are stored as `dtype` (float32 by default, for learning;
    `numpy.float64` needs an export with `--dtype float64` for exact observations), in the
    spaces `VesselNavEnv(dtype=dtype)` has: observations Box(−inf, inf, (OBS_DIM,)), actions
    Box(±max_gradient, (3,)), the applied gradient [T/m] (levitation included).
    `max_gradient` defaults to the episodes' spec's `[actuation] max_gradient`.

    The dataset recovers its environment: its env spec is `ENV_SPEC_ID` with the kwargs
    `{"spec": <the spec TOML>, "dtype": <dtype name>}`, so `dataset.recover_environment()`
    needs no argument. A batch mixing specs records each episode's: `infos["spec_index"]`
    indexes the dataset metadata's `endonav_specs` (`episode_spec`); `recover_environment()`
    then gives the *first* episode's environment (use `episode_env(dataset, episode)` for the
    others). `env_kwargs` (if given) replace the recorded kwargs.

    Per episode, `infos["applied_actions"]` keeps the applied gradients exactly (float64; row
    t the action of step t, the last row — with the final observation — NaN), and
    `infos["spec_index"]` the episode's spec.
    """
    import minari
    from minari.data_collector import EpisodeBuffer

    dt = space_dtype(dtype)
    episodes = npz_episodes(path)
    if not episodes:
        raise ValueError(f"{path}: no transitions")
    specs: List[str] = []
    for ep in episodes:
        if ep["spec"] is not None and ep["spec"] not in specs:
            specs.append(ep["spec"])
    first = episodes[0]["spec"]
    if max_gradient is None:
        max_gradient = _max_gradient(first) if first is not None else 1.0
    dim = episodes[0]["observations"].shape[1]
    obs_space = spaces.Box(-np.inf, np.inf, shape=(dim,), dtype=dt)
    act_space = spaces.Box(-max_gradient, max_gradient, shape=(3,), dtype=dt)
    buffers = []
    for i, ep in enumerate(episodes):
        t = len(ep["rewards"])
        applied = ep["applied_actions"]
        if applied is None:
            applied = np.asarray(ep["actions"], np.float64)
        infos = {
            "applied_actions": np.concatenate([applied, np.full((1, 3), np.nan)]),
            "spec_index": np.full(t + 1, specs.index(ep["spec"]) if ep["spec"] is not None else -1, np.int64),
        }
        buffers.append(
            EpisodeBuffer(
                id=i,
                seed=ep["seed"],
                observations=np.asarray(ep["observations"], dt),
                actions=np.asarray(applied if dt == np.float64 else ep["actions"], dt),
                rewards=ep["rewards"].tolist(),
                terminations=ep["terminations"].tolist(),
                truncations=ep["truncations"].tolist(),
                infos=infos,
            )
        )
    kwargs = env_kwargs
    if kwargs is None and first is not None:
        kwargs = {"spec": first, "dtype": dt.name}
    env = _env_spec(kwargs) if kwargs is not None else None
    ds = minari.create_dataset_from_buffers(
        dataset_id=dataset_id,
        buffer=buffers,
        env=env,
        algorithm_name=algorithm_name or "endonav export",
        author=author,
        description=description or _description(path, len(specs)),
        observation_space=obs_space,
        action_space=act_space,
    )
    ds.storage.update_metadata({SPECS_KEY: specs})
    return with_scales(ds)


def with_scales(ds):
    """`ds` with `observation_names` and `observation_scale` (`OBSERVATION_SCALE`, the env's
    `metadata` and the `.npz`'s `infos/observation_scale` alike) added to its metadata."""
    ds.storage.update_metadata(
        {"observation_names": list(OBSERVATION_NAMES), "observation_scale": OBSERVATION_SCALE.tolist()}
    )
    return ds


def _env_spec(kwargs: dict):
    """The registered `endonav/VesselNav-v0` spec under `ENV_SPEC_ID`, with `kwargs`."""
    import dataclasses

    import gymnasium

    return dataclasses.replace(gymnasium.spec("endonav/VesselNav-v0"), id=ENV_SPEC_ID, kwargs=dict(kwargs))


def _max_gradient(spec_toml: str) -> float:
    """`[actuation] max_gradient` of a complete spec [T/m]."""
    from . import _endonav

    return _endonav.Sim(None, [("toml", "dataset spec", spec_toml)]).max_gradient


def episode_spec(dataset, episode) -> Optional[str]:
    """The spec (TOML) episode `episode` (an id or a Minari `EpisodeData`) was recorded with,
    from its `infos["spec_index"]` and the dataset's `endonav_specs` (None if not recorded)."""
    if isinstance(episode, (int, np.integer)):
        episode = next(iter(dataset.iterate_episodes([int(episode)])))
    specs = dataset.storage.metadata.get(SPECS_KEY) or []
    i = int(np.asarray(episode.infos["spec_index"])[0]) if "spec_index" in episode.infos else -1
    return specs[i] if 0 <= i < len(specs) else None


def episode_env(dataset, episode, **kwargs) -> VesselNavEnv:
    """The environment of episode `episode` of a (possibly mixed-spec) dataset, with the
    dataset's observation dtype; `kwargs` go to `VesselNavEnv`."""
    spec = episode_spec(dataset, episode)
    if spec is None:
        raise ValueError(f"episode {episode}: the dataset records no spec for it")
    kwargs.setdefault("dtype", dataset.observation_space.dtype)
    return VesselNavEnv(spec=spec, **kwargs)


def _description(path, n_specs: int = 1) -> str:
    mixed = f" Episodes of {n_specs} specs (infos spec_index)." if n_specs > 1 else ""
    return (
        f"endonav D4RL-style export {path}, converted.{mixed} Observation components: "
        + ", ".join(OBSERVATION_NAMES)
        + ". Actions: applied magnetic gradient [T/m]. Reward: eq. 26."
    )


def record(
    dataset_id: str,
    policy: Callable[[np.ndarray], Any],
    seeds: Iterable[int],
    *,
    algorithm_name: str = "policy",
    author: Optional[str] = None,
    description: Optional[str] = None,
    **env_kwargs,
):
    """Records one episode per seed of `VesselNavEnv(**env_kwargs)` driven by `policy`
    (observation → commanded gradient [T/m]) with `minari.DataCollector`; returns the dataset.
    """
    import gymnasium
    import minari

    env = minari.DataCollector(gymnasium.make("endonav/VesselNav-v0", **env_kwargs))
    for s in seeds:
        obs, _ = env.reset(seed=int(s))
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(policy(obs))
            done = terminated or truncated
    ds = env.create_dataset(
        dataset_id=dataset_id,
        algorithm_name=algorithm_name,
        author=author,
        description=description or "endonav VesselNav-v0 episodes recorded with minari.DataCollector",
    )
    env.close()
    return with_scales(ds)


__all__ = ["ENV_SPEC_ID", "NPZ_KEYS", "SPECS_KEY", "VesselNavEnv", "episode_env", "episode_spec", "npz_episodes", "npz_to_minari", "record", "with_scales"]
