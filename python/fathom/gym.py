"""A Gymnasium environment over a fathom scene: the agent drives plane inputs (fins), the
full nonlinear vehicle answers.

Default task (:data:`fathom.DEFAULT_TASK_SCENE`): REMUS 100 at 1.5 m/s holding heading and
depth through a sequence of steps for 600 s; the agent sets both fins at 10 Hz.

- action: ``Box(-1, 1, (k,))``, one entry per driven channel, scaled by the channel's
  limit (the scene's ``input_max``: 20 deg here).
- observation: the signals named by ``observation`` (default
  :data:`DEFAULT_OBSERVATION`: heading error (rad, wrapped), yaw rate, sway, depth error
  (m), pitch rate, pitch, heave, surge), as float64.
- reward per step: ``-[(e_psi / 10 deg)^2 + (e_z / 1 m)^2 + 0.01 |a|^2] * T_control``, so an
  episode's return is the time integral of the weighted squared errors (see
  :func:`tracking_reward`).
- an episode ends ``terminated`` when the run stops early (divergence, a collision that
  ends the run, a model limit; ``info["failure"]`` says why) and ``truncated`` at the
  scene's duration.
- ``reset(seed=...)`` draws the initial heading offset (+-30 deg) and depth offset (+-2 m)
  from the environment's generator (``randomize=False`` keeps the scene's), and reseeds the
  scene's own random draws (uncertainty, Gauss-Markov current) from it: the same seed gives
  the same episode, bit for bit.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("fathom.gym needs gymnasium: pip install gymnasium") from e

from . import DEFAULT_TASK_SCENE, Sim

#: The default observation: the signals a depth-and-heading controller feeds back.
DEFAULT_OBSERVATION: Tuple[str, ...] = (
    "steering_error",
    "vehicle_r",
    "vehicle_v",
    "diving_error",
    "vehicle_q",
    "vehicle_theta",
    "vehicle_w",
    "vehicle_u",
)

#: The signals the default reward reads.
TRACKING_SIGNALS: Tuple[str, ...] = ("steering_error", "diving_error")

Reward = Callable[[Dict[str, float], np.ndarray, Sim], float]


def tracking_reward(signals: Dict[str, float], action: np.ndarray, sim: Sim) -> float:
    """The default task's reward: minus the weighted squared heading and depth errors and
    a small action penalty, times the control period."""
    e_psi = signals["steering_error"] / _PSI_SCALE
    e_z = signals["diving_error"] / _Z_SCALE
    a2 = sum(float(a) * float(a) for a in action)
    return -(e_psi * e_psi + e_z * e_z + _ACTION_WEIGHT * a2) * sim.control_period


_PSI_SCALE = math.radians(10.0)
_Z_SCALE = 1.0
_ACTION_WEIGHT = 0.01


class Env(gymnasium.Env):
    """A fathom scene as a Gymnasium environment (see the module docs for the default task).

    Args:
        scene: a scene path or TOML text (default: :data:`fathom.DEFAULT_TASK_SCENE`).
        action: the channels the agent drives (``sim.channels`` lists them), or a dict
            ``{channel: limit}`` giving each channel's magnitude limit (needed for a command
            channel, optional for a plane input whose limit the scene gives).
        observation: signal names (``Sim.signal_names``) of the observation vector.
        reward: ``reward(signals, action, sim) -> float`` with ``signals`` the observed
            ``{name: value}`` (plus :data:`TRACKING_SIGNALS` for the default),
            ``action`` in [-1, 1]; default :func:`tracking_reward`.
        controller: the scene's controller set that runs the channels not driven.
        randomize: draw the initial heading and depth offsets at each reset.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        scene: Any = DEFAULT_TASK_SCENE,
        action: Union[Sequence[str], Dict[str, float]] = ("steering", "diving"),
        observation: Sequence[str] = DEFAULT_OBSERVATION,
        reward: Optional[Reward] = None,
        controller: Union[int, str] = 0,
        randomize: bool = True,
        render_mode: Optional[str] = None,
    ):
        self._sim = Sim(scene, controller=controller, drive=action)
        names = self._sim.drive
        for name, limit in zip(names, self._sim.drive_limits):
            if limit is None:
                raise ValueError(
                    f"action channel {name!r} has no limit: give action as {{{name!r}: limit}}"
                )
        signal_names = self._sim.signal_names
        missing = [n for n in observation if n not in signal_names]
        if missing:
            raise ValueError(f"no signal {missing}; the run has: {signal_names}")
        self._names = list(observation)
        # The default reward also reads the tracking errors, observed or not.
        extra = [] if reward else [n for n in TRACKING_SIGNALS if n not in self._names]
        self._fetched = self._names + extra
        self._indices = [signal_names.index(n) for n in self._fetched]
        self._n_obs = len(self._names)
        self._reward = reward or tracking_reward
        if reward is None:
            self._i_psi = self._fetched.index("steering_error")
            self._i_z = self._fetched.index("diving_error")
        self._period = self._sim.control_period
        self._randomize = randomize
        self._initial = self._sim.initial
        self._steps = max(1, round(self._sim.control_period / self._sim.dt))
        self.render_mode = render_mode
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(names),), dtype=np.float32)
        self.observation_space = spaces.Box(
            -np.inf, np.inf, shape=(len(self._names),), dtype=np.float64
        )

    @property
    def sim(self) -> Sim:
        """The simulation underneath (its signals, metrics and state)."""
        return self._sim

    def _split(self, values: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """The observation, and every fetched value (the reward's too)."""
        return values[: self._n_obs], values

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        initial = {}
        if self._randomize:
            psi0 = self._initial.get("psi_deg", 0.0)
            z0 = self._initial.get("z", 0.0)
            initial["psi_deg"] = psi0 + float(self.np_random.uniform(-30.0, 30.0))
            initial["z"] = max(0.5, z0 + float(self.np_random.uniform(-2.0, 2.0)))
        scene_seed = int(self.np_random.integers(0, 2**63 - 1))
        self._sim.reset(seed=scene_seed, initial=initial)
        return self._split(self._sim.values(self._indices))[0], {"t": self._sim.t}

    def step(self, action):
        obs, values = self._split(self._sim.act(list(map(float, action)), self._steps, self._indices))
        if self._reward is tracking_reward:
            v = values.tolist()
            e_psi = v[self._i_psi] / _PSI_SCALE
            e_z = v[self._i_z] / _Z_SCALE
            a2 = sum(min(1.0, max(-1.0, float(x))) ** 2 for x in action)
            reward = -(e_psi * e_psi + e_z * e_z + _ACTION_WEIGHT * a2) * self._period
        else:
            signals = dict(zip(self._fetched, values.tolist()))
            a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
            reward = float(self._reward(signals, a, self._sim))
        done = self._sim.done
        failure = self._sim.failure if done else None
        info = {"t": self._sim.t}
        if failure is not None:
            info["failure"] = failure
        return obs, reward, failure is not None, done and failure is None, info
