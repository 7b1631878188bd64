"""hpn's models and their bridge to PyTorch.

hpn's model file (a JSON dict: ``model.to_dict()``) is the exchange format. A network is

    y = skip(x) + out.mean + out.scale * mlp((x - in.mean) / in.scale)

with ``mlp`` a stack of affine layers and one activation (tanh, relu, silu or selu)
between them, and ``skip`` copying the first ``skip_dim`` inputs onto the outputs (the
residual dynamics model z' = z + delta(z, a)). Inputs are [z; a] for f, [z; u] for a
per-operator habit g_k.

    f = hpn.models.from_torch(net, kind="residual", input_normalizer=(mean, scale),
                              output_normalizer=(mean, scale), held_out=valid_set)
    g = hpn.models.from_torch([net_0, net_1, ...], kind="habit", state_dim=7, ...)
    torch_f = hpn.models.to_torch(f)           # an nn.Module computing f's prediction
    hpn.models.predict_numpy(f.to_dict(), x)   # the forward pass in numpy, no hpn code

PyTorch is optional: ``from_torch`` and ``to_torch`` import it when called; the numpy
forward pass needs only numpy.
"""
import numpy as np

from ._hpn import DynamicsModel, HabitModel

__all__ = ["DynamicsModel", "HabitModel", "from_torch", "to_torch", "predict_numpy",
           "network_forward"]

_SELU_SCALE = 1.0507009873554804934193349852946
_SELU_ALPHA = 1.6732632423543772848170429916717

_ACTIVATIONS = {
    "tanh": np.tanh,
    "relu": lambda x: np.maximum(x, 0.0),
    "silu": lambda x: x / (1.0 + np.exp(-x)),
    "selu": lambda x: np.where(x > 0, _SELU_SCALE * x, _SELU_SCALE * _SELU_ALPHA * np.expm1(np.minimum(x, 0.0))),
}


def _layers(network):
    """(W, b) per layer of a model file's network: W is (out, in), as torch's Linear."""
    widths = network["widths"]
    p = np.asarray(network["parameters"], dtype=np.float64)
    layers, offset = [], 0
    for n_in, n_out in zip(widths[:-1], widths[1:]):
        # hpn stores W column-major (element (o, i) at o + i * n_out), then b.
        w = p[offset:offset + n_in * n_out].reshape(n_in, n_out).T
        b = p[offset + n_in * n_out:offset + n_in * n_out + n_out]
        layers.append((w, b))
        offset += n_in * n_out + n_out
    return layers


def network_forward(network, inputs):
    """One network of a model file on (N, in) inputs -> (N, out), in numpy alone."""
    x = np.asarray(inputs, dtype=np.float64)
    activate = _ACTIVATIONS[network["activation"]]
    a = (x - np.asarray(network["input_normalizer"]["mean"])) / np.asarray(network["input_normalizer"]["scale"])
    layers = _layers(network)
    for i, (w, b) in enumerate(layers):
        a = a @ w.T + b
        if i + 1 < len(layers):
            a = activate(a)
    y = np.asarray(network["output_normalizer"]["mean"]) + np.asarray(network["output_normalizer"]["scale"]) * a
    skip = network["skip_dim"]
    if skip:
        y[:, :skip] += x[:, :skip]
    return y


def predict_numpy(model, inputs, operator=0):
    """A model file's prediction (a dict, or a DynamicsModel / HabitModel) on (N, in)
    inputs ([z, a] for f, [z, u] for g) in numpy: an independent check of hpn's own."""
    if not isinstance(model, dict):
        model = model.to_dict()
    if model["hpn_model"] == "habit":
        if model["pooled"]:
            raise ValueError("predict_numpy: a pooled habit model's operator code is not modelled here")
        return network_forward(model["networks"][operator], inputs)
    return network_forward(model["networks"][0], inputs)


def _torch():
    try:
        import torch
    except ImportError as error:
        raise ImportError("hpn.models.from_torch / to_torch need PyTorch (Debian: python3-torch; "
                          "scripts/install_deps.sh --with-torch installs it)") from error
    return torch


