"""`VesselNavEnv`: one magnetic micro-robot in one vessel, as a Gymnasium environment."""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _endonav, _spec

OBS_DIM = _endonav.OBS_DIM
OBSERVATION_NAMES = tuple(_endonav.observation_names())
#: A characteristic scale of each observation component, in its unit (`docs/python.md`,
#: `endonav::task::OBSERVATION_SCALE`): `obs / OBSERVATION_SCALE` is of order one on the
#: paper's task; `normalize=True` returns exactly that. Read-only.
OBSERVATION_SCALE = np.array(_endonav.observation_scale(), dtype=np.float64)
OBSERVATION_SCALE.flags.writeable = False
SEED_BOUND = 2**63 - 1


#: The spaces' default element type (learners take float32; `dtype=numpy.float64` gives the
#: simulator's values exactly).
DEFAULT_DTYPE = np.float32


def space_dtype(dtype) -> np.dtype:
    """`dtype` (a numpy dtype or its name) checked: float32 or float64."""
    d = np.dtype(dtype)
    if d not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise ValueError(f"dtype {dtype!r}: expected float32 or float64")
    return d


def observation_space(dtype=DEFAULT_DTYPE) -> spaces.Box:
    """The observation space: `OBS_DIM` values of `dtype`, unbounded (`docs/python.md`)."""
    return spaces.Box(-np.inf, np.inf, shape=(OBS_DIM,), dtype=space_dtype(dtype))


def action_space(max_gradient: float, dtype=DEFAULT_DTYPE) -> spaces.Box:
    """The action space: the commanded gradient (∇B_x, ∇B_y, ∇B_z) within the coil limit [T/m]."""
    return spaces.Box(-max_gradient, max_gradient, shape=(3,), dtype=space_dtype(dtype))


def currents_space(max_currents, dtype=DEFAULT_DTYPE) -> spaces.Box:
    """The action space of `[actuation] mode = "currents"`: one current per coil within its limit [A]."""
    d = space_dtype(dtype)
    high = np.asarray(max_currents, dtype=d)
    return spaces.Box(-high, high, dtype=d)


def field_space(max_gradient: float, dtype=DEFAULT_DTYPE) -> spaces.Box:
    """The action space of `[actuation] mode = "field"`: the commanded gradient within the coil
    limit [T/m], then the direction of the field at the robot (any length, each component in
    [-1, 1]; all zero: the spec's `field_direction`, or along the gradient)."""
    d = space_dtype(dtype)
    high = np.array([max_gradient] * 3 + [1.0] * 3, dtype=d)
    return spaces.Box(-high, high, dtype=d)


def with_scales(base: dict) -> dict:
    """`base` with the observation's names and scales (the same as the datasets' metadata)."""
    return dict(base, observation_names=OBSERVATION_NAMES, observation_scale=tuple(OBSERVATION_SCALE.tolist()))


def episode_seed(rng: np.random.Generator) -> int:
    """The simulator seed of an episode reset without an explicit seed."""
    return int(rng.integers(0, SEED_BOUND))


