"""Learn to navigate against the flow: the cross-entropy method on a linear policy, in numpy.

    python examples/python/cem.py [--iterations 25] [--out runs/cem]

A policy that learns on two CPU cores in minutes, with no dependency beyond numpy and the
package (pillow or matplotlib for the plot and `onnx` for the export, if installed):

- task (`TASK`): the paper's tube with the levitation toggle on (Section V-B); the robot starts
  on the axis at a random x in [0.125, 0.375] m and must reach the target on the axis at
  x = 0.10 m, 2.5–27.5 cm *upstream*, within 2 s; leaving the vessel ends the episode as a
  failure (`[task] exit = "terminate"`, `[reward] exit_penalty = 5000`);
- control at 100 Hz: `[task] control_dt = 0.01` holds each action for 50 physics steps inside
  the simulator (one env step is one decision, its reward the sum of the 50);
- observations scaled by `endonav.OBSERVATION_SCALE` (`normalize=True`), rewards (eq. 26) by
  `REWARD_SCALE` = 2e-4 (the target bonus of 5000 becomes 1);
- policy (`act`): gradient = `ACTION_SCALE` · tanh(W · obs/scale + b) [T/m], 63 parameters;
- the cross-entropy method (`cem_iteration`; Rubinstein 1999, de Boer et al. 2005): sample
  candidates around a Gaussian, evaluate each on the same seeded episodes in one
  `VesselNavVectorEnv` (candidates × seeds sub-environments stepped by Rust), refit the Gaussian
  to the best fraction.

It writes OUT/policy.npz (the parameters), OUT/curve.csv and OUT/curve.png (the learning
curve), OUT/policy.onnx (if `onnx` is installed: `[controller] kind = "onnx"` runs it in
`endonav run`, raw observations in, the gradient out), and OUT/evaluation.json: the success
rate over 100 seeded episodes of the learned policy, random actions and no action (passive).
docs/python.md has the figures and the autopilot's for comparison.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from typing import Callable, Optional, Sequence, Tuple

import numpy as np

import endonav

#: The navigation task: 5–15 cm upstream in the paper's tube (docs/python.md).
TASK = {
    "task": {
        "start": "random",
        "random_margin": 0.125,
        "target": [0.10, 0.0, 1.5e-3],
        "duration": 2.0,
        "exit": "terminate",
        "control_dt": 0.01,
    },
    "reward": {"exit_penalty": 5000.0},
    "actuation": {"levitation": True},
}
#: The control period [s] (`TASK`'s `control_dt`): 100 Hz, 50 physics steps of 2e-4 s.
CONTROL_DT = TASK["task"]["control_dt"]
#: Rewards are multiplied by this (the target bonus 5000 becomes 1).
REWARD_SCALE = 2e-4
#: The largest gradient the policy commands per component [T/m] (the coil limit is 1 T/m):
#: 0.3 T/m along the vessel, 0.01 T/m across it (the levitation toggle cancels the weight; a
#: few mT/m move a levitated robot across the lumen: the `lateral` preset weaves with 2 mT/m).
ACTION_SCALE = np.array([0.3, 0.01, 0.01])
OBS_DIM = endonav.OBS_DIM
#: Parameters of the linear policy: W (3 × OBS_DIM) then b (3).
N_PARAMS = 3 * OBS_DIM + 3


def make_env(num_envs: int, task: Optional[dict] = None) -> endonav.VesselNavVectorEnv:
    """The vector env the policy is trained and evaluated in (scaled observations and rewards)."""
    return endonav.VesselNavVectorEnv(
        num_envs=num_envs, spec=task or TASK, normalize=True, reward_scale=REWARD_SCALE
    )


def act(params: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """The gradients [T/m] of policies `params` (n × N_PARAMS) at scaled observations `obs`
    (n × OBS_DIM): ACTION_SCALE · tanh(W · obs + b)."""
    w = params[:, : 3 * OBS_DIM].reshape(-1, 3, OBS_DIM)
    b = params[:, 3 * OBS_DIM :]
    return ACTION_SCALE * np.tanh(np.einsum("nij,nj->ni", w, obs) + b)


def evaluate(
    venv: endonav.VesselNavVectorEnv,
    policy: Callable[[np.ndarray], np.ndarray],
    seeds: Sequence[int],
) -> Tuple[np.ndarray, np.ndarray]:
    """One episode per sub-environment, sub-env i seeded `seeds[i]`, one decision of
    `policy(obs)` (obs: n × OBS_DIM scaled → n × 3 [T/m]) per step. Returns each episode's
    (scaled) return and whether it reached the target."""
    n = venv.num_envs
    obs, _ = venv.reset(seed=[int(s) for s in seeds])
    alive = np.ones(n, bool)
    returns = np.zeros(n)
    reached = np.zeros(n, bool)
    while alive.any():
        obs, r, term, trunc, info = venv.step(policy(obs))
        # A sub-env whose episode ended is autoreset on the next step: ignore it from then on.
        returns += np.where(alive, r, 0.0)
        exited = info.get("exited", np.zeros(n, bool))
        reached |= alive & term & ~exited
        alive &= ~(term | trunc)
    return returns, reached


def cem_iteration(
    mean: np.ndarray,
    std: np.ndarray,
    venv: endonav.VesselNavVectorEnv,
    seeds: Sequence[int],
    rng: np.random.Generator,
    elite_frac: float = 0.25,
    min_std: float = 0.02,
) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One step of the cross-entropy method. `venv.num_envs` = population × len(seeds): each
    candidate drawn from N(mean, std²) is scored by its mean return on the same `seeds`; the
    new Gaussian is fitted to the best `elite_frac` (std floored at `min_std`). Returns
    (mean, std, the candidates' scores)."""
    k = len(seeds)
    pop = venv.num_envs // k
    if pop * k != venv.num_envs or pop < 2:
        raise ValueError(f"{venv.num_envs} sub-environments are not population × {k} seeds")
    cand = mean + std * rng.standard_normal((pop, mean.size))
    params = np.repeat(cand, k, axis=0)
    returns, _ = evaluate(venv, lambda o: act(params, o), np.tile(seeds, pop))
    scores = returns.reshape(pop, k).mean(axis=1)
    elite = cand[np.argsort(-scores)[: max(2, int(round(elite_frac * pop)))]]
    return elite.mean(axis=0), np.maximum(elite.std(axis=0), min_std), scores


