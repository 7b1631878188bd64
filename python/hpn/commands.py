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
writes a report writes it to a temporary file, returned the same way. Progress bars go
to stderr unless quiet=True (the default here: pass quiet=False to see them).
"""
import json
import os
import pathlib
import tempfile

from . import _hpn

# Commands whose --out is a dataset or a model rather than a report.
_WRITES_FILES = {"generate", "import robomimic", "train dynamics", "train habit", "flow train",
                 "flow physics train", "pixel train"}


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


def run(command, *args, quiet=True, **options):
    """Runs ``hpn COMMAND ...`` in this process and returns its JSON report as a dict
    (None for a command that writes a dataset or a model: read those with
    read_dataset, DynamicsModel.load, FlowModel.load, ...). ``command`` may name a
    subcommand ("flow sample"). Raises ValueError for a bad command line (the CLI's
    message), DatasetError for a bad file, as the CLI would report them."""
    words = command.split()
    if not words:
        raise ValueError("run: name a command (see hpn --help)")
    name, sub = words[0], words[1:]
    out = options.get("out")
    temporary = None
    if out is None and " ".join(words) not in _WRITES_FILES and name not in ("info", "generate"):
        temporary = tempfile.NamedTemporaryFile(suffix=".json", delete=False)
        temporary.close()
        options["out"] = out = temporary.name
    try:
        code = _hpn._run(name, sub + [os.fspath(a) for a in args] + _flags(dict(options, quiet=quiet)))
        if code != 0:
            raise RuntimeError(f"hpn {command} exited with code {code}")
        path = pathlib.Path(os.fspath(out)) if out is not None else None
        writes_file = " ".join(words) in _WRITES_FILES
        if writes_file or path is None or path.suffix != ".json" or not path.exists():
            return None
        return json.loads(path.read_text())
    finally:
        if temporary is not None and os.path.exists(temporary.name):
            os.unlink(temporary.name)
