"""`VesselNavEnv`: one magnetic micro-robot in one vessel, as a Gymnasium environment."""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _endonav, _spec

OBS_DIM = _endonav.OBS_DIM
OBSERVATION_NAMES = tuple(_endonav.observation_names())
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
    - terminated: the target was reached; truncated: `task.duration` elapsed or the robot left
      the vessel (no TimeLimit wrapper is needed).

    Spec arguments lay over the defaults in the order of `endonav run`: `scenario` preset ←
    `spec_file` ← `spec` (TOML text, dict or path) ← `anatomy`, `obstacles`, `target`, `start`,
    `duration`, `control_dt` (`[task] control_dt` [s]: one `step` holds the action for
    control_dt/dt physics steps and returns their summed reward; docs/python.md, "Control
    rate"). `reset(options=...)` takes the same keys: `target` alone moves the target for
    that episode; any other key rebuilds the simulator with those layers added.
    """

    metadata = {"render_modes": []}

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
    ):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        self.render_mode = render_mode
        self._scenario = scenario
        self._layers = _spec.layers(spec, spec_file, anatomy, obstacles, target, start, duration, control_dt)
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
        self._obs = np.zeros(OBS_DIM, dtype=self.dtype)
        self.episode_seed: Optional[int] = None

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
                self._sim = _endonav.Sim(self._scenario, self._layers + extra)
        self.episode_seed = seed if seed is not None else episode_seed(self.np_random)
        self._obs = np.array(self._sim.reset(self.episode_seed, target), dtype=self.dtype)
        return self._obs.copy(), {"episode_seed": self.episode_seed}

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
        obs, reward, terminated, truncated, exited, d_target, f_contact = out
        self._obs = np.array(obs, dtype=self.dtype)
        info = {"d_target": d_target, "contact_force": f_contact, "exited": exited}
        return self._obs.copy(), reward, terminated, truncated, info

    def state(self) -> dict:
        """Position [m], velocity [m/s], applied gradient [T/m], target [m], time [s]."""
        p, v, g, target, t = self._sim.state()
        return {"position": p, "velocity": v, "gradient": g, "target": target, "t": t}