def _network_from_torch(module, input_normalizer, output_normalizer, skip_dim):
    """A model file's network from an nn.Sequential of Linear layers with one activation."""
    torch = _torch()
    nn = torch.nn
    names = {nn.Tanh: "tanh", nn.ReLU: "relu", nn.SiLU: "silu", nn.SELU: "selu"}
    linears, activations = [], set()
    children = list(module.children()) if isinstance(module, nn.Sequential) else [module]
    for i, child in enumerate(children):
        if isinstance(child, nn.Linear):
            linears.append(child)
        elif type(child) in names:
            activations.add(names[type(child)])
        elif isinstance(child, (nn.Identity, nn.Dropout)):
            continue  # no-ops at evaluation
        else:
            raise ValueError(f"from_torch: layer {i} is {type(child).__name__}; hpn's networks are Linear layers "
                             f"with one activation (Tanh, ReLU, SiLU or SELU) between them")
    if not linears:
        raise ValueError("from_torch: the module has no Linear layer")
    if len(activations) > 1:
        raise ValueError(f"from_torch: the module mixes activations {sorted(activations)}; hpn's networks use one")
    if len(linears) > 1 and not activations:
        raise ValueError("from_torch: Linear layers without an activation between them (fold them into one)")
    if isinstance(module, nn.Sequential) and len(linears) > 1:
        kinds = ["linear" if isinstance(c, nn.Linear) else "act" for c in children
                 if not isinstance(c, (nn.Identity, nn.Dropout))]
        expected = ["linear", "act"] * (len(linears) - 1) + ["linear"]
        if kinds != expected:
            raise ValueError("from_torch: the layers must alternate Linear, activation, ..., Linear")
    widths = [linears[0].in_features] + [layer.out_features for layer in linears]
    for a, b in zip(linears[:-1], linears[1:]):
        if a.out_features != b.in_features:
            raise ValueError(f"from_torch: a Linear of {a.out_features} outputs feeds one of {b.in_features} inputs")
    parameters = []
    for layer in linears:
        w = layer.weight.detach().double().cpu().numpy()
        b = (layer.bias.detach().double().cpu().numpy() if layer.bias is not None
             else np.zeros(layer.out_features))
        parameters.extend(w.ravel(order="F").tolist())  # column-major, as hpn stores W
        parameters.extend(b.tolist())

    def normalizer(given, dim, name):
        if given is None:
            return {"mean": [0.0] * dim, "scale": [1.0] * dim}
        mean, scale = (np.asarray(v, dtype=np.float64).reshape(-1) for v in given)
        if mean.shape != (dim,) or scale.shape != (dim,):
            raise ValueError(f"from_torch: {name} must be (mean, scale) of {dim} values each")
        return {"mean": mean.tolist(), "scale": scale.tolist()}

    return {"widths": widths, "activation": activations.pop() if activations else "tanh",
            "skip_dim": skip_dim,
            "input_normalizer": normalizer(input_normalizer, widths[0], "input_normalizer"),
            "output_normalizer": normalizer(output_normalizer, widths[-1], "output_normalizer"),
            "parameters": parameters}


def _rows(data, fields):
    """Held-out arrays from an hpn Dataset or a dict / tuple of arrays."""
    if isinstance(data, dict):
        return [np.asarray(data[f]) for f in fields]
    if isinstance(data, (tuple, list)):
        return [np.asarray(a) for a in data]
    return [getattr(data, f) for f in fields]


