"""PyTorch peer of bench/reverse_scoring_benchmark.cc (BM_ReverseScoring): reverse scoring
of T trials of M = 64 candidate pasts (z, a) of an observed next state z'.

Per candidate: the physics log-likelihood log N(z' ; z + f(z, a), s_f) with f an MLP
14 -> 256 -> 256 -> 7 (tanh), and for each of K = 8 operators the habit log-likelihood
log N(a ; g_k(z, u), s_k) with g_k an MLP 14 -> 64 -> 64 -> 7 (tanh); then per operator
the posterior over the trial's M candidates (log-softmax of physics + habit) and its mass
on the true candidate (index 0). Random weights and inputs: the speed does not depend on
them. Trials run in chunks (one batch of chunk * M rows per network), as hpn's scorer.
Prints one JSON line: candidate evaluations per second per dtype (median of repeats).
Run with Debian's interpreter:

    /usr/bin/python3 bench/peers/reverse_score_torch.py --threads 2
"""
import argparse
import json
import statistics
import time

import torch
from torch import nn

STATE, ACTION, COMMAND, OPERATORS, CANDIDATES = 7, 7, 7, 8, 64


def mlp(inputs, hidden, outputs, dtype):
    return nn.Sequential(nn.Linear(inputs, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                         nn.Linear(hidden, outputs)).to(dtype)


def gaussian_logpdf(x, mean, sigma):
    return (-0.5 * ((x - mean) / sigma) ** 2 - torch.log(sigma) - 0.9189385332046727).sum(-1)


def run(dtype, trials, chunk, seed):
    gen = torch.Generator().manual_seed(seed)
    f = mlp(STATE + ACTION, 256, STATE, dtype)
    habits = [mlp(STATE + COMMAND, 64, ACTION, dtype) for _ in range(OPERATORS)]
    s_f = torch.full((STATE,), 0.01, dtype=dtype)
    s_g = torch.full((ACTION,), 0.1, dtype=dtype)
    z = torch.randn(trials, CANDIDATES, STATE, generator=gen).to(dtype)
    a = torch.randn(trials, CANDIDATES, ACTION, generator=gen).to(dtype)
    u = torch.randn(trials, 1, COMMAND, generator=gen).to(dtype).expand(-1, CANDIDATES, -1)
    z_next = torch.randn(trials, 1, STATE, generator=gen).to(dtype)
    mass = torch.empty(trials, OPERATORS, dtype=dtype)
    start = time.perf_counter()
    with torch.no_grad():
        for first in range(0, trials, chunk):
            sl = slice(first, min(first + chunk, trials))
            zc, ac, uc = z[sl], a[sl], u[sl]
            physics = gaussian_logpdf(z_next[sl], zc + f(torch.cat([zc, ac], -1)), s_f)
            hin = torch.cat([zc, uc], -1)
            for k, g in enumerate(habits):
                joint = physics + gaussian_logpdf(ac, g(hin), s_g)
                mass[sl, k] = torch.softmax(joint, dim=-1)[:, 0]
    return trials * CANDIDATES / (time.perf_counter() - start)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--trials", type=int, default=4000)
    ap.add_argument("--chunk", type=int, default=64)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    out = {"threads": args.threads, "trials": args.trials, "chunk": args.chunk, "candidates": CANDIDATES,
           "operators": OPERATORS, "torch": torch.__version__}
    for name, dtype in (("float32", torch.float32), ("float64", torch.float64)):
        rates = [run(dtype, args.trials, args.chunk, s) for s in range(args.repeats)]
        out[f"candidates_per_second_{name}"] = statistics.median(rates)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
