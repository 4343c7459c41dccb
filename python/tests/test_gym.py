"""fathom.gym.Env: the Gymnasium API, reproducible episodes, a PID-like policy rollout."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import fathom  # noqa: E402
from fathom.gym import DEFAULT_OBSERVATION, Env  # noqa: E402


def test_passes_the_gymnasium_checker():
    from gymnasium.utils.env_checker import check_env

    check_env(Env(), skip_render_check=True)


def rollout(env, policy, seed):
    obs, info = env.reset(seed=seed)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        if terminated or truncated:
            return total, steps, obs, terminated, truncated, info


def pd_policy(obs):
    """Feedback on the observed errors with REMUS 100's fin signs (remus100.m): a positive
    rudder yaws to starboard (r_dot > 0) and a positive stern plane pitches nose down, so
    each fin opposes its error and damps its rate."""
    o = dict(zip(DEFAULT_OBSERVATION, obs))
    rudder = -(2.0 * o["steering_error"] + 10.0 * o["vehicle_r"])
    stern = -0.5 * o["diving_error"] + 2.0 * o["vehicle_theta"]
    return np.clip([rudder, stern], -1.0, 1.0).astype(np.float32)


def test_a_whole_episode_same_seed_same_episode():
    """600 s at 10 Hz; the seed fixes the initial offsets and so the whole episode."""
    env = Env()
    zero = lambda obs: np.zeros(2, dtype=np.float32)  # noqa: E731
    a = rollout(env, zero, seed=7)
    b = rollout(env, zero, seed=7)
    c = rollout(env, zero, seed=8)
    assert a[1] == 6000 and a[4] and not a[3]  # 600 s at 10 Hz, then truncated
    assert a[0] == b[0] and np.array_equal(a[2], b[2])
    assert a[0] != c[0]
    assert np.isfinite(a[0]) and a[0] < 0


def test_feedback_policy_beats_doing_nothing():
    env = Env()
    zero = rollout(env, lambda obs: np.zeros(2, dtype=np.float32), seed=1)[0]
    pd = rollout(env, pd_policy, seed=1)
    assert pd[4] and pd[0] > 0.1 * zero  # returns are negative: a tenth of the error
    m = env.sim.metrics()
    assert m["steering"]["rms_error_settled"] < np.deg2rad(2.0) and m["diving"]["rms_error_settled"] < 0.5


def test_action_channels_and_their_limits():
    with pytest.raises(ValueError, match="has no limit"):
        Env(action=["n_rpm"])
    env = Env(action={"steering": 0.1, "n_rpm": 1500.0}, randomize=False)
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step(np.array([1.0, 1.0], dtype=np.float32))
    assert env.sim.observation()["steering_u"] == pytest.approx(0.1)
    with pytest.raises(ValueError, match="no signal"):
        Env(observation=["heading"])
