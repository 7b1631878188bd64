#!/usr/bin/python3
"""hpn.score from Python against `hpn score` from the CLI, on the same files: wall time of
each, interleaved (CLI, Python, CLI, Python, ...) so the machine's drift hits both, and
the median of the repeats. Both read the dataset and the models and score with the same
options; the CLI also writes its report (to /dev/null's folder: a temporary file).

  PYTHONPATH=build/python /usr/bin/python3 bench/python_score_overhead.py \\
      --tool build/tool/hpn --demo-dir hpn_demo [--repeats 5] [--seeds 0]

--demo-dir is a folder `hpn demo --out-dir` wrote (test.h5, dynamics.json, habits.json,
pooled_habits.json).
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

import hpn

parser = argparse.ArgumentParser()
parser.add_argument("--tool", required=True)
parser.add_argument("--demo-dir", required=True)
parser.add_argument("--repeats", type=int, default=5)
parser.add_argument("--seeds", default="0")
args = parser.parse_args()
d = pathlib.Path(args.demo_dir)
files = [str(d / name) for name in ("test.h5", "dynamics.json", "habits.json", "pooled_habits.json")]
with tempfile.TemporaryDirectory() as tmp:
    cli_seconds, python_seconds = [], []
    for _ in range(args.repeats):
        start = time.perf_counter()
        subprocess.run([args.tool, "score", "--data", files[0], "--dynamics", files[1], "--habits", files[2],
                        "--pooled-habits", files[3], "--seeds", args.seeds, "--out", f"{tmp}/cli.json", "-q"],
                       check=True)
        cli_seconds.append(time.perf_counter() - start)
        start = time.perf_counter()
        report = hpn.score(files[0], files[1], files[2], pooled_habits=files[3],
                           seeds=[int(s) for s in args.seeds.split(",")], quiet=True)
        python_seconds.append(time.perf_counter() - start)
        cli = json.loads(pathlib.Path(f"{tmp}/cli.json").read_text())
        same = ({k: v for k, v in cli.items() if k != "command"} ==
                {k: v for k, v in report.items() if k != "command"})
        if not same:
            raise SystemExit("python_score_overhead: hpn.score's report differs from hpn score's")
cli_median, python_median = statistics.median(cli_seconds), statistics.median(python_seconds)
print(json.dumps({"cli_seconds": cli_seconds, "python_seconds": python_seconds, "cli_median": cli_median,
                  "python_median": python_median, "python_over_cli": python_median / cli_median,
                  "same_report": True}, indent=1))
