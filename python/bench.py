"""Environment steps per second from Python: one `VesselNavEnv`, and `VesselNavVectorEnv`s.

    python python/bench.py [--steps N] [--sizes 1,64] [--decision-steps K]

Default spec (the paper's tube, no gradient beyond a constant command), episodes of 3 s
(15,000 steps) so resets are rare. The figures depend on the machine's load: say so when
quoting them.
"""

import argparse
import os
import sys
import time

# Import the installed package, not the source folder next to this script (no extension there).
_here = os.path.dirname(os.path.abspath(__file__))
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != _here]

import numpy as np  # noqa: E402

import endonav  # noqa: E402


def bench_single(steps: int, control_dt=None) -> float:
    env = endonav.VesselNavEnv(control_dt=control_dt)
    env.reset(seed=0)
    a = np.array([-0.05, 0.0, 0.0522])
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - t0)


def bench_vector(n: int, steps: int, control_dt=None) -> float:
    venv = endonav.VesselNavVectorEnv(num_envs=n, control_dt=control_dt)
    venv.reset(seed=0)
    a = np.tile([-0.05, 0.0, 0.0522], (n, 1))
    calls = max(1, steps // n)
    t0 = time.perf_counter()
    for _ in range(calls):
        venv.step(a)
    return calls * n / (time.perf_counter() - t0)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--steps", type=int, default=200_000)
    p.add_argument("--sizes", default="1,64")
    p.add_argument(
        "--decision-steps",
        type=int,
        default=0,
        help="also measure decisions/s at control_dt = K dt (env steps of K physics steps each)",
    )
    args = p.parse_args()
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.1f}")
    print(f"VesselNavEnv:             {bench_single(args.steps // 4):>10,.0f} steps/s")
    for n in (int(s) for s in args.sizes.split(",")):
        print(f"VesselNavVectorEnv({n:>3}): {bench_vector(n, args.steps):>10,.0f} steps/s")
    k = args.decision_steps
    if k > 1:
        cdt = k * endonav.VesselNavEnv().dt
        # The same physics per second would give 1/k as many decisions: the ratio shows the
        # per-call overhead saved.
        print(f"control_dt = {k} dt ({cdt:g} s), decisions/s (each {k} physics steps):")
        print(f"VesselNavEnv:             {bench_single(args.steps // 4 // k, cdt):>10,.0f} decisions/s")
        for n in (int(s) for s in args.sizes.split(",")):
            print(f"VesselNavVectorEnv({n:>3}): {bench_vector(n, args.steps // k, cdt):>10,.0f} decisions/s")


if __name__ == "__main__":
    main()