class VesselNavEnv(gym.Env):
    """Navigate the robot to the target with magnetic gradients.

    - action: commanded gradient [T/m], Box(±max_gradient, (3,)); the simulator adds the
      levitation gradient if `[actuation] levitation` is on and saturates each component at the
      coil limit (`[actuation] max_gradient`, 1 T/m by default); with `[actuation] mode =
      "currents"` the coil currents [A], Box(±max_current per coil, (n,)); with `mode = "field"`
      the gradient, then the field's direction at the robot, Box(±max_gradient³ × ±1³, (6,))
      (`docs/coils.md`);
    - spaces of `dtype` (float32 by default, for learning; `numpy.float64` for the simulator's
      values exactly); the action is taken as float64 either way;
    - observation: the vector of `endonav::task::Observation::vector` (see `OBSERVATION_NAMES` and
      `docs/python.md`), the same as the `.npz` export writes;
    - reward: eq. 26 (5000·Δd − 1e6·‖F_c‖, +5000 on reaching the target);
    - terminated: the target was reached (or the robot left the vessel with `[task] exit =
      "terminate"`); truncated: `task.duration` elapsed or the robot left the vessel (no
      TimeLimit wrapper is needed);
    - `normalize=True`: observations divided by `OBSERVATION_SCALE`; `reward_scale`: a factor
      on every reward (`docs/python.md` recommends settings).

    It pickles: `pickle.loads(pickle.dumps(env))` is re-created from its constructor arguments
    and, mid-episode, reset with the episode's seed and stepped through the episode's actions
    again, so the copy steps exactly as the original (the random generator is carried along).

    Spec arguments lay over the defaults in the order of `endonav run`: `scenario` preset ←
    `spec_file` ← `spec` (TOML text, dict or path) ← `anatomy`, `obstacles`, `target`, `start`,
    `duration`, `control_dt` (`[task] control_dt` [s]: one `step` holds the action for
    control_dt/dt physics steps and returns their summed reward; docs/python.md, "Control
    rate"). `reset(options=...)` takes the same keys: `target` alone moves the target for
    that episode; any other key rebuilds the simulator with those layers added.
    """

    metadata = with_scales({"render_modes": []})

    def __init__(
        self,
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
        self.render_mode = render_mode
        self.normalize = bool(normalize)
        self.reward_scale = float(reward_scale)
        self._scenario = scenario
        self._layers = _spec.layers(spec, spec_file, anatomy, obstacles, target, start, duration, control_dt)
        self._extra: list = []  # layers added by reset options
        self._sim = _endonav.Sim(scenario, self._layers)
        self.max_gradient = self._sim.max_gradient
        self.dt = self._sim.dt
        #: One `step` holds the action this long [s] (`control_dt`, `[task] control_dt`; = dt unset).
        self.control_dt = self._sim.control_dt
        #: The spaces' element type (`dtype`: float32 by default, float64 exact).
        self.dtype = space_dtype(dtype)
        self.observation_space = observation_space(self.dtype)
        self.actuation_mode = self._sim.actuation_mode
        if self.actuation_mode == "currents":
            self.action_space = currents_space(self._sim.max_currents, self.dtype)
        elif self.actuation_mode == "field":
            self.action_space = field_space(self.max_gradient, self.dtype)
        else:
            self.action_space = action_space(self.max_gradient, self.dtype)
        self.episode_seed: Optional[int] = None
        self._target: Optional[list] = None  # this episode's target option [m]
        self._actions: list = []  # this episode's actions, for pickling

    @property
    def spec_toml(self) -> str:
        """The complete resolved spec (TOML)."""
        return self._sim.spec_toml

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        target = None
        if options:
            options = dict(options)
            if "target" in options:
                # Coordinates move the target of this episode; a keyword recompiles the spec.
                target = _spec.fixed_point(options["target"])
                if target is not None:
                    del options["target"]
            if options:
                extra = _spec.layers(
                    options.pop("spec", None),
                    options.pop("spec_file", None),
                    options.pop("anatomy", None),
                    options.pop("obstacles", None),
                    options.pop("target", None),
                    options.pop("start", None),
                    options.pop("duration", None),
                )
                if options:
                    raise ValueError(f"unknown reset options {sorted(options)}")
                self._extra = extra
                self._sim = _endonav.Sim(self._scenario, self._layers + extra)
        self.episode_seed = seed if seed is not None else episode_seed(self.np_random)
        self._target = None if target is None else list(target)
        self._actions = []
        obs = self._observe(self._sim.reset(self.episode_seed, self._target))
        return obs, {"episode_seed": self.episode_seed}

    def _observe(self, obs: list) -> np.ndarray:
        o = np.array(obs, dtype=np.float64)
        if self.normalize:
            o = o / OBSERVATION_SCALE
        return o.astype(self.dtype, copy=False)

    def step(self, action):
        if self.actuation_mode == "currents":
            a = np.asarray(action, dtype=np.float64).reshape(self.action_space.shape).tolist()
            out = self._sim.step_currents(a)
        elif self.actuation_mode == "field":
            a = np.asarray(action, dtype=np.float64).reshape(6).tolist()
            out = self._sim.step_field(a[:3], a[3:])
        else:
            a = np.asarray(action, dtype=np.float64).reshape(3).tolist()
            out = self._sim.step(a)
        self._actions.append(a)
        obs, reward, terminated, truncated, exited, d_target, f_contact = out
        if self.reward_scale != 1.0:
            reward *= self.reward_scale
        info = {"d_target": d_target, "contact_force": f_contact, "exited": exited}
        return self._observe(obs), reward, terminated, truncated, info

    def __getstate__(self) -> dict:
        # What re-creates the environment: its arguments, the layers of reset options, the
        # generators, and the episode (seed, target option, actions) to replay.
        return {
            "kwargs": self._kwargs,
            "extra": self._extra,
            "spec": getattr(self, "spec", None),
            "np_random": self._np_random,
            "np_random_seed": self._np_random_seed,
            "episode": None if self.episode_seed is None else (self.episode_seed, self._target, self._actions),
        }

    def __setstate__(self, state: dict) -> None:
        self.__init__(**state["kwargs"])
        if state["spec"] is not None:
            self.spec = state["spec"]
        self._np_random = state["np_random"]
        self._np_random_seed = state["np_random_seed"]
        if state["extra"]:
            self._extra = state["extra"]
            self._sim = _endonav.Sim(self._scenario, self._layers + self._extra)
        if state["episode"] is not None:
            seed, target, actions = state["episode"]
            self.episode_seed, self._target = seed, target
            self._sim.reset(seed, target)
            for a in actions:
                if self.actuation_mode == "currents":
                    self._sim.step_currents(a)
                elif self.actuation_mode == "field":
                    self._sim.step_field(a[:3], a[3:])
                else:
                    self._sim.step(a)
            self._actions = list(actions)

    def state(self) -> dict:
        """Position [m], velocity [m/s], applied gradient [T/m], target [m], time [s]."""
        p, v, g, target, t = self._sim.state()
        return {"position": p, "velocity": v, "gradient": g, "target": target, "t": t}
