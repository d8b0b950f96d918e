"""`VesselNavVectorEnv`: N simulations stepped inside Rust in one call, GIL released."""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Union

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _endonav, _spec
from .env import DEFAULT_DTYPE, OBS_DIM, action_space, episode_seed, observation_space, space_dtype


class VesselNavVectorEnv(VectorEnv):
    """`num_envs` copies of `VesselNavEnv` over one compiled model, stepped in parallel by Rust.

    It is step-for-step equal to `num_envs` single environments: `reset(seed=s)` seeds
    sub-environment i with `s + i` (Gymnasium's convention); a sub-environment whose episode
    ended is reset on the next `step` call ("next step" autoreset: that call ignores its
    action and returns its first observation, reward 0, not terminated, not truncated), with
    an episode seed drawn from its own generator exactly as `VesselNavEnv.reset()` draws it.

    Keyword arguments are those of `VesselNavEnv` (no per-episode spec options: one model).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        scenario: Optional[str] = None,
        spec: Any = None,
        spec_file: Any = None,
        anatomy: Any = None,
        obstacles: Any = None,
        target: Any = None,
        start: Any = None,
        duration: Optional[float] = None,
        render_mode: Optional[str] = None,
        control_dt: Optional[float] = None,
        dtype: Any = DEFAULT_DTYPE,
    ):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        self.render_mode = None
        layers = _spec.layers(spec, spec_file, anatomy, obstacles, target, start, duration, control_dt)
        self._sim = _endonav.VecSim(int(num_envs), scenario, layers)
        self.num_envs = int(num_envs)
        self.max_gradient = self._sim.max_gradient
        self.dt = self._sim.dt
        #: One `step` holds each action this long [s] (`[task] control_dt`; = dt unset).
        self.control_dt = self._sim.control_dt
        self.dtype = space_dtype(dtype)
        self.single_observation_space = observation_space(self.dtype)
        self.single_action_space = action_space(self.max_gradient, self.dtype)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs: List[np.random.Generator] = [seeding.np_random()[0] for _ in range(self.num_envs)]
        self._needs_reset = np.zeros(self.num_envs, dtype=bool)
        self.episode_seeds = np.zeros(self.num_envs, dtype=np.uint64)

    def reset(
        self,
        *,
        seed: Union[int, Sequence[Optional[int]], None] = None,
        options: Optional[dict] = None,
    ):
        if seed is None:
            seeds: List[Optional[int]] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} environments")
        target = None
        if options:
            unknown = set(options) - {"target"}
            if unknown:
                raise ValueError(f"unknown reset options {sorted(unknown)} (the vector env has one model)")
            target = _spec.fixed_point(options["target"])
        ep = []
        for i, s in enumerate(seeds):
            if s is not None:
                self._rngs[i] = seeding.np_random(int(s))[0]
                ep.append(int(s))
            else:
                ep.append(episode_seed(self._rngs[i]))
        self.episode_seeds = np.array(ep, dtype=np.uint64)
        obs = np.frombuffer(self._sim.reset(ep, target), dtype=np.float64).reshape(self.num_envs, OBS_DIM)
        obs = obs.astype(self.dtype, copy=False)
        self._needs_reset[:] = False
        return obs, {}

    def step(self, actions):
        a = np.ascontiguousarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 3):
            raise ValueError(f"actions must have shape ({self.num_envs}, 3), got {a.shape}")
        reset_seeds = None
        if self._needs_reset.any():
            reset_seeds = [None] * self.num_envs
            for i in np.flatnonzero(self._needs_reset):
                s = episode_seed(self._rngs[i])
                reset_seeds[i] = s
                self.episode_seeds[i] = s
        obs, rew, term, trunc = self._sim.step(a.tobytes(), reset_seeds)
        obs = np.frombuffer(obs, dtype=np.float64).reshape(self.num_envs, OBS_DIM)
        obs = obs.astype(self.dtype, copy=False)
        rewards = np.frombuffer(rew, dtype=np.float64)
        terminated = np.frombuffer(term, dtype=np.bool_)
        truncated = np.frombuffer(trunc, dtype=np.bool_)
        self._needs_reset = terminated | truncated
        return obs, rewards, terminated, truncated, {}

    def close_extras(self, **kwargs):
        self._sim = None
