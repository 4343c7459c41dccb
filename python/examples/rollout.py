"""A feedback policy on fathom's default Gymnasium task, and the scene's own PID for
comparison (run by python/tests/test_docs.py).

    python python/examples/rollout.py
"""

import numpy as np

import fathom
from fathom.gym import DEFAULT_OBSERVATION, Env


def policy(obs):
    """Each fin opposes its error and damps its rate (REMUS 100's signs: a positive rudder
    yaws to starboard, a positive stern plane pitches nose down)."""
    o = dict(zip(DEFAULT_OBSERVATION, obs))
    rudder = -(2.0 * o["steering_error"] + 10.0 * o["vehicle_r"])
    stern = -0.5 * o["diving_error"] + 2.0 * o["vehicle_theta"]
    return np.clip([rudder, stern], -1.0, 1.0)


env = Env()
obs, info = env.reset(seed=0)
start = env.sim.observation()  # the drawn initial heading and depth
episode_return = 0.0
while True:
    obs, reward, terminated, truncated, info = env.step(policy(obs))
    episode_return += reward
    if terminated or truncated:
        break
m = env.sim.metrics()
print(f"feedback policy: return {episode_return:.1f}, heading RMS "
      f"{np.rad2deg(m['steering']['rms_error_settled']):.2f} deg, depth RMS {m['diving']['rms_error_settled']:.3f} m")

# The scene's PID on the same task (the agent drives nothing), from the same start.
pid = fathom.Sim(fathom.DEFAULT_TASK_SCENE)
pid.reset(initial={"psi_deg": np.rad2deg(start["vehicle_psi"]), "z": start["vehicle_z"]})
pid.step(steps=pid.total_steps)
p = pid.metrics()
print(f"scene PID:       heading RMS {np.rad2deg(p['steering']['rms_error_settled']):.2f} deg, "
      f"depth RMS {p['diving']['rms_error_settled']:.3f} m")
