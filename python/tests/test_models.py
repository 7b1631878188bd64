"""hpn's models from Python: trained as the CLI trains them, evaluated on rows, saved,
loaded, rebuilt from their dict, checked against a numpy forward pass, and refused."""
import json
import subprocess

import numpy as np
import pytest

import hpn


def test_python_training_is_the_clis(world, tool, tmp_path):
    """The same options and seed give the same parameters as hpn train dynamics|habit."""
    train, _ = world
    hpn.write_dataset(train, tmp_path / "train.h5")
    subprocess.run([tool, "train", "dynamics", "--data", str(tmp_path / "train.h5"), "--hidden", "32,32",
                    "--epochs", "8", "--seed", "1", "--out", str(tmp_path / "f.json"), "-q"], check=True)
    subprocess.run([tool, "train", "habit", "--data", str(tmp_path / "train.h5"), "--hidden", "16",
                    "--epochs", "8", "--seed", "1", "--out", str(tmp_path / "g.json"), "-q"], check=True)
    f = hpn.train_dynamics(train, hidden=[32, 32], epochs=8, seed=1, quiet=True)
    g = hpn.train_habit(train, hidden=[16], epochs=8, seed=1, quiet=True)
    for model, path in ((f, "f.json"), (g, "g.json")):
        cli = json.loads((tmp_path / path).read_text())
        mine = model.to_dict()
        assert mine["networks"] == cli["networks"] and mine["noise_sigma"] == cli["noise_sigma"]
        assert mine["training"]["config"] == cli["training"]["config"]
        assert mine["training"]["command"].startswith("python hpn.train_")


def test_precision_and_threads_are_the_clis(world, tool, tmp_path):
    """precision= is --precision (float64 gives other parameters than float32's default), and
    the thread cap changes no parameter."""
    train, _ = world
    hpn.write_dataset(train, tmp_path / "train.h5")
    subprocess.run([tool, "train", "dynamics", "--data", str(tmp_path / "train.h5"), "--hidden", "16",
                    "--epochs", "3", "--precision", "float64", "--threads", "1", "--out", str(tmp_path / "f.json"),
                    "-q"], check=True)
    cli = json.loads((tmp_path / "f.json").read_text())
    before = hpn.threads()
    hpn.set_threads(1)
    assert hpn.threads() == 1
    one = hpn.train_dynamics(train, hidden=[16], epochs=3, precision="float64", quiet=True).to_dict()
    hpn.set_threads(None)
    assert hpn.threads() == before
    two = hpn.train_dynamics(train, hidden=[16], epochs=3, precision="float64", quiet=True).to_dict()
    in_float32 = hpn.train_dynamics(train, hidden=[16], epochs=3, quiet=True).to_dict()
    assert one["networks"] == two["networks"] == cli["networks"]
    assert cli["training"]["config"]["precision"] == "float64"
    assert in_float32["training"]["config"]["precision"] == "float32"
    assert in_float32["networks"] != one["networks"]
    with pytest.raises(ValueError, match="precision"):
        hpn.train_habit(train, density="mixture", precision="float32", quiet=True)
    with pytest.raises(ValueError, match="precision"):
        hpn.train_dynamics(train, precision="float16", quiet=True)