def score(params: np.ndarray, seeds: Sequence[int], task: Optional[dict] = None):
    """Mean return and success rate of one policy over `seeds` (one sub-env per seed)."""
    venv = make_env(len(seeds), task)
    p = np.repeat(params[None, :], len(seeds), axis=0)
    returns, reached = evaluate(venv, lambda o: act(p, o), seeds)
    return float(returns.mean()), float(reached.mean())


def baselines(seeds: Sequence[int], rng: np.random.Generator) -> dict:
    """Random actions (uniform in ±ACTION_SCALE per component, redrawn every decision) and no
    action (passive) on `seeds`: (mean return, success rate) each."""
    out = {}
    for name, policy in {
        "random": lambda o: rng.uniform(-ACTION_SCALE, ACTION_SCALE, size=(len(o), 3)),
        "passive": lambda o: np.zeros((len(o), 3)),
    }.items():
        venv = make_env(len(seeds))
        returns, reached = evaluate(venv, policy, seeds)
        out[name] = {"mean_return": float(returns.mean()), "success_rate": float(reached.mean())}
    return out


def export_onnx(params: np.ndarray, path: str) -> bool:
    """Writes the policy as ONNX for `[controller] kind = "onnx"`: raw observation float32
    [1, OBS_DIM] → Div by OBSERVATION_SCALE → Gemm (W, b) → Tanh → Mul ACTION_SCALE → the
    gradient [1, 3] [T/m]. False if the `onnx` package is missing."""
    try:
        import onnx
        from onnx import TensorProto, helper, numpy_helper
    except ImportError:
        return False
    w = params[: 3 * OBS_DIM].reshape(3, OBS_DIM).T.astype(np.float32)
    b = params[3 * OBS_DIM :].astype(np.float32)
    consts = [
        numpy_helper.from_array(endonav.OBSERVATION_SCALE.astype(np.float32)[None, :], "scale"),
        numpy_helper.from_array(w, "W"),
        numpy_helper.from_array(b, "b"),
        numpy_helper.from_array(ACTION_SCALE.astype(np.float32)[None, :], "amax"),
    ]
    nodes = [
        helper.make_node("Div", ["obs", "scale"], ["x"]),
        helper.make_node("Gemm", ["x", "W", "b"], ["z"]),
        helper.make_node("Tanh", ["z"], ["t"]),
        helper.make_node("Mul", ["t", "amax"], ["gradient"]),
    ]
    graph = helper.make_graph(
        nodes,
        "cem_linear_policy",
        [helper.make_tensor_value_info("obs", TensorProto.FLOAT, [1, OBS_DIM])],
        [helper.make_tensor_value_info("gradient", TensorProto.FLOAT, [1, 3])],
        consts,
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    onnx.save(model, path)
    return True


def plot(curve: np.ndarray, path: str) -> Optional[str]:
    """The learning curve (iteration, mean and best candidate score) as a PNG, with
    matplotlib if present, else pillow; returns the path, or None with neither."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(curve[:, 0], curve[:, 1], label="candidates' mean")
        ax.plot(curve[:, 0], curve[:, 2], label="best candidate")
        ax.plot(curve[:, 0], curve[:, 3], label="policy (Gaussian mean), held-out seeds")
        ax.set_xlabel("CEM iteration")
        ax.set_ylabel("return (× REWARD_SCALE)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        return path
    except ImportError:
        pass
    try:
        from PIL import Image, ImageDraw
    except ImportError:
        return None
    w, h, m = 640, 360, 40
    img = Image.new("RGB", (w, h), "white")
    d = ImageDraw.Draw(img)
    lo, hi = float(curve[:, 1:].min()), float(curve[:, 1:].max())
    span = (hi - lo) or 1.0
    x0, x1 = curve[0, 0], max(curve[-1, 0], curve[0, 0] + 1)

    def xy(it, v):
        return (m + (it - x0) / (x1 - x0) * (w - 2 * m), h - m - (v - lo) / span * (h - 2 * m))

    d.rectangle([m, m, w - m, h - m], outline="black")
    for col, colour in ((1, "gray"), (2, "blue"), (3, "red")):
        d.line([xy(r[0], r[col]) for r in curve], fill=colour, width=2)
    d.text((m, 8), f"CEM: mean (gray), best (blue), policy on held-out seeds (red); {lo:.2f}..{hi:.2f}", fill="black")
    d.text((m, h - m + 8), f"iteration {int(x0)}..{int(x1)}", fill="black")
    img.save(path)
    return path


def initial_std(weights: float = 0.1, biases: float = 0.5) -> np.ndarray:
    """The search's initial spread: `weights` for W (observations are of order one), `biases`
    for b (a constant gradient is most of what the task needs: levitation and upstream)."""
    std = np.full(N_PARAMS, weights)
    std[3 * OBS_DIM :] = biases
    return std


def train(
    iterations: int,
    population: int,
    train_seeds: Sequence[int],
    test_seeds: Sequence[int],
    seed: int = 0,
    log: Callable[[str], None] = print,
):
    """Runs CEM from the zero policy; returns (mean parameters, curve rows: iteration, mean
    score, best score, the mean policy's return on `test_seeds`)."""
    rng = np.random.default_rng(seed)
    venv = make_env(population * len(train_seeds))
    mean = np.zeros(N_PARAMS)
    std = initial_std()
    curve = []
    for it in range(iterations + 1):
        if it > 0:
            mean, std, scores = cem_iteration(mean, std, venv, train_seeds, rng)
        test_return, test_success = score(mean, test_seeds)
        if it > 0:
            cand_mean, cand_best = float(scores.mean()), float(scores.max())
        else:  # the initial (zero) policy
            cand_mean = cand_best = test_return
        curve.append((it, cand_mean, cand_best, test_return))
        log(
            f"iteration {it:3d}: candidates {cand_mean:8.3f} (best {cand_best:8.3f}); "
            f"policy {test_return:8.3f}, {100 * test_success:.0f} % reach the target"
        )
    return mean, np.array(curve)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--iterations", type=int, default=25)
    p.add_argument("--population", type=int, default=32)
    p.add_argument("--train-seeds", type=int, default=4, help="seeded episodes per candidate")
    p.add_argument("--eval-episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="runs/cem")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    train_seeds = list(range(args.train_seeds))
    test_seeds = list(range(1000, 1016))
    t0 = time.perf_counter()
    params, curve = train(args.iterations, args.population, train_seeds, test_seeds, args.seed)
    minutes = (time.perf_counter() - t0) / 60
    np.savez(os.path.join(args.out, "policy.npz"), params=params, action_scale=ACTION_SCALE,
             observation_scale=endonav.OBSERVATION_SCALE, control_dt=CONTROL_DT)
    np.savetxt(os.path.join(args.out, "curve.csv"), curve, delimiter=",",
               header="iteration,candidates_mean,candidates_best,policy_test_return", comments="")
    png = plot(curve, os.path.join(args.out, "curve.png"))
    onnx_path = os.path.join(args.out, "policy.onnx")
    exported = export_onnx(params, onnx_path)
    # 100 seeded episodes never seen in training.
    eval_seeds = list(range(10_000, 10_000 + args.eval_episodes))
    ret, success = score(params, eval_seeds)
    result = {
        "task": TASK,
        "control_dt_s": CONTROL_DT,
        "training_minutes": minutes,
        "episodes": len(eval_seeds),
        "seeds": [eval_seeds[0], eval_seeds[-1]],
        "learned": {"mean_return": ret, "success_rate": success},
        **baselines(eval_seeds, np.random.default_rng(args.seed)),
    }
    with open(os.path.join(args.out, "evaluation.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps({k: v for k, v in result.items() if k != "task"}, indent=1))
    print(f"wrote {args.out}/policy.npz, curve.csv" + (", curve.png" if png else "") + (", policy.onnx" if exported else ""))


if __name__ == "__main__":
    main()
