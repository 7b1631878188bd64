"""Reverse scoring from Python: hpn.score is hpn score, and hpn.posterior_metrics gives
hpn's posterior figures for log-likelihoods computed outside hpn (here: numpy, checked
against a re-implementation of the definitions in docs/method.md)."""
import inspect
import json
import subprocess

import numpy as np
import pytest

import hpn


def candidate_sets(test, rng, num_trials=40, num_candidates=6):
    """Per trial: the truth at a random slot, other transitions' (z, a) ("dataset") and
    the truth's z with other actions ("shuffled"), all for the truth's z' and u."""
    n = len(test)
    targets = rng.choice(n, num_trials, replace=False)
    z = np.empty((num_trials, num_candidates, 7))
    a = np.empty_like(z)
    labels = np.empty((num_trials, num_candidates), dtype=object)
    true_index = rng.integers(0, num_candidates, num_trials)
    for t, target in enumerate(targets):
        for m in range(num_candidates):
            if m == true_index[t]:
                z[t, m], a[t, m], labels[t, m] = test.states[target], test.actions[target], "truth"
            elif m % 2:
                other = rng.integers(n)
                z[t, m], a[t, m], labels[t, m] = test.states[other], test.actions[other], "dataset"
            else:
                z[t, m], a[t, m], labels[t, m] = test.states[target], test.actions[rng.integers(n)], "shuffled"
    return targets, z, a, labels, true_index


def log_likelihoods(f, g, pooled, test, targets, z, a):
    t_count, m_count, _ = z.shape
    zn = np.repeat(test.next_states[targets], m_count, axis=0)
    u = np.repeat(test.commands[targets], m_count, axis=0)
    flat_z, flat_a = z.reshape(-1, 7), a.reshape(-1, 7)
    log_physics = f.log_likelihood(flat_z, flat_a, zn).reshape(t_count, m_count)
    log_habit = g.log_likelihood(flat_z, u, flat_a).reshape(t_count, m_count, -1)
    log_pooled = pooled.log_likelihood(flat_z, u, flat_a, "any").reshape(t_count, m_count)
    d2 = f.mahalanobis2(flat_z, flat_a, zn).reshape(t_count, m_count)
    return log_physics, log_habit, log_pooled, d2


def softmax(x):
    e = np.exp(x - x.max(-1, keepdims=True))
    return e / e.sum(-1, keepdims=True)


