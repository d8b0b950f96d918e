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

from .env import OBSERVATION_NAMES, OBSERVATION_SCALE, VesselNavEnv

#: The keys the `.npz` export writes (D4RL's), all of them needed by the converter.
NPZ_KEYS = ("observations", "actions", "rewards", "terminals", "timeouts", "next_observations")


def npz_episodes(path) -> List[dict]:
    """Splits a D4RL-style `.npz` into episodes.

    An episode ends at a transition with `terminals` or `timeouts` set, where
    `infos/episode_id` changes (if present), or at the end of the file. Each episode is a dict
    with `observations` (T+1 rows: the T observations and the last `next_observations`),
    `actions`, `rewards`, `terminations`, `truncations` (T rows) and `seed` (from
    `infos/seed` if present, else None).
    """
    with np.load(path, allow_pickle=False) as z:
        missing = [k for k in NPZ_KEYS if k not in z.files]
        if missing:
            raise ValueError(f"{path}: not a D4RL-style export, missing {missing} (has {z.files})")
        d = {k: z[k] for k in NPZ_KEYS}
        episode_id = z["infos/episode_id"] if "infos/episode_id" in z.files else None
        seed = z["infos/seed"] if "infos/seed" in z.files else None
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
            }
        )
        start = e + 1
    return out


def npz_to_minari(
    path,
    dataset_id: str,
    *,
    max_gradient: float = 1.0,
    algorithm_name: Optional[str] = None,
    author: Optional[str] = None,
    description: Optional[str] = None,
    env_kwargs: Optional[dict] = None,
):
    """Converts our `.npz` export into the Minari dataset `dataset_id` and returns it.

    The spaces follow the arrays' dtypes (the export writes float32): observations
    Box(−inf, inf, (OBS_DIM,)), actions Box(±`max_gradient`, (3,)) — the applied gradient
    [T/m]. `env_kwargs` (if given) name the `endonav/VesselNav-v0` environment the data belongs
    to, recorded as the dataset's environment spec for evaluation.
    """
    import minari
    from minari.data_collector import EpisodeBuffer

    episodes = npz_episodes(path)
    if not episodes:
        raise ValueError(f"{path}: no transitions")
    obs_dtype = episodes[0]["observations"].dtype
    act_dtype = episodes[0]["actions"].dtype
    dim = episodes[0]["observations"].shape[1]
    obs_space = spaces.Box(-np.inf, np.inf, shape=(dim,), dtype=obs_dtype)
    act_space = spaces.Box(-max_gradient, max_gradient, shape=(3,), dtype=act_dtype)
    buffers = [
        EpisodeBuffer(
            id=i,
            seed=ep["seed"],
            observations=ep["observations"],
            actions=ep["actions"],
            rewards=ep["rewards"].tolist(),
            terminations=ep["terminations"].tolist(),
            truncations=ep["truncations"].tolist(),
        )
        for i, ep in enumerate(episodes)
    ]
    env = None
    if env_kwargs is not None:
        import dataclasses

        import gymnasium

        env = dataclasses.replace(gymnasium.spec("endonav/VesselNav-v0"), kwargs=dict(env_kwargs))
    ds = minari.create_dataset_from_buffers(
        dataset_id=dataset_id,
        buffer=buffers,
        env=env,
        algorithm_name=algorithm_name or "endonav export",
        author=author,
        description=description or _description(path),
        observation_space=obs_space,
        action_space=act_space,
    )
    return with_scales(ds)


def with_scales(ds):
    """`ds` with `observation_names` and `observation_scale` (`OBSERVATION_SCALE`, the env's
    `metadata` and the `.npz`'s `infos/observation_scale` alike) added to its metadata."""
    ds.storage.update_metadata(
        {"observation_names": list(OBSERVATION_NAMES), "observation_scale": OBSERVATION_SCALE.tolist()}
    )
    return ds


def _description(path) -> str:
    return (
        f"endonav D4RL-style export {path}, converted. Observation components: "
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


__all__ = ["NPZ_KEYS", "VesselNavEnv", "npz_episodes", "npz_to_minari", "record", "with_scales"]