def from_torch(module, kind, *, state_dim=None, input_normalizer=None, output_normalizer=None,
               noise_sigma=None, held_out=None, training=None):
    """An hpn model from PyTorch MLPs (nn.Sequential of Linear and Tanh/ReLU/SiLU/SELU).

    kind: "linear", "mlp" or "residual" for a dynamics model f ([z, a] -> z'; for
    residual the module predicts the normalised step, and z is added back), or "habit"
    for per-operator habit models (``module`` a list of one network per operator, each
    [z, u] -> a; ``state_dim`` says where z ends). The module sees normalised inputs
    and its outputs are de-normalised: each normaliser is (mean, scale) or None for the
    identity (one pair, or for habits a list of one per operator).

    noise_sigma: the diagonal noise (dim z' for f; one vector per operator for g), or
    None to fit it on ``held_out`` as hpn's training does (RMS residual): an hpn
    Dataset, or arrays (states, actions, next_states) for f, (states, commands,
    actions, operator) for g. ``training`` is stored as the file's training record.
    """
    record = dict(training or {"command": "python hpn.models.from_torch"})
    if kind in ("linear", "mlp", "residual"):
        network = _network_from_torch(module, input_normalizer, output_normalizer, 0)
        dz = network["widths"][-1]
        da = network["widths"][0] - dz
        if da < 1:
            raise ValueError(f"from_torch: a dynamics network maps [z, a] -> z', but this one maps "
                             f"{network['widths'][0]} -> {dz}")
        if kind == "linear" and len(network["widths"]) != 2:
            raise ValueError("from_torch: kind 'linear' is one Linear layer")
        network["skip_dim"] = dz if kind == "residual" else 0
        model = DynamicsModel.from_dict({
            "hpn_model": "dynamics", "format_version": 1, "kind": kind,
            "hidden": network["widths"][1:-1], "activation": network["activation"],
            "state_dim": dz, "action_dim": da, "networks": [network],
            "noise_sigma": (np.ones(dz) if noise_sigma is None else np.asarray(noise_sigma, float)).tolist(),
            "training": record})
        if noise_sigma is None:
            if held_out is None:
                raise ValueError("from_torch: give noise_sigma, or held_out data to fit it on")
            model = model.fit_noise(*_rows(held_out, ("states", "actions", "next_states")))
        return model
    if kind != "habit":
        raise ValueError(f"from_torch: kind is '{kind}', but must be linear, mlp, residual or habit")
    modules = list(module) if isinstance(module, (list, tuple)) else [module]
    if state_dim is None:
        raise ValueError("from_torch: a habit model needs state_dim (its networks read [z, u])")
    k = len(modules)

    def per_operator(given):
        """A list of K (mean, scale) pairs (or None), or one pair for every operator."""
        if given is None:
            return [None] * k
        if isinstance(given, list) and len(given) == k and all(
                g is None or (len(g) == 2 and np.ndim(g[0]) == 1) for g in given):
            return given
        return [given] * k

    inputs, outputs = per_operator(input_normalizer), per_operator(output_normalizer)
    networks = [_network_from_torch(m, i, o, 0) for m, i, o in zip(modules, inputs, outputs)]
    first = networks[0]
    for i, n in enumerate(networks):
        if n["widths"] != first["widths"] or n["activation"] != first["activation"]:
            raise ValueError(f"from_torch: operator {i}'s network differs in shape from operator 0's")
    da = first["widths"][-1]
    du = first["widths"][0] - state_dim
    if du < 1:
        raise ValueError(f"from_torch: the networks read {first['widths'][0]} inputs, not [z ({state_dim}), u]")
    sigma = (np.ones((k, da)) if noise_sigma is None else np.asarray(noise_sigma, float).reshape(k, da))
    model = HabitModel.from_dict({
        "hpn_model": "habit", "format_version": 1, "pooled": False, "hidden": first["widths"][1:-1],
        "activation": first["activation"], "state_dim": state_dim, "command_dim": du, "action_dim": da,
        "num_operators": k, "networks": networks, "noise_sigma": sigma.tolist(), "training": record})
    if noise_sigma is None:
        if held_out is None:
            raise ValueError("from_torch: give noise_sigma, or held_out data to fit it on")
        states, commands, actions, operators = _rows(held_out, ("states", "commands", "actions", "operator"))
        operators = np.asarray(operators)
        for op in range(k):
            rows = operators == op
            if not rows.any():
                raise ValueError(f"from_torch: held_out has no rows of operator {op}, so its noise cannot be "
                                 "fitted: give noise_sigma, or held-out data of every operator")
            model = model.fit_noise(states[rows], commands[rows], actions[rows], op)
    return model


def to_torch(model):
    """PyTorch modules computing an hpn model's prediction (float64).

    A DynamicsModel gives one module: forward(states, actions) -> f(z, a). A
    per-operator HabitModel gives an nn.ModuleList of one module per operator:
    forward(states, commands) -> g_k(z, u). Each holds ``network`` (the nn.Sequential
    between the normalisers, the part from_torch takes back) and the normalisers and
    skip as buffers.
    """
    torch = _torch()
    nn = torch.nn
    activations = {"tanh": nn.Tanh, "relu": nn.ReLU, "silu": nn.SiLU, "selu": nn.SELU}

    class HpnNetwork(nn.Module):
        """y = skip(x) + out_mean + out_scale * network((x - in_mean) / in_scale), x = [first, second]."""

        def __init__(self, spec):
            super().__init__()
            layers = []
            for i, (w, b) in enumerate(_layers(spec)):
                linear = nn.Linear(w.shape[1], w.shape[0]).double()
                with torch.no_grad():
                    linear.weight.copy_(torch.from_numpy(w.copy()))
                    linear.bias.copy_(torch.from_numpy(b.copy()))
                layers.append(linear)
                if i + 1 < len(spec["widths"]) - 1:
                    layers.append(activations[spec["activation"]]())
            self.network = nn.Sequential(*layers)
            self.skip_dim = spec["skip_dim"]
            for name, key in (("in", "input_normalizer"), ("out", "output_normalizer")):
                for part in ("mean", "scale"):
                    self.register_buffer(f"{name}_{part}", torch.tensor(spec[key][part], dtype=torch.float64))

        def forward(self, first, second):
            x = torch.cat([first, second], dim=-1)
            y = self.out_mean + self.out_scale * self.network((x - self.in_mean) / self.in_scale)
            if self.skip_dim:
                y = torch.cat([y[..., :self.skip_dim] + x[..., :self.skip_dim], y[..., self.skip_dim:]], dim=-1)
            return y

    spec = model.to_dict()
    if spec["hpn_model"] == "dynamics":
        return HpnNetwork(spec["networks"][0])
    if spec["pooled"]:
        raise ValueError("to_torch: a pooled habit model (with its operator code) is not converted; "
                         "per-operator models are")
    return nn.ModuleList([HpnNetwork(n) for n in spec["networks"]])
