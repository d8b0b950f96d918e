"""Scale out with Ray RLlib: PPO on the Rust vector env, one `VesselNavVectorEnv` per worker.

    pip install "ray[rllib]" torch      # not a dependency of endonav; not run in CI
    python examples/python/rllib_ppo.py [--workers 2] [--envs-per-worker 64] [--iterations 10]

RLlib's env runners build their environment with `gymnasium.make_vec(env, num_envs=...,
vectorization_mode=..., **env_config)`. With `gym_env_vectorize_mode="vector_entry_point"`
that is our Rust vector env (all sub-envs of a worker stepped in one call), and with the id
`"endonav:endonav/VesselNav-v0"` Gymnasium imports `endonav` inside each worker before
looking the id up, so workers need no import or registration of their own. `env_config` holds
the environment's keyword arguments (spec, normalize, reward_scale). `make_env` below is
exactly what a worker runs; the tests run it without Ray (python/tests/test_rllib_creator.py).
"""

from __future__ import annotations

import argparse

import gymnasium as gym

#: The id with its module prefix (`endonav.ENV_ID_WITH_MODULE`): no import needed in workers.
ENV = "endonav:endonav/VesselNav-v0"
#: How RLlib is told to vectorise: our `vector_entry_point` (`VesselNavVectorEnv`).
VECTORIZE_MODE = "vector_entry_point"


def env_config(duration: float = 2.0) -> dict:
    """The environment's keyword arguments: the task of examples/python/cem.py (2.5–27.5 cm
    upstream at 100 Hz, leaving the vessel a failure), scaled observations and rewards."""
    return {
        "spec": {
            "task": {
                "start": "random",
                "random_margin": 0.125,
                "target": [0.10, 0.0, 1.5e-3],
                "duration": duration,
                "exit": "terminate",
                "control_dt": 0.01,
            },
            "reward": {"exit_penalty": 5000.0},
            "actuation": {"levitation": True},
        },
        "normalize": True,
        "reward_scale": 2e-4,
    }


def make_env(config: dict, num_envs: int) -> gym.vector.VectorEnv:
    """What an RLlib env runner builds from `ENV`, `VECTORIZE_MODE` and `config`
    (`SingleAgentEnvRunner.make_env`, which also wraps it in `DictInfoToList`)."""
    env = gym.make_vec(ENV, num_envs=num_envs, vectorization_mode=gym.VectorizeMode(VECTORIZE_MODE), **config)
    return gym.wrappers.vector.DictInfoToList(env)


def ppo_config(workers: int, envs_per_worker: int, config: dict):
    """The RLlib `PPOConfig` (imports Ray)."""
    from ray.rllib.algorithms.ppo import PPOConfig

    return (
        PPOConfig()
        .environment(ENV, env_config=config)
        .env_runners(
            num_env_runners=workers,
            num_envs_per_env_runner=envs_per_worker,
            gym_env_vectorize_mode=VECTORIZE_MODE,
        )
        .training(gamma=0.99, lr=3e-4, train_batch_size_per_learner=envs_per_worker * max(workers, 1) * 64)
    )


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--envs-per-worker", type=int, default=64)
    p.add_argument("--iterations", type=int, default=10)
    args = p.parse_args()
    cfg = ppo_config(args.workers, args.envs_per_worker, env_config())
    algo = cfg.build_algo() if hasattr(cfg, "build_algo") else cfg.build()
    for i in range(args.iterations):
        result = algo.train()
        ret = result.get("env_runners", {}).get("episode_return_mean")
        print(f"iteration {i}: episode_return_mean {ret}")
    algo.stop()


if __name__ == "__main__":
    main()