def test_predict_and_log_likelihood_are_batched_rows(world, trained):
    _, test = world
    f, g, pooled = trained
    z, a, zn, u = test.states, test.actions, test.next_states, test.commands
    n = len(test)
    assert f.predict(z, a).shape == (n, 7)
    l_phys = f.log_likelihood(z, a, zn)
    # log N(z'; f, diag sigma^2) by hand.
    r = (zn - f.predict(z, a)) / f.noise_sigma
    by_hand = -0.5 * (r ** 2).sum(1) - np.log(f.noise_sigma).sum() - 0.5 * 7 * np.log(2 * np.pi)
    np.testing.assert_allclose(l_phys, by_hand, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(f.mahalanobis2(z, a, zn), (r ** 2).sum(1), rtol=1e-12)
    every = g.log_likelihood(z, u, a)
    assert every.shape == (n, g.num_operators)
    for k in range(g.num_operators):
        np.testing.assert_array_equal(every[:, k], g.log_likelihood(z, u, a, k))
    assert pooled.log_likelihood(z, u, a, "any").shape == (n,)
    with pytest.raises(ValueError, match="operator"):
        g.log_likelihood(z, u, a, 9)
    with pytest.raises(ValueError, match=r"states is \(\d+, 3\)"):
        f.predict(z[:, :3], a)
    bad = z.copy()
    bad[4, 2] = np.inf
    with pytest.raises(ValueError, match="row 4, column 2"):
        f.predict(bad, a)


def test_numpy_forward_pass_matches_hpn(world, trained):
    """An independent re-implementation of the model file's network (numpy only)."""
    _, test = world
    f, g, _ = trained
    np.testing.assert_allclose(hpn.models.predict_numpy(f, np.hstack([test.states, test.actions])),
                               f.predict(test.states, test.actions), rtol=0, atol=1e-12)
    for k in (0, 2):
        np.testing.assert_allclose(hpn.models.predict_numpy(g, np.hstack([test.states, test.commands]), k),
                                   g.predict(test.states, test.commands, k), rtol=0, atol=1e-12)


def test_save_load_and_dict_round_trip(trained, tmp_path, world):
    _, test = world
    f, g, _ = trained
    f.save(tmp_path / "f.json")
    g.save(tmp_path / "g.json")
    f2, g2 = hpn.DynamicsModel.load(tmp_path / "f.json"), hpn.HabitModel.load(tmp_path / "g.json")
    np.testing.assert_array_equal(f2.predict(test.states, test.actions), f.predict(test.states, test.actions))
    np.testing.assert_array_equal(g2.predict(test.states, test.commands, 1), g.predict(test.states, test.commands, 1))
    assert f2.training == f.training
    d = f.to_dict()
    assert hpn.DynamicsModel.from_dict(d).to_dict() == d
    d["networks"][0]["parameters"][5] = 1e9  # beyond what any training writes
    with pytest.raises(hpn.DatasetError, match=r"networks\[0\].parameters\[5\]"):
        hpn.DynamicsModel.from_dict(d)
    with pytest.raises(hpn.DatasetError, match="habit model"):
        hpn.HabitModel.from_dict(f.to_dict())
    with pytest.raises(hpn.DatasetError):
        hpn.DynamicsModel.load(tmp_path / "missing.json")


def test_fit_noise_is_the_rms_residual(world, trained):
    _, test = world
    f, g, _ = trained
    refit = f.fit_noise(test.states, test.actions, test.next_states)
    residual = f.predict(test.states, test.actions) - test.next_states
    np.testing.assert_allclose(refit.noise_sigma, np.sqrt((residual ** 2).mean(0)), rtol=1e-12)
    rows = test.operator == 1
    refit_g = g.fit_noise(test.states[rows], test.commands[rows], test.actions[rows], 1)
    residual = g.predict(test.states[rows], test.commands[rows], 1) - test.actions[rows]
    np.testing.assert_allclose(refit_g.noise_sigma(1), np.sqrt((residual ** 2).mean(0)), rtol=1e-12)
    np.testing.assert_array_equal(refit_g.noise_sigma(0), g.noise_sigma(0))


def test_training_options_are_checked(world):
    train, _ = world
    with pytest.raises(ValueError, match="dynamics model"):
        hpn.train_dynamics(train, model="transformer", quiet=True)
    with pytest.raises(ValueError, match="epochs"):
        hpn.train_habit(train, epochs=0, quiet=True)
    with pytest.raises(ValueError, match="exclude_operator"):
        hpn.train_dynamics(train, exclude_operator=7, quiet=True)