def test_posterior_metrics_follow_their_definitions(world, trained, report_problems, tmp_path):
    _, test = world
    f, g, pooled = trained
    rng = np.random.default_rng(4)
    targets, z, a, labels, true_index = candidate_sets(test, rng)
    log_physics, log_habit, log_pooled, d2 = log_likelihoods(f, g, pooled, test, targets, z, a)
    operator = test.operator[targets]
    lam = 0.7
    r = hpn.posterior_metrics(log_physics, log_habit, true_index, operator, log_pooled=log_pooled,
                              mahalanobis2=d2, generator=labels, episode=test.episode[targets], lam=lam,
                              state_dim=7)
    rows = np.arange(len(targets))
    mass = lambda scores: softmax(scores)[rows, true_index]  # noqa: E731
    physics = mass(log_physics)
    every = np.stack([mass(log_physics + lam * log_habit[:, :, j]) for j in range(log_habit.shape[2])], axis=1)
    correct = every[rows, operator]
    k = log_habit.shape[2]
    wrong = (every.sum(1) - correct) / (k - 1)
    assert r["mass_gt"]["physics_only"] == pytest.approx(physics.mean(), abs=1e-12)
    assert r["mass_gt"]["correct_habit"] == pytest.approx(correct.mean(), abs=1e-12)
    assert r["mass_gt"]["wrong_habit"] == pytest.approx(wrong.mean(), abs=1e-12)
    assert r["mass_gt"]["pooled_habit"] == pytest.approx(mass(log_physics + lam * log_pooled).mean(), abs=1e-12)
    assert r["mass_lift"] == pytest.approx(correct.mean() - physics.mean(), abs=1e-12)
    wins = (correct[:, None] > every).sum(1) + 0.5 * ((correct[:, None] == every).sum(1) - 1)
    assert r["win_rate"] == pytest.approx(wins.mean() / (k - 1), abs=1e-12)
    assert r["top1"]["physics_only"] == pytest.approx((log_physics.argmax(1) == true_index).mean())
    chi2 = 18.475307  # chi2_{7, 0.99}
    inside = (d2 <= chi2) | (np.arange(d2.shape[1]) == true_index[:, None])
    assert r["effective_chance"] == pytest.approx((1 / inside.sum(1)).mean(), abs=1e-9)
    # One generator's candidates with the truth, renormalised over those.
    keep = (labels == "shuffled") | (labels == "truth")
    shuffled = [softmax(log_physics[t, keep[t]])[list(np.flatnonzero(keep[t])).index(true_index[t])]
                for t in rows]
    assert set(r["by_generator"]) == {"dataset", "shuffled"}
    assert r["by_generator"]["shuffled"]["mass_gt"]["physics_only"] == pytest.approx(np.mean(shuffled), abs=1e-12)
    # Operator identification: per episode, argmax_k of the truth's summed l_hab(m*; k).
    episodes = test.episode[targets]
    evidence = log_habit[rows, true_index]  # (T, K)
    identified = [evidence[episodes == e].sum(0).argmax() == operator[episodes == e][0] for e in np.unique(episodes)]
    assert r["operator_identification"]["num_episodes"] == len(identified)
    assert r["operator_id_top1"] == pytest.approx(np.mean(identified), abs=1e-12)
    path = tmp_path / "metrics.json"
    path.write_text(json.dumps(r))
    assert report_problems(path) == []


