"""PyTorch peer of bench/pixel_model_benchmark.cc: the joint-primary pixel network,
z = Enc(o), j = probe(z), j' = j + delta(z, a), trained with MSE on current and next
joints, in PyTorch on the CPU.

Encoder: conv k5 s2 p2 (3 -> 32), conv k3 s2 p1 (32 -> 64), conv k3 s2 p1 (64 -> 64),
ReLU after each, flatten, linear -> 64. probe: 64 -> 64 -> 7. delta: [64; 7] -> 128 -> 7.
Synthetic frames (uniform noise): the speed does not depend on them. Prints one JSON
line: training images per second (forward + backward + Adam) and inference images per
second (forward), median of --steps timed steps after --warmup, at --size and --batch.
Run with Debian's interpreter:

    /usr/bin/python3 bench/peers/pixel_model_torch.py --size 64 --batch 64 --threads 2
"""
import argparse
import json
import statistics
import time

import torch
from torch import nn


class JointPrimary(nn.Module):
    def __init__(self, size):
        super().__init__()
        self.enc = nn.Sequential(
            nn.Conv2d(3, 32, 5, stride=2, padding=2), nn.ReLU(),
            nn.Conv2d(32, 64, 3, stride=2, padding=1), nn.ReLU(),
            nn.Conv2d(64, 64, 3, stride=2, padding=1), nn.ReLU(),
            nn.Flatten())
        with torch.no_grad():
            flat = self.enc(torch.zeros(1, 3, size, size)).shape[1]
        self.fc = nn.Linear(flat, 64)
        self.probe = nn.Sequential(nn.Linear(64, 64), nn.ReLU(), nn.Linear(64, 7))
        self.delta = nn.Sequential(nn.Linear(64 + 7, 128), nn.ReLU(), nn.Linear(128, 7))

    def forward(self, o, a):
        z = self.fc(self.enc(o))
        j = self.probe(z)
        return j, j + self.delta(torch.cat([z, a], dim=1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--warmup", type=int, default=10)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    model = JointPrimary(args.size)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    o = torch.rand(args.batch, 3, args.size, args.size)
    a, j, jn = (torch.randn(args.batch, 7) for _ in range(3))

    def train_step():
        opt.zero_grad(set_to_none=True)
        jp, jnp = model(o, a)
        (((jp - j) ** 2).mean() + ((jnp - jn) ** 2).mean()).backward()
        opt.step()

    def infer_step():
        with torch.no_grad():
            model(o, a)

    out = {"torch": torch.__version__, "size": args.size, "batch": args.batch, "threads": args.threads}
    for name, step in (("train", train_step), ("inference", infer_step)):
        for _ in range(args.warmup):
            step()
        times = []
        for _ in range(args.steps):
            start = time.perf_counter()
            step()
            times.append(time.perf_counter() - start)
        out[name + "_images_per_second"] = args.batch / statistics.median(times)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
