"""PyTorch <-> hpn: MLPs converted both ways, predictions kept to 1e-6 (float64 gives
far less). Runs where PyTorch is installed (Debian python3-torch; scripts/install_deps.sh
--with-torch); without it pytest reports these tests skipped with the reason, and
test_models.py's numpy forward pass still checks hpn's network against an independent
implementation."""
import numpy as np
import pytest

import hpn

torch = pytest.importorskip("torch", reason="PyTorch is not installed (scripts/install_deps.sh --with-torch)")
nn = torch.nn


def normalizer(rng, dim):
    return rng.normal(size=dim), rng.uniform(0.5, 2.0, size=dim)


def by_hand(net, x, inputs, outputs, skip):
    """The network between normalisers, as hpn defines it, computed in torch."""
    with torch.no_grad():
        y = net(torch.from_numpy((x - inputs[0]) / inputs[1])).numpy() * outputs[1] + outputs[0]
    y[:, :skip] += x[:, :skip]
    return y


@pytest.mark.parametrize("kind, activation", [("residual", nn.Tanh), ("mlp", nn.ReLU), ("mlp", nn.SiLU),
                                              ("residual", nn.SELU), ("linear", None)])
def test_dynamics_round_trip(world, kind, activation):
    _, test = world
    rng = np.random.default_rng(0)
    torch.manual_seed(0)
    layers = [nn.Linear(14, 7)] if activation is None else \
        [nn.Linear(14, 24), activation(), nn.Linear(24, 24), activation(), nn.Linear(24, 7)]
    net = nn.Sequential(*layers).double()
    inputs, outputs = normalizer(rng, 14), normalizer(rng, 7)
    f = hpn.models.from_torch(net, kind=kind, input_normalizer=inputs, output_normalizer=outputs,
                              held_out=test)
    x = np.hstack([test.states, test.actions])
    expected = by_hand(net, x, inputs, outputs, 7 if kind == "residual" else 0)
    hpn_prediction = f.predict(test.states, test.actions)
    assert np.abs(hpn_prediction - expected).max() < 1e-6
    # The noise was fitted on the held-out data, as hpn's training fits it.
    np.testing.assert_allclose(f.noise_sigma, np.sqrt(((expected - test.next_states) ** 2).mean(0)), rtol=1e-9)
    back = hpn.models.to_torch(f)
    with torch.no_grad():
        again = back(torch.tensor(test.states), torch.tensor(test.actions)).numpy()
    assert np.abs(again - hpn_prediction).max() < 1e-6
    # And the network part converts back to the same model.
    f2 = hpn.models.from_torch(back.network, kind=kind, input_normalizer=inputs, output_normalizer=outputs,
                               noise_sigma=f.noise_sigma)
    assert f2.to_dict()["networks"] == f.to_dict()["networks"]


def test_float32_modules_convert_within_float32_rounding(world):
    _, test = world
    torch.manual_seed(1)
    net = nn.Sequential(nn.Linear(14, 32), nn.Tanh(), nn.Linear(32, 7))  # float32, as torch trains
    f = hpn.models.from_torch(net, kind="residual", noise_sigma=np.full(7, 0.01))
    with torch.no_grad():
        torch_prediction = net(torch.from_numpy(np.hstack([test.states, test.actions])).float()).double().numpy()
    assert np.abs(f.predict(test.states, test.actions) - (torch_prediction + test.states)).max() < 1e-5


def test_habit_models_round_trip(world, trained):
    _, test = world
    _, g, _ = trained
    modules = hpn.models.to_torch(g)
    assert len(modules) == g.num_operators
    with torch.no_grad():
        for k, module in enumerate(modules):
            torch_prediction = module(torch.tensor(test.states), torch.tensor(test.commands)).numpy()
            assert np.abs(torch_prediction - g.predict(test.states, test.commands, k)).max() < 1e-6
    spec = g.to_dict()["networks"]
    norms = lambda key: [(n[key]["mean"], n[key]["scale"]) for n in spec]  # noqa: E731
    g2 = hpn.models.from_torch([m.network for m in modules], kind="habit", state_dim=7,
                               input_normalizer=norms("input_normalizer"),
                               output_normalizer=norms("output_normalizer"),
                               held_out=(test.states, test.commands, test.actions, test.operator))
    assert g2.to_dict()["networks"] == spec
    for k in range(g.num_operators):
        rows = test.operator == k
        residual = g.predict(test.states[rows], test.commands[rows], k) - test.actions[rows]
        np.testing.assert_allclose(g2.noise_sigma(k), np.sqrt((residual ** 2).mean(0)), rtol=1e-9)


def test_unsupported_modules_are_refused():
    with pytest.raises(ValueError, match="LayerNorm"):
        hpn.models.from_torch(nn.Sequential(nn.Linear(14, 8), nn.LayerNorm(8), nn.Linear(8, 7)), kind="mlp",
                              noise_sigma=np.ones(7))
    with pytest.raises(ValueError, match="mixes activations"):
        hpn.models.from_torch(nn.Sequential(nn.Linear(14, 8), nn.Tanh(), nn.Linear(8, 8), nn.ReLU(),
                                            nn.Linear(8, 7)), kind="mlp", noise_sigma=np.ones(7))
    with pytest.raises(ValueError, match="held_out"):
        hpn.models.from_torch(nn.Linear(14, 7), kind="linear")
    with pytest.raises(ValueError, match="no rows of operator 1"):
        hpn.models.from_torch([nn.Linear(11, 7), nn.Linear(11, 7)], kind="habit", state_dim=7,
                              held_out=(np.zeros((3, 7)), np.zeros((3, 4)), np.zeros((3, 7)), np.zeros(3, int)))
    with pytest.raises(ValueError, match="kind"):
        hpn.models.from_torch(nn.Linear(14, 7), kind="transformer", noise_sigma=np.ones(7))