def test_posterior_metrics_refuse_bad_input(world):
    log_physics = np.zeros((3, 4))
    log_habit = np.zeros((3, 4, 2))
    with pytest.raises(ValueError, match=r"log_habit is \(3, 4, 2\)"):
        hpn.posterior_metrics(np.zeros((3, 5)), log_habit, [0, 0, 0], [0, 0, 0])
    bad = log_physics.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="trial 2, candidate 1"):
        hpn.posterior_metrics(bad, log_habit, [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="state_dim"):
        hpn.posterior_metrics(log_physics, log_habit, [0, 0, 0], [0, 0, 0], mahalanobis2=np.ones((3, 4)))
    with pytest.raises(ValueError, match="operator of trial 1"):
        hpn.posterior_metrics(log_physics, log_habit, [0, 0, 0], [0, 2, 0])
    with pytest.raises(ValueError, match="true_index of trial 0"):
        hpn.posterior_metrics(log_physics, log_habit, [4, 0, 0], [0, 0, 0])
    # Indices are integers in range, never wrapped or truncated.
    with pytest.raises(ValueError, match="int32"):
        hpn.posterior_metrics(log_physics, log_habit, [2**32, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="integers"):
        hpn.posterior_metrics(log_physics, log_habit, [0.7, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="candidate slot"):
        hpn.posterior_metrics(log_physics, log_habit, [9, 0, 0], [0, 0, 0], generator=np.zeros((3, 4)))


def test_score_is_the_clis_report(world, trained, tool, tmp_path, report_problems):
    """hpn.score on the files hpn score reads writes the CLI's report, figure for figure."""
    _, test = world
    f, _, _ = trained
    hpn.write_dataset(test, tmp_path / "test.h5")
    f.save(tmp_path / "f.json")
    _, g, pooled = trained
    g.save(tmp_path / "g.json")
    pooled.save(tmp_path / "pooled.json")
    files = [str(tmp_path / name) for name in ("test.h5", "f.json", "g.json", "pooled.json")]
    subprocess.run([tool, "score", "--data", files[0], "--dynamics", files[1], "--habits", files[2],
                    "--pooled-habits", files[3], "--candidates", "8", "--trials", "60", "--seeds", "0,1",
                    "--lambda", "0.5", "--out", str(tmp_path / "cli.json"), "-q"], check=True)
    cli = json.loads((tmp_path / "cli.json").read_text())
    mine = hpn.score(*files[:3], pooled_habits=files[3], candidates=8, trials=60, seeds=[0, 1], lam=0.5,
                     quiet=True)
    (tmp_path / "python.json").write_text(json.dumps(mine))
    assert report_problems(tmp_path / "python.json") == []
    assert mine["command"] == "python hpn.score" and cli["command"] == "score"
    del mine["command"], cli["command"]
    assert mine == cli
    # The keywords are the scoring table's, typed, with its defaults in the signature.
    with pytest.raises(TypeError, match="unexpected keyword argument 'candidate'.*candidates"):
        hpn.score(*files[:3], candidate=8)
    with pytest.raises(TypeError, match="'trials' must be an int, not float"):
        hpn.score(*files[:3], trials=6.5)
    with pytest.raises(ValueError, match="score: trials is 0"):
        hpn.score(*files[:3], trials=0, quiet=True)
    with pytest.raises(ValueError, match="generator"):
        hpn.score(*files[:3], generators="dataset,lucky", quiet=True)
    with pytest.raises(ValueError, match="beyond an int's range"):
        hpn.score(*files[:3], trials=2**40)
    with pytest.raises(TypeError, match="'generators' must be a str, not bytes"):
        hpn.score(*files[:3], generators=b"dataset")
    # numpy's integers are integers, and the flag's own name "lambda" is taken too.
    small = hpn.score(*files[:3], candidates=np.int64(8), trials=np.int32(20), **{"lambda": 0.5}, quiet=True)
    assert small["num_candidates"] == 8 and small["num_trials"] == 20 and small["config"]["lambda"] == 0.5
    keywords = inspect.signature(hpn.score).parameters
    assert keywords["candidates"].default == 32 and keywords["lam"].default == 1.0
    assert keywords["generators"].default == "dataset,shuffled,feasible"


def test_hpns_candidates_scored_outside_give_hpn_scores_figures(world, trained):
    """draw_candidates hands out the sets hpn score draws; scoring them with hpn's models
    through posterior_metrics reproduces hpn score's report for that seed."""
    _, test = world
    f, g, pooled = trained
    options = dict(candidates=8, trials=40, generators="dataset,shuffled,feasible", chunk=16)
    drawn = hpn.draw_candidates(test, f, pooled_habits=pooled, seed=2, **options)
    t_count, m, _ = drawn["states"].shape
    assert (t_count, m) == (40, 8) and drawn["generator"].shape == (40, 8)
    assert (drawn["generator"][np.arange(40), drawn["true_index"]] == "truth").all()
    np.testing.assert_array_equal(drawn["states"][np.arange(40), drawn["true_index"]], test.states[drawn["target"]])
    z, a = drawn["states"].reshape(-1, 7), drawn["actions"].reshape(-1, 7)
    zn, u = np.repeat(drawn["next_states"], m, axis=0), np.repeat(drawn["commands"], m, axis=0)
    mine = hpn.posterior_metrics(
        f.log_likelihood(z, a, zn).reshape(t_count, m), g.log_likelihood(z, u, a).reshape(t_count, m, -1),
        drawn["true_index"], drawn["operator"], log_pooled=pooled.log_likelihood(z, u, a, "any").reshape(t_count, m),
        mahalanobis2=f.mahalanobis2(z, a, zn).reshape(t_count, m), generator=drawn["generator"],
        episode=drawn["episode"], state_dim=7)
    reference = hpn.score(test, f, g, pooled_habits=pooled, seeds=[2], quiet=True, **options)
    for key in ("mass_lift", "habit_specific_lift", "win_rate", "gt_feasible", "effective_chance"):
        assert mine[key] == pytest.approx(reference[key], abs=1e-9), key
    for generator in ("dataset", "shuffled", "feasible"):
        assert mine["by_generator"][generator]["mass_gt"]["correct_habit"] == pytest.approx(
            reference["by_generator"][generator]["mass_gt"]["correct_habit"], abs=1e-9)


def test_calibration_guard_warns_below_its_threshold(world, trained, tool, tmp_path):
    """physics_calibration (the scored true transitions inside F) below the threshold puts
    a warning in the report, on the CLI's stderr and as a Python warning; 1.0 always
    trips it, 0.0 never does."""
    _, test = world
    f, g, _ = trained
    quiet = hpn.score(test, f, g, candidates=4, trials=20, calibration_threshold=0.0, quiet=True)
    assert "warnings" not in quiet and quiet["config"]["calibration_threshold"] == 0.0
    with pytest.warns(RuntimeWarning, match="physics_calibration is"):
        loud = hpn.score(test, f, g, candidates=4, trials=20, calibration_threshold=1.0, quiet=True)
    assert len(loud["warnings"]) == 1 and "refit its noise" in loud["warnings"][0]
    hpn.write_dataset(test, tmp_path / "test.h5")
    f.save(tmp_path / "f.json")
    g.save(tmp_path / "g.json")
    run = subprocess.run([tool, "score", "--data", str(tmp_path / "test.h5"), "--dynamics", str(tmp_path / "f.json"),
                          "--habits", str(tmp_path / "g.json"), "--candidates", "4", "--trials", "20",
                          "--calibration-threshold", "1", "--out", str(tmp_path / "r.json"), "-q"],
                         capture_output=True, text=True, check=True)
    lines = [line for line in run.stderr.splitlines() if line]
    assert len(lines) == 1 and lines[0].startswith("hpn score: warning: physics_calibration is")


def test_mixture_habits_and_a_state_prior_score_as_the_cli(world, trained, tool, tmp_path):
    """hpn.train_habit(density="mixture") is the CLI's model; hpn.score with it and a state
    prior (hpn train state-prior) gives the CLI's report, which names both."""
    train, test = world
    f, _, _ = trained
    hpn.write_dataset(train, tmp_path / "train.h5")
    hpn.write_dataset(test, tmp_path / "test.h5")
    f.save(tmp_path / "f.json")
    subprocess.run([tool, "train", "habit", "--data", str(tmp_path / "train.h5"), "--density", "mixture",
                    "--components", "2", "--hidden", "16", "--epochs", "4", "--seed", "1",
                    "--out", str(tmp_path / "g.json"), "-q"], check=True)
    subprocess.run([tool, "train", "state-prior", "--data", str(tmp_path / "train.h5"), "--components", "3",
                    "--out", str(tmp_path / "prior.json"), "-q"], check=True)
    g = hpn.train_habit(train, density="mixture", components=2, hidden=[16], epochs=4, seed=1, quiet=True)
    assert g.density == "mixture"
    assert g.to_dict()["networks"] == json.loads((tmp_path / "g.json").read_text())["networks"]
    l = g.log_likelihood(test.states, test.commands, test.actions)
    assert l.shape == (len(test.states), g.num_operators) and np.isfinite(l).all()
    files = [str(tmp_path / name) for name in ("test.h5", "f.json", "g.json")]
    subprocess.run([tool, "score", "--data", files[0], "--dynamics", files[1], "--habits", files[2],
                    "--state-prior", str(tmp_path / "prior.json"), "--candidates", "6", "--trials", "30",
                    "--out", str(tmp_path / "cli.json"), "-q"], check=True)
    cli = json.loads((tmp_path / "cli.json").read_text())
    mine = hpn.score(*files, state_prior=tmp_path / "prior.json", candidates=6, trials=30, quiet=True)
    assert cli["config"]["habit_density"] == mine["config"]["habit_density"] == "mixture"
    assert cli["config"]["state_prior"] == mine["config"]["state_prior"] == "mixture"
    assert mine["mass_gt"] == cli["mass_gt"] and mine["win_rate"] == cli["win_rate"]
    uniform = hpn.score(*files, candidates=6, trials=30, quiet=True)
    assert uniform["config"]["state_prior"] == "none"
    assert uniform["mass_gt"]["physics_only"] != mine["mass_gt"]["physics_only"]  # the prior is read
