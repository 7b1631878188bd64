# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     name: python3
#     display_name: Python 3
# ---

# %% [markdown]
# # Your own models, hpn's posterior analysis
#
# A robot-learning user trains f and per-operator g in PyTorch and wants hpn's reverse
# scoring readouts: posterior mass on the true past, the lift a correct-operator prior
# gives over physics alone, its lift over a pooled prior, and pairwise win rates. This
# notebook
#
# 1. draws an hpn world (arm7) and splits its episodes into train, validation and test;
# 2. trains f (residual MLP) and g_k (one MLP per operator) and a pooled g in PyTorch on
#    the training episodes, the noise of each fitted on the validation episodes;
# 3. trains hpn's own f, g and pooled g on training + validation episodes together (hpn's
#    trainer holds out its own 10% of them for early stopping and the noise fit), so both
#    families see the same episodes, split their own way;
# 4. draws candidate pasts for test transitions (the truth, other transitions' pasts
#    and the truth's state with other actions, physics-feasible pasts: hpn score's own
#    sets, from `hpn.draw_candidates`) and scores the *same* candidates with both model
#    families, then hands the log-likelihoods to `hpn.posterior_metrics`;
# 5. converts the PyTorch f to an hpn model (`hpn.models.from_torch`) and back, and
#    quotes the largest prediction difference.
#
# Run as a script: `python3 notebooks_py/torch_models.py --out DIR [--quick]`
# (`--seeds 0,1,2` repeats the whole pipeline per seed); it writes DIR/report.json and
# DIR/report.md. Needs PyTorch (Debian python3-torch; scripts/install_deps.sh
# --with-torch) and the hpn module (PYTHONPATH=build/python, or cmake --install).

# %%
import argparse
import json
import pathlib
import sys
import time

import numpy as np

import hpn

try:
    import torch
except ImportError:
    sys.exit("torch_models: needs PyTorch (Debian python3-torch; scripts/install_deps.sh --with-torch)")

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", required=True, help="folder for report.json and report.md")
parser.add_argument("--quick", action="store_true", help="a small world and short training (seconds)")
parser.add_argument("--seeds", default="0", help="pipeline seeds: world, split, training and candidates")
parser.add_argument("--epochs", type=int, default=None, help="PyTorch training epochs (default 40; quick 4)")
parser.add_argument("--candidates", type=int, default=32, help="candidates per trial M, the truth included")
parser.add_argument("--generators", default="dataset,shuffled,feasible", help="hpn score's candidate generators")
parser.add_argument("--trials", type=int, default=1000, help="scored test transitions per seed")
parser.add_argument("--lam", type=float, default=1.0, help="habit weight lambda")
args = parser.parse_args()
seeds = [int(s) for s in args.seeds.split(",")]
epochs = args.epochs if args.epochs is not None else (4 if args.quick else 40)
world_options = dict(operators=4, tasks=2, episodes=4, steps=60) if args.quick else {}
torch.set_default_dtype(torch.float64)

# %% [markdown]
# ## PyTorch models
#
# Each network sees standardised inputs and predicts standardised outputs; the
# normalisers are fitted on the training rows, as hpn fits its own. f predicts the
# step z' - z (a residual model), g_k the action from [z, u].

# %%


def standardiser(x):
    return x.mean(0), np.maximum(x.std(0), 1e-6)


def mlp(n_in, n_out, hidden):
    layers, width = [], n_in
    for h in hidden:
        layers += [torch.nn.Linear(width, h), torch.nn.Tanh()]
        width = h
    return torch.nn.Sequential(*layers, torch.nn.Linear(width, n_out))


def fit(net, x, y, seed, lr=1e-3, batch=256):
    """Adam on the mean squared error of standardised targets."""
    generator = torch.Generator().manual_seed(seed)
    optimiser = torch.optim.Adam(net.parameters(), lr=lr)
    x, y = torch.from_numpy(x), torch.from_numpy(y)
    for _ in range(epochs):
        order = torch.randperm(len(x), generator=generator)
        for start in range(0, len(x), batch):
            rows = order[start:start + batch]
            optimiser.zero_grad()
            loss = ((net(x[rows]) - y[rows]) ** 2).mean()
            loss.backward()
            optimiser.step()
    return net


class TorchRegression:
    """y = skip(x) + out_mean + out_scale * net((x - in_mean) / in_scale), as hpn's networks:
    skip copies the first `skip` inputs onto the outputs (f's z' = z + step)."""

    def __init__(self, x, y, hidden, seed, skip=0):
        torch.manual_seed(seed)
        self.skip = skip
        self.inputs = standardiser(x)
        self.outputs = standardiser(y - self._skip(x, y.shape[1]))
        self.net = fit(mlp(x.shape[1], y.shape[1], hidden), (x - self.inputs[0]) / self.inputs[1],
                       (y - self._skip(x, y.shape[1]) - self.outputs[0]) / self.outputs[1], seed)

    def _skip(self, x, out_dim):
        out = np.zeros((len(x), out_dim))
        out[:, :self.skip] = x[:, :self.skip]
        return out

    def predict(self, x):
        with torch.no_grad():
            y = self.net(torch.from_numpy((x - self.inputs[0]) / self.inputs[1])).numpy()
        return self._skip(x, y.shape[1]) + self.outputs[0] + self.outputs[1] * y


