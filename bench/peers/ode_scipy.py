"""SciPy peer of bench/flow_benchmark.cc (BM_FlowSampling): carrying 2000 particles of a
flow-matching velocity field from t = 0 to 1. The field is an MLP on [x; t; c] (2 + 1 + 4
= 7) -> 64 -> 64 -> 2 (tanh), random weights, one condition c per particle; all particles
are one ODE system of 4000 states, as hpn integrates them. solve_ivp's RK45 at
rtol = atol = 1e-5 (hpn's CVODE tolerances). Prints one JSON line: milliseconds and
right-hand-side evaluations (median of repeats). Run with Debian's interpreter:

    /usr/bin/python3 bench/peers/ode_scipy.py
"""
import argparse
import json
import statistics
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--particles", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    n = args.particles
    w1, b1 = rng.standard_normal((64, 7)) * np.sqrt(1 / 7), np.zeros((64, 1))
    w2, b2 = rng.standard_normal((64, 64)) * np.sqrt(1 / 64), np.zeros((64, 1))
    w3, b3 = rng.standard_normal((2, 64)) * np.sqrt(1 / 64), np.zeros((2, 1))
    c = rng.standard_normal((4, n))
    x0 = rng.standard_normal((2, n))

    def field(t, y):
        x = y.reshape(2, n)
        h = np.vstack([x, np.full((1, n), t), c])
        h = np.tanh(w1 @ h + b1)
        h = np.tanh(w2 @ h + b2)
        return (w3 @ h + b3).ravel()

    times, nfe = [], 0
    for _ in range(args.repeats):
        start = time.perf_counter()
        sol = solve_ivp(field, (0.0, 1.0), x0.ravel(), method="RK45", rtol=1e-5, atol=1e-5)
        times.append(1e3 * (time.perf_counter() - start))
        nfe = int(sol.nfev)
    print(json.dumps({"particles": n, "rk45_ms": statistics.median(times), "rk45_nfe": nfe,
                      "scipy": scipy.__version__, "numpy": np.__version__}))


if __name__ == "__main__":
    main()
