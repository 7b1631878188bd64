"""PyTorch peer of bench/training_benchmark.cc: the same training loop in PyTorch.

Residual dynamics MLP [z, a] (14) -> 256 -> 256 -> 7 (tanh), inputs and targets
standardised, Adam lr 1e-3, minibatch 256, MSE, 2 epochs over 27,648 samples (the
training split of hpn's default arm7 corpus), on the CPU. Prints one JSON line with
samples per second per dtype (median of repeats). Run with Debian's interpreter:

    /usr/bin/python3 bench/peers/train_dynamics_torch.py --threads 2
"""
import argparse
import json
import statistics
import time

import torch
from torch import nn


def run(dtype, hidden, samples, epochs, batch, seed):
    gen = torch.Generator().manual_seed(seed)
    x = torch.randn(samples, 14, generator=gen, dtype=dtype)
    y = torch.randn(samples, 7, generator=gen, dtype=dtype)
    model = nn.Sequential(nn.Linear(14, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                          nn.Linear(hidden, 7)).to(dtype)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    start = time.perf_counter()
    for _ in range(epochs):
        perm = torch.randperm(samples, generator=gen)
        for i in range(0, samples, batch):
            idx = perm[i:i + batch]
            opt.zero_grad(set_to_none=True)
            loss = ((model(x[idx]) - y[idx]) ** 2).mean()
            loss.backward()
            opt.step()
    return samples * epochs / (time.perf_counter() - start)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--samples", type=int, default=27648)
    ap.add_argument("--epochs", type=int, default=2)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    out = {"threads": args.threads, "hidden": args.hidden, "batch": args.batch}
    for name, dtype in (("float32", torch.float32), ("float64", torch.float64)):
        rates = [run(dtype, args.hidden, args.samples, args.epochs, args.batch, s)
                 for s in range(args.repeats)]
        out[f"samples_per_second_{name}"] = statistics.median(rates)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
