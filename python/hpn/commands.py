"""The hpn tool's commands from Python, in this process: every study and readout the CLI
has (interventions, multistep, louo, fingerprint, adaptation, flows, pixels, ...), with
its options, defaults and checks.

    r = hpn.run("intervene", data="test.h5", dynamics="f.json", seeds=[0, 1, 2])
    r["ratios"]["shuffle"]
    hpn.run("flow train", data="train.h5", out="flow.json", epochs=5)   # writes a model

Keyword arguments are the command's flags, dashes as underscores: ``value`` gives
``--name value``, a list or tuple ``--name a,b,c``, True a switch (``--quiet``),
False or None nothing. Positional arguments pass through as they are. A JSON report
written to ``out`` is read back and returned as a dict; without ``out`` a command that
writes a report writes it to a temporary file, returned the same way. Progress bars and
summaries print as the CLI's do (quiet=True where the command has --quiet).
"""
import json
import os
import pathlib
import tempfile

from . import _hpn

# Commands whose output is not a JSON report (a dataset, a model, a CSV) or that take
# no --out: run() supplies no temporary --out for these and returns None.
_NO_REPORT = {"info", "demo", "generate", "import robomimic", "train dynamics", "train habit", "flow train",
              "flow physics train", "flow sample", "flow logp", "pixel train"}


def _flags(options):
    args = []
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            args.append(flag)
        elif isinstance(value, (list, tuple)):
            args += [flag, ",".join(str(v) for v in value)]
        else:
            args += [flag, os.fspath(value) if isinstance(value, os.PathLike) else str(value)]
    return args


def run(command, *args, **options):
    """Runs ``hpn COMMAND ...`` in this process and returns its JSON report as a dict
    (None for a command that writes a dataset, a model or a CSV: read those with
    read_dataset, DynamicsModel.load, FlowModel.load, numpy, ...). ``command`` may name
    a subcommand ("flow sample"). Progress and summaries print as the CLI's do; pass
    quiet=True where the command has --quiet. Raises ValueError for a bad command line
    (the CLI's message), DatasetError for a bad file, as the CLI would report them."""
    words = command.split()
    if not words:
        raise ValueError("run: name a command (see hpn --help)")
    name, sub = words[0], words[1:]
    reports = " ".join(words) not in _NO_REPORT
    temporary = None
    if options.get("out") is None and reports:
        temporary = tempfile.NamedTemporaryFile(suffix=".json", delete=False)
        temporary.close()
        options["out"] = temporary.name
    out = options.get("out")
    try:
        code = _hpn._run(name, sub + [os.fspath(a) for a in args] + _flags(options))
        if code != 0:
            raise RuntimeError(f"hpn {command} exited with code {code}")
        path = pathlib.Path(os.fspath(out)) if out is not None else None
        if not reports or path is None or path.suffix != ".json" or not path.exists():
            return None
        return json.loads(path.read_text())
    finally:
        if temporary is not None and os.path.exists(temporary.name):
            os.unlink(temporary.name)
