"""The hpn tool's commands from Python: every study and readout the CLI has
(interventions, multistep, louo, fingerprint, adaptation, flows, pixels, ...), with its
options, defaults and checks, run by the hpn executable (``tool()`` says which).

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
import shutil
import subprocess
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


def tool():
    """The hpn executable run() runs: $HPN_TOOL if set, else the one built or installed
    with this package, else ``hpn`` on PATH. Raises FileNotFoundError if there is none."""
    path = os.environ.get("HPN_TOOL")
    if path:
        return path
    try:
        from . import _location  # written by the build: where its hpn is, or will be installed
        here = pathlib.Path(__file__).resolve().parent
        candidate = (here / _location.TOOL).resolve()
        if candidate.is_file():
            return str(candidate)
    except ImportError:
        pass
    found = shutil.which("hpn")
    if found is None:
        raise FileNotFoundError("hpn.run: no hpn executable (set HPN_TOOL to its path, or put it on PATH)")
    return found


def run(command, *args, **options):
    """Runs ``hpn COMMAND ...`` (the executable tool()) and returns its JSON report as a dict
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
        with tempfile.TemporaryDirectory() as scratch:
            error_file = os.path.join(scratch, "error.json")
            # The thread cap of hpn.set_threads reaches the tool as HPN_NUM_THREADS.
            env = dict(os.environ, HPN_ERROR_FILE=error_file, HPN_NUM_THREADS=str(_hpn.threads()))
            code = subprocess.run([tool(), name] + sub + [os.fspath(a) for a in args] + _flags(options),
                                  env=env).returncode
            if code != 0:
                _raise(command, code, error_file)
        path = pathlib.Path(os.fspath(out)) if out is not None else None
        if not reports or path is None or path.suffix != ".json" or not path.exists():
            return None
        return json.loads(path.read_text())
    finally:
        if temporary is not None and os.path.exists(temporary.name):
            os.unlink(temporary.name)


def _raise(command, code, error_file):
    """The exception of a failed run, from the error the tool recorded: ValueError for a
    bad command line or an argument a check refuses, DatasetError for a bad file,
    RuntimeError otherwise (a solver that failed, a full disk)."""
    try:
        with open(error_file) as f:
            record = json.load(f)
    except (OSError, ValueError):
        record = {"kind": "error", "message": f"hpn {command} exited with code {code}"}
    kind, message = record.get("kind"), record.get("message", "")
    if kind in ("usage", "argument"):
        raise ValueError(message)
    if kind == "data":
        raise _hpn.DatasetError(message)
    raise RuntimeError(message)
