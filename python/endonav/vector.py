"""`VesselNavVectorEnv`: N simulations stepped inside Rust in one call, GIL released."""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Union

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _endonav, _spec
from .env import DEFAULT_DTYPE, OBS_DIM, OBSERVATION_SCALE, action_space, episode_seed, observation_space, space_dtype, with_scales

#: Every this many steps the action log kept for pickling drops what no episode needs.
_TRIM_EVERY = 1024


class VesselNavVectorEnv(VectorEnv):
    """`num_envs` copies of `VesselNavEnv` over one compiled model, stepped in parallel by Rust.

    It is step-for-step equal to `num_envs` single environments in Gymnasium's
    `SyncVectorEnv`: `reset(seed=s)` seeds sub-environment i with `s + i` (Gymnasium's
    convention); a sub-environment whose episode ended is reset on the next `step` call ("next
    step" autoreset: that call ignores its action and returns its first observation, reward 0,
    not terminated, not truncated), with an episode seed drawn from its own generator exactly
    as `VesselNavEnv.reset()` draws it.

    `info` is the single environments' infos batched as Gymnasium does (`docs/python.md`): a
    key is present when some sub-environment has it, as an array of `num_envs` with the boolean
    mask `_key` saying which; a step carries `d_target`, `contact_force` and `exited` for the
    sub-environments that stepped and `episode_seed` for those it reset. With next-step
    autoreset there is no `final_obs`/`final_info`: the step that ends an episode returns its
    last observation and info itself. The arrays returned are fresh and writable.

    Keyword arguments are those of `VesselNavEnv` (no per-episode spec options: one model). It
    pickles as `VesselNavEnv` does (each sub-environment's episode replayed from its seed and
    actions).
    """

    metadata = with_scales({"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP})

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
        normalize: bool = False,
        reward_scale: float = 1.0,
    ):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        self._kwargs = dict(
            num_envs=num_envs,
            scenario=scenario,
            spec=spec,
            spec_file=spec_file,
            anatomy=anatomy,
            obstacles=obstacles,
            target=target,
            start=start,
            duration=duration,
            control_dt=control_dt,
            dtype=dtype,
            normalize=normalize,
            reward_scale=reward_scale,
        )
        self.render_mode = None
        self.normalize = bool(normalize)
        self.reward_scale = float(reward_scale)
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
        # For pickling: the seeds and target option of the last `reset`, and the actions of
        # every step since, from step `_log_base` on; sub-env i's episode began at step
        # `_ep_start[i]` (0: at `reset`; k > 0: it was autoreset by step k − 1).
        self._reset_args: Optional[tuple] = None
        self._log: List[np.ndarray] = []
        self._log_base = 0
        self._steps = 0
        self._ep_start = np.zeros(self.num_envs, dtype=np.int64)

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
            target = None if target is None else list(target)
        ep = []
        for i, s in enumerate(seeds):
            if s is not None:
                self._rngs[i] = seeding.np_random(int(s))[0]
                ep.append(int(s))
            else:
                ep.append(episode_seed(self._rngs[i]))
        self.episode_seeds = np.array(ep, dtype=np.uint64)
        obs = self._observe(self._sim.reset(ep, target))
        self._needs_reset[:] = False
        self._reset_args = (ep, target)
        self._log, self._log_base, self._steps = [], 0, 0
        self._ep_start[:] = 0
        info = {"episode_seed": np.array(ep, dtype=np.int64), "_episode_seed": np.ones(self.num_envs, dtype=bool)}
        return obs, info

    def _observe(self, raw) -> np.ndarray:
        obs = np.frombuffer(raw, dtype=np.float64).reshape(self.num_envs, OBS_DIM)
        if self.normalize:
            obs /= OBSERVATION_SCALE
        return obs.astype(self.dtype, copy=False)

    def step(self, actions):
        a = np.array(actions, dtype=np.float64, order="C")  # a copy: kept in the log
        if a.shape != (self.num_envs, 3):
            raise ValueError(f"actions must have shape ({self.num_envs}, 3), got {a.shape}")
        reset_seeds = None
        resetting = self._needs_reset
        if resetting.any():
            reset_seeds = [None] * self.num_envs
            for i in np.flatnonzero(resetting):
                s = episode_seed(self._rngs[i])
                reset_seeds[i] = s
                self.episode_seeds[i] = s
        obs, rew, term, trunc = self._sim.step(a.tobytes(), reset_seeds)
        self._log.append(a)
        self._steps += 1
        obs = self._observe(obs)
        rewards = np.frombuffer(rew, dtype=np.float64)
        if self.reward_scale != 1.0:
            rewards *= self.reward_scale
        terminated = np.frombuffer(term, dtype=np.bool_)
        truncated = np.frombuffer(trunc, dtype=np.bool_)
        info = self._infos(resetting, reset_seeds)
        if reset_seeds is not None:
            self._ep_start[resetting] = self._steps
        if self._steps % _TRIM_EVERY == 0:
            drop = int(self._ep_start.min()) - self._log_base
            if drop > 0:
                del self._log[:drop]
                self._log_base += drop
        self._needs_reset = terminated | truncated
        return obs, rewards, terminated, truncated, info

    def _infos(self, resetting: np.ndarray, reset_seeds: Optional[list]) -> dict:
        """What `SyncVectorEnv` makes of the single envs' infos: `d_target`, `contact_force`,
        `exited` where a sub-env stepped, `episode_seed` where it was reset, each with its
        `_key` mask and zeros where the mask is false."""
        info = {}
        if reset_seeds is None:
            ex, d, f = self._sim.infos()
            mask = np.ones(self.num_envs, dtype=bool)
            info["d_target"] = np.frombuffer(d, dtype=np.float64)
            info["_d_target"] = mask
            info["contact_force"] = np.frombuffer(f, dtype=np.float64)
            info["_contact_force"] = mask.copy()
            info["exited"] = np.frombuffer(ex, dtype=np.bool_)
            info["_exited"] = mask.copy()
            return info
        stepped = ~resetting
        if stepped.any():
            ex, d, f = self._sim.infos()
            for key, raw, dtype in (("d_target", d, np.float64), ("contact_force", f, np.float64), ("exited", ex, np.bool_)):
                v = np.frombuffer(raw, dtype=dtype)
                v[resetting] = 0
                info[key] = v
                info["_" + key] = stepped.copy()
        seeds = np.zeros(self.num_envs, dtype=np.int64)
        seeds[resetting] = [reset_seeds[i] for i in np.flatnonzero(resetting)]
        info["episode_seed"] = seeds
        info["_episode_seed"] = resetting.copy()
        return info

    def __getstate__(self) -> dict:
        return {
            "kwargs": self._kwargs,
            "spec": getattr(self, "spec", None),
            "rngs": self._rngs,
            "episode_seeds": self.episode_seeds,
            "needs_reset": self._needs_reset,
            "reset_args": self._reset_args,
            "log": self._log,
            "log_base": self._log_base,
            "steps": self._steps,
            "ep_start": self._ep_start,
        }

    def __setstate__(self, state: dict) -> None:
        self.__init__(**state["kwargs"])
        if state["spec"] is not None:
            self.spec = state["spec"]
        self._rngs = state["rngs"]
        if state["reset_args"] is None:
            return
        seeds, target = state["reset_args"]
        base, start, ep_seeds = state["log_base"], state["ep_start"], state["episode_seeds"]
        # Every sub-env's current episode, replayed: from the logged step `base` on, a sub-env
        # whose episode began later is reset with that episode's seed on every step before it
        # (the last of these resets is the autoreset it had), then stepped with its actions.
        if base == 0:
            self._sim.reset([int(s) for s in seeds], target)
        else:
            self._sim.reset([int(s) for s in ep_seeds], None)
        for k, a in enumerate(state["log"], start=base):
            later = start > k
            reset = [int(ep_seeds[i]) if later[i] else None for i in range(self.num_envs)] if later.any() else None
            self._sim.step(a.tobytes(), reset)
        self.episode_seeds = ep_seeds.copy()
        self._needs_reset = state["needs_reset"].copy()
        self._reset_args = state["reset_args"]
        self._log = list(state["log"])
        self._log_base, self._steps = base, state["steps"]
        self._ep_start = start.copy()

    def close_extras(self, **kwargs):
        self._sim = None
