"""Training a policy on fathom's default task with Stable-Baselines3 (not run in CI:
it needs `pip install stable-baselines3 torch` and minutes to hours of CPU).

    python python/examples/train_sb3.py

The environment is a plain Gymnasium one, so any library that takes a `gymnasium.Env`
works the same way. One 600 s episode costs about 0.07 s of simulation (docs/PERFORMANCE.md),
so a million agent steps (about 170 episodes) simulate in some 12 s; the learner's own
updates dominate.
"""

# from stable_baselines3 import SAC
# from stable_baselines3.common.env_util import make_vec_env
#
# from fathom.gym import Env
#
# env = make_vec_env(Env, n_envs=4, seed=0)          # four seeded copies of the task
# model = SAC("MlpPolicy", env, verbose=1, seed=0)
# model.learn(total_timesteps=1_000_000)
# model.save("out/sac_depth_heading")
#
# # Evaluate: the metrics of one episode, as `fathom run` reports them.
# test = Env()
# obs, _ = test.reset(seed=123)
# done = False
# while not done:
#     action, _ = model.predict(obs, deterministic=True)
#     obs, reward, terminated, truncated, info = test.step(action)
#     done = terminated or truncated
# print(test.sim.metrics())