def gaussian_log_likelihood(residual, sigma):
    return -0.5 * ((residual / sigma) ** 2).sum(-1) - np.log(sigma).sum() - 0.5 * residual.shape[-1] * np.log(2 * np.pi)


# %% [markdown]
# ## Candidate pasts
#
# `hpn.draw_candidates` hands out the candidate sets `hpn score` draws for a seed: the
# truth, other transitions' pasts ("dataset"), the truth's state with other actions
# ("shuffled") and physics-feasible pasts near the truth ("feasible": inverse dynamics
# through hpn's f, so these are the ambiguous ones). Both model families score exactly
# these candidates. (The feasible pasts are solved with hpn's f: they sit inside hpn's
# f's feasible set by construction, which favours hpn's f on the physics-only readouts.)

# %%


def score(log_physics, log_habit, log_pooled, d2, test, targets, labels, true_index):
    return hpn.posterior_metrics(log_physics, log_habit, true_index, test.operator[targets], log_pooled=log_pooled,
                                 mahalanobis2=d2, generator=labels, episode=test.episode[targets], lam=args.lam,
                                 state_dim=test.states.shape[1], bootstrap=200)


# %% [markdown]
# ## One pipeline seed

# %%


def run_seed(seed):
    data = hpn.generate("arm7", seed=seed, **world_options)
    rest, test, _ = data.split(by="episode", test_fraction=0.25, seed=seed)
    train, valid, _ = rest.split(by="episode", test_fraction=0.15, seed=seed + 1000)
    k = data.num_operators
    timing = {}

    # PyTorch: f, g_k, pooled g; noise fitted on the validation episodes.
    start = time.perf_counter()
    x_f = np.hstack([train.states, train.actions])
    torch_f = TorchRegression(x_f, train.next_states, [128, 128], seed, skip=7)
    sigma_f = np.sqrt(((torch_f.predict(np.hstack([valid.states, valid.actions])) - valid.next_states) ** 2).mean(0))
    torch_g, sigma_g = [], []
    for op in range(k):
        rows, vrows = train.operator == op, valid.operator == op
        g = TorchRegression(np.hstack([train.states, train.commands])[rows], train.actions[rows], [64, 64],
                            seed * 100 + op)
        # Held-out residuals, or the training ones for an operator without validation
        # episodes (as hpn's training does).
        held = (valid, vrows) if vrows.any() else (train, rows)
        residual = g.predict(np.hstack([held[0].states, held[0].commands])[held[1]]) - held[0].actions[held[1]]
        torch_g.append(g)
        sigma_g.append(np.sqrt((residual ** 2).mean(0)))
    torch_pooled = TorchRegression(np.hstack([train.states, train.commands]), train.actions, [64, 64], seed + 7)
    sigma_pooled = np.sqrt(((torch_pooled.predict(np.hstack([valid.states, valid.commands])) - valid.actions) ** 2)
                           .mean(0))
    timing["torch_training_s"] = time.perf_counter() - start

    # hpn's own models on the same episodes (train + valid: hpn's trainer holds out its own
    # validation share).
    start = time.perf_counter()
    hpn_f = hpn.train_dynamics(rest, seed=seed, quiet=True, epochs=None if not args.quick else 4)
    hpn_g = hpn.train_habit(rest, seed=seed, quiet=True, epochs=None if not args.quick else 4)
    hpn_pooled = hpn.train_habit(rest, pooled=True, seed=seed, quiet=True, epochs=None if not args.quick else 4)
    timing["hpn_training_s"] = time.perf_counter() - start

    drawn = hpn.draw_candidates(test, hpn_f, pooled_habits=hpn_pooled, seed=seed, candidates=args.candidates,
                                generators=args.generators, trials=args.trials)
    targets, labels, true_index = drawn["target"], drawn["generator"], drawn["true_index"]
    t_count, m, _ = drawn["states"].shape
    flat_z, flat_a = drawn["states"].reshape(-1, 7), drawn["actions"].reshape(-1, 7)
    zn = np.repeat(drawn["next_states"], m, axis=0)
    u = np.repeat(drawn["commands"], m, axis=0)
    zu = np.hstack([flat_z, u])

    # PyTorch's log-likelihoods, computed here, outside hpn.
    residual = torch_f.predict(np.hstack([flat_z, flat_a])) - zn
    log_physics = gaussian_log_likelihood(residual, sigma_f).reshape(t_count, m)
    d2 = ((residual / sigma_f) ** 2).sum(1).reshape(t_count, m)
    log_habit = np.stack([gaussian_log_likelihood(g.predict(zu) - flat_a, s) for g, s in zip(torch_g, sigma_g)],
                         axis=-1).reshape(t_count, m, k)
    log_pooled = gaussian_log_likelihood(torch_pooled.predict(zu) - flat_a, sigma_pooled).reshape(t_count, m)
    torch_report = score(log_physics, log_habit, log_pooled, d2, test, targets, labels, true_index)

    # hpn's models on the same candidates.
    hpn_report = score(hpn_f.log_likelihood(flat_z, flat_a, zn).reshape(t_count, m),
                       hpn_g.log_likelihood(flat_z, u, flat_a).reshape(t_count, m, k),
                       hpn_pooled.log_likelihood(flat_z, u, flat_a, "any").reshape(t_count, m),
                       hpn_f.mahalanobis2(flat_z, flat_a, zn).reshape(t_count, m),
                       test, targets, labels, true_index)

    # The PyTorch f as an hpn model, and back.
    converted = hpn.models.from_torch(torch_f.net, kind="residual", input_normalizer=torch_f.inputs,
                                      output_normalizer=torch_f.outputs, noise_sigma=sigma_f)
    x_test = np.hstack([test.states, test.actions])
    round_trip = hpn.models.to_torch(converted)
    with torch.no_grad():
        back = round_trip(torch.tensor(test.states), torch.tensor(test.actions)).numpy()
    torch_prediction = torch_f.predict(x_test)
    conversion = {"max_abs_torch_vs_hpn": float(np.abs(converted.predict(test.states, test.actions)
                                                       - torch_prediction).max()),
                  "max_abs_round_trip": float(np.abs(back - torch_prediction).max())}
    mse = {"torch": float(((torch_f.predict(x_test) - test.next_states) ** 2).sum(1).mean()),
           "hpn": float(((hpn_f.predict(test.states, test.actions) - test.next_states) ** 2).sum(1).mean())}
    return {"seed": seed, "torch": torch_report, "hpn": hpn_report, "conversion": conversion,
            "test_mse_f": mse, "timing": timing, "num_trials": t_count}


