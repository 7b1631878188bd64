"""Peer of `hpn flow toy`: torchcfm's own tutorial loop (8 Gaussians -> moons), timed.

The loop of torchcfm's 2D tutorial: torchcfm.models.MLP(dim=2, time_varying=True) (three
hidden layers of 64, SELU), Adam (lr 1e-3), batch 256, sigma 0.1, and torchcfm's
ExactOptimalTransportConditionalFlowMatcher (POT's exact plan per minibatch) or its
ConditionalFlowMatcher (I-CFM). torchcfm is not a Debian package: point TORCHCFM_SRC
at a checkout of https://github.com/atong01/conditional-flow-matching (the folder that
holds torchcfm/). torchcfm.utils needs torchdyn, so its two samplers are rewritten here
with the same formulas (eight_normal_sample with scale 5, var 0.1; torchdyn's moons with
noise 0.2, times 3 minus 1), which are also hpn's 8gaussians and moons.

After training, 2000 source points are carried to t = 1 by fixed-step RK4 (100 steps) and
W2 to 2000 target draws is POT's exact ot.emd2 on squared Euclidean costs (the square
root), as hpn's W2. Prints one JSON line: iterations per second, plan milliseconds per
iteration, W2. Run with Debian's interpreter:

    TORCHCFM_SRC=/path/to/conditional-flow-matching /usr/bin/python3 bench/peers/cfm_torchcfm.py --threads 2
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
import ot
import torch


def eight_gaussians(n, gen):
    centers = torch.tensor([(1, 0), (-1, 0), (0, 1), (0, -1), (1 / math.sqrt(2), 1 / math.sqrt(2)),
                            (1 / math.sqrt(2), -1 / math.sqrt(2)), (-1 / math.sqrt(2), 1 / math.sqrt(2)),
                            (-1 / math.sqrt(2), -1 / math.sqrt(2))], dtype=torch.float32) * 5
    # torchcfm: MultivariateNormal(0, sqrt(var) I), i.e. a covariance of sqrt(0.1).
    noise = torch.randn(n, 2, generator=gen) * math.sqrt(math.sqrt(0.1))
    return centers[torch.randint(0, 8, (n,), generator=gen)] + noise


def moons(n, gen):
    # torchdyn's generate_moons with noise 0.2 (a uniform shift on [0, 0.2), the same for
    # both coordinates of a point), then x * 3 - 1, as torchcfm.utils.sample_moons.
    n_out = n // 2
    n_in = n - n_out
    t_out = torch.linspace(0, math.pi, n_out)
    t_in = torch.linspace(0, math.pi, n_in)
    x = torch.cat([torch.stack([torch.cos(t_out), torch.sin(t_out)], 1),
                   torch.stack([1 - torch.cos(t_in), 1 - torch.sin(t_in) - 0.5], 1)])
    x = x + 0.2 * torch.rand(n, 1, generator=gen)
    return x * 3 - 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--iterations", type=int, default=2000)
    ap.add_argument("--method", choices=["otcfm", "icfm"], default="otcfm")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    src = os.environ.get("TORCHCFM_SRC")
    if not src:
        print(json.dumps({"missing": "TORCHCFM_SRC is not set (a checkout of atong01/conditional-flow-matching)"}))
        return
    sys.path.insert(0, src)
    from torchcfm.conditional_flow_matching import (ConditionalFlowMatcher,
                                                    ExactOptimalTransportConditionalFlowMatcher)
    from torchcfm.models.models import MLP

    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    gen = torch.Generator().manual_seed(args.seed)
    model = MLP(dim=2, time_varying=True)
    optimizer = torch.optim.Adam(model.parameters())
    sigma = 0.1
    fm = (ExactOptimalTransportConditionalFlowMatcher(sigma=sigma) if args.method == "otcfm"
          else ConditionalFlowMatcher(sigma=sigma))
    plan_seconds = 0.0
    start = time.perf_counter()
    for _ in range(args.iterations):
        optimizer.zero_grad()
        x0, x1 = eight_gaussians(256, gen), moons(256, gen)
        plan_start = time.perf_counter()
        t, xt, ut = fm.sample_location_and_conditional_flow(x0, x1)
        plan_seconds += time.perf_counter() - plan_start
        vt = model(torch.cat([xt, t[:, None]], dim=-1))
        loss = torch.mean((vt - ut) ** 2)
        loss.backward()
        optimizer.step()
    seconds = time.perf_counter() - start

    with torch.no_grad():
        x = eight_gaussians(2000, gen)
        steps = 100
        h = 1.0 / steps
        field = lambda tt, xx: model(torch.cat([xx, torch.full((xx.shape[0], 1), tt)], dim=-1))
        for k in range(steps):
            tt = k * h
            k1 = field(tt, x)
            k2 = field(tt + h / 2, x + h / 2 * k1)
            k3 = field(tt + h / 2, x + h / 2 * k2)
            k4 = field(tt + h, x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        target = moons(2000, gen)
    a = x.double().numpy()
    b = target.double().numpy()
    w2 = math.sqrt(ot.emd2(np.full(2000, 1 / 2000), np.full(2000, 1 / 2000), ot.dist(a, b)))
    print(json.dumps({"method": args.method, "threads": args.threads, "iterations": args.iterations,
                      "iterations_per_second": args.iterations / seconds,
                      "plan_ms": 1e3 * plan_seconds / args.iterations, "w2": w2,
                      "torch": torch.__version__, "pot": ot.__version__}))


if __name__ == "__main__":
    main()
