"""POT / SciPy peer of bench/optimal_transport_benchmark.cc (BM_ExactOtPlan): the exact
optimal-transport plan between n uniform points and n others (squared Euclidean cost,
2-D standard normal draws), by POT's network simplex (ot.emd) and by SciPy's
linear_sum_assignment (the plan of equal uniform masses is a permutation). Prints one
JSON line: milliseconds per plan at each n (median of repeats). Run with Debian's
interpreter:

    /usr/bin/python3 bench/peers/ot_pot.py
"""
import argparse
import json
import statistics
import time

import numpy as np
import ot
import scipy
from scipy.optimize import linear_sum_assignment


def timed(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(1e3 * (time.perf_counter() - start))
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="256,512,1024")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    out = {"pot": ot.__version__, "scipy": scipy.__version__, "numpy": np.__version__}
    for n in (int(s) for s in args.sizes.split(",")):
        x, y = rng.standard_normal((n, 2)), rng.standard_normal((n, 2))
        cost = ot.dist(x, y)
        w = np.full(n, 1.0 / n)
        out[f"emd_ms_{n}"] = timed(lambda: ot.emd(w, w, cost), args.repeats)
        out[f"linear_sum_assignment_ms_{n}"] = timed(lambda: linear_sum_assignment(cost), args.repeats)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