# %%
runs = []
for seed in seeds:
    print(f"seed {seed}: training and scoring ...", file=sys.stderr)
    runs.append(run_seed(seed))

# %% [markdown]
# ## The comparison

# %%
ROWS = [("mass_gt correct habit", lambda r: r["mass_gt"]["correct_habit"]),
        ("mass_gt physics only", lambda r: r["mass_gt"]["physics_only"]),
        ("mass_lift", lambda r: r["mass_lift"]),
        ("habit_specific_lift", lambda r: r["habit_specific_lift"]),
        ("win_rate", lambda r: r["win_rate"]),
        ("top1 correct habit", lambda r: r["top1"]["correct_habit"]),
        ("operator_id_top1 (over the scored trials)", lambda r: r["operator_id_top1"]),
        ("by_generator.feasible mass_lift", lambda r: r["by_generator"]["feasible"]["mass_lift"]),
        ("by_generator.feasible win_rate", lambda r: r["by_generator"]["feasible"]["win_rate"]),
        ("gt_feasible", lambda r: r["gt_feasible"])]


def mean_std(values):
    """Mean +/- the sample std (n - 1), as hpn's seeded reports give it."""
    values = np.asarray(values, dtype=float)
    return f"{values.mean():.3g} +/- {values.std(ddof=1):.2g}" if len(values) > 1 else f"{values[0]:.3g}"


table = {name: {family: [get(run[family]) for run in runs] for family in ("torch", "hpn")} for name, get in ROWS}
lines = ["| readout | PyTorch-trained f, g | hpn-trained f, g |", "| --- | --- | --- |"]
for name, _ in ROWS:
    lines.append(f"| {name} | {mean_std(table[name]['torch'])} | {mean_std(table[name]['hpn'])} |")
lines.append(f"| test MSE of f: mean squared norm of f(z, a) - z' (rad^2) | {mean_std([r['test_mse_f']['torch'] for r in runs])} | "
             f"{mean_std([r['test_mse_f']['hpn'] for r in runs])} |")
conversion = max(r["conversion"]["max_abs_torch_vs_hpn"] for r in runs)
round_trip = max(r["conversion"]["max_abs_round_trip"] for r in runs)
markdown = "\n".join([
    "# PyTorch-trained vs hpn-trained models, scored by hpn.posterior_metrics", "",
    f"arm7{' (quick)' if args.quick else ''}, pipeline seeds {seeds}, M = {args.candidates} candidates "
    f"({args.generators}, drawn by hpn.draw_candidates), {runs[0]['num_trials']} trials per seed, "
    f"lambda = {args.lam}; mean +/- std over seeds. Both columns score the same candidates.", "", *lines, "",
    f"PyTorch f as an hpn model (from_torch): max |prediction difference| {conversion:.3g}; "
    f"torch -> hpn -> torch: {round_trip:.3g}.", ""])
print(markdown)

# %%
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
config = {"quick": args.quick, "seeds": seeds, "epochs": epochs, "candidates": args.candidates,
          "generators": args.generators,
          "trials": args.trials, "lambda": args.lam, "world": world_options or "arm7 defaults"}
(out / "report.json").write_text(json.dumps({"notebook": "torch_models", "config": config, "runs": runs,
                                             "table": table}, indent=1))
(out / "report.md").write_text(markdown)
