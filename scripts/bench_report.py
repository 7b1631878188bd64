"""make bench-report: hpn's benchmarks and hpn's peer programs (bench/peers/) in one sitting
on one machine, written to docs/benchmarks.md with a bar chart (docs/figures/benchmarks.svg).

Each workload row: hpn's figure, the peer's figure, their ratio (> 1: hpn is faster), all
measured by this run. A peer this machine cannot run (no python3-torch, no TORCHCFM_SRC)
is reported as missing with the reason, never dropped. The machine's facts (CPU, threads,
library versions, the environment variables that change BLAS kernels) head the report.
Only the Python standard library is used here; the peers need Debian's python3-torch,
python3-pot, python3-scipy.

    /usr/bin/python3 scripts/bench_report.py --build-dir build --out docs/benchmarks.md
"""
import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PYTHON = "/usr/bin/python3"
BLAS_VARIABLES = ["OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                  "MKL_NUM_THREADS", "HPN_NUM_THREADS", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_"]
PACKAGES = ["libeigen3-dev", "libtbb-dev", "libceres-dev", "libsundials-dev", "libbenchmark-dev", "python3-torch",
            "python3-pot", "python3-scipy", "python3-numpy"]


def log(text):
    print(f"bench-report: {text}", file=sys.stderr, flush=True)


def run(command, env=None):
    log(" ".join(command))
    return subprocess.run(command, capture_output=True, text=True, env=env)


def benchmarks(build, program, pattern):
    """Google Benchmark entries of build/bench/<program> matching pattern, by name."""
    result = run([str(build / "bench" / program), f"--benchmark_filter={pattern}", "--benchmark_format=json"])
    if result.returncode != 0:
        raise SystemExit(f"bench-report: {program} failed: {result.stderr.strip()[-400:]}")
    return {b["name"]: b for b in json.loads(result.stdout)["benchmarks"]}


def peer(script, *args, env=None):
    """The peer's JSON line, or {"missing": reason}."""
    result = run([PYTHON, str(ROOT / "bench" / "peers" / script), *args], env=env)
    if result.returncode != 0 or not result.stdout.strip():
        last = (result.stderr.strip().splitlines() or ["exit code %d, no output" % result.returncode])[-1]
        return {"missing": last}
    return json.loads(result.stdout.strip().splitlines()[-1])


def mean_over_seeds(runs):
    """One peer's runs over seeds: the mean of each figure, std_<figure> beside it."""
    if any("missing" in r for r in runs):
        return next(r for r in runs if "missing" in r)
    out = dict(runs[0])
    for key in ("iterations_per_second", "plan_ms", "w2"):
        values = [r[key] for r in runs]
        mean = sum(values) / len(values)
        out[key] = mean
        out["std_" + key] = (sum((v - mean) ** 2 for v in values) / (len(values) - 1)) ** 0.5 if len(values) > 1 else None
    out["seeds"] = len(runs)
    return out


def machine_facts():
    cpu = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {}
    for package in PACKAGES:
        r = subprocess.run(["dpkg-query", "-W", "-f=${Version}", package], capture_output=True, text=True)
        versions[package] = r.stdout.strip() if r.returncode == 0 and r.stdout.strip() else "not installed"
    return {"cpu": cpu, "threads": os.cpu_count(), "kernel": platform.release(), "packages": versions,
            "environment": {v: os.environ.get(v, "(unset)") for v in BLAS_VARIABLES}}


def counter(entries, name, key):
    entry = entries.get(name)
    if entry is None:
        raise SystemExit(f"bench-report: no benchmark {name}")
    return float(entry[key])


def milliseconds(entries, name):
    """A benchmark's real time per iteration in ms, whatever unit it reports in."""
    value = counter(entries, name, "real_time")
    return value * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[entries[name]["time_unit"]]


def plus_minus(mean, std):
    return f"{mean:.3f}" if std is None or std == 0 else f"{mean:.3f} +/- {std:.3f}"


def ratio_text(ratio):
    return "-" if ratio is None else f"{ratio:.2f}x"


def figure(value, unit):
    if value is None:
        return "-"
    return f"{value:,.0f} {unit}" if value >= 100 else f"{value:.3g} {unit}"


def bar_chart(rows, path):
    """Horizontal bars of hpn / peer (log scale, 1x marked), one per row with a ratio."""
    rows = [r for r in rows if r["ratio"] is not None]
    if not rows:
        rows = [{"workload": "(no peer could run)", "ratio": 1.0}]
    width, left, bar_h, gap, top = 760, 330, 18, 8, 40
    height = top + len(rows) * (bar_h + gap) + 40
    lo, hi = math.log10(0.25), math.log10(max(64.0, max(r["ratio"] for r in rows) * 1.2))
    x_of = lambda v: left + (math.log10(v) - lo) / (hi - lo) * (width - left - 20)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" '
           f'font-size="12"><rect width="100%" height="100%" fill="white"/>',
           f'<text x="{width / 2}" y="20" text-anchor="middle" font-size="14">hpn over its peer, same machine and '
           f'sitting (log scale; right of 1x: hpn faster)</text>']
    for tick in (0.25, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500):
        if math.log10(tick) <= hi:
            x = x_of(tick)
            out.append(f'<line x1="{x:.1f}" y1="{top - 5}" x2="{x:.1f}" y2="{height - 30}" '
                       f'stroke="{"black" if tick == 1 else "#ddd"}"/>')
            out.append(f'<text x="{x:.1f}" y="{height - 15}" text-anchor="middle">{tick:g}x</text>')
    for i, r in enumerate(rows):
        y = top + i * (bar_h + gap)
        x0, x1 = x_of(1.0), x_of(r["ratio"])
        colour = "#2b8a3e" if r["ratio"] >= 1 else "#c92a2a"
        out.append(f'<text x="{left - 8}" y="{y + 13}" text-anchor="end">{r["workload"]}</text>')
        out.append(f'<rect x="{min(x0, x1):.1f}" y="{y}" width="{abs(x1 - x0):.1f}" height="{bar_h}" '
                   f'fill="{colour}"/>')
        out.append(f'<text x="{max(x0, x1) + 4:.1f}" y="{y + 13}">{r["ratio"]:.2f}x</text>')
    out.append("</svg>")
    write_atomically(path, "\n".join(out) + "\n")


def write_atomically(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile("w", dir=path.parent, delete=False, suffix=".tmp") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.chmod(f.name, 0o644)
    os.replace(f.name, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build-dir", default="build")
    ap.add_argument("--out", default=str(ROOT / "docs" / "benchmarks.md"))
    ap.add_argument("--threads", type=int, choices=[1, 2], default=2,
                    help="threads for hpn and the peers (the benchmarks are registered for 1 and 2)")
    ap.add_argument("--cfm-iterations", type=int, default=2000,
                    help="OT-CFM iterations for hpn and torchcfm (the tutorial trains 20000)")
    ap.add_argument("--cfm-seeds", default="0,1,2", help="seeds of the OT-CFM runs, hpn's and torchcfm's")
    args = ap.parse_args()
    build = Path(args.build_dir).resolve()
    out = Path(args.out).resolve()
    threads = str(args.threads)
    os.environ["HPN_NUM_THREADS"] = threads  # hpn's benchmarks, the tool and the report's record
    started = datetime.datetime.now(datetime.timezone.utc)

    training = benchmarks(build, "training_benchmark", ".")
    scoring = benchmarks(build, "reverse_scoring_benchmark", "BM_ReverseScoring/bits:../chunk:64|BM_GemmOfTheWorkload")
    transport = benchmarks(build, "optimal_transport_benchmark", "BM_ExactOtPlan/assignment")
    flows = benchmarks(build, "flow_benchmark", "BM_FlowSampling/adams")
    pixels = benchmarks(build, "pixel_model_benchmark", f"BM_Pixel(TrainStep|Inference)/threads:{threads}")
    world = benchmarks(build, "arm7_world_benchmark", "BM_GenerateDefaultCorpus")
    io = benchmarks(build, "dataset_io_benchmark", ".")
    mlp = benchmarks(build, "mlp_benchmark", "BM_(MlpForward|GemmSameShapes)<float>")
    toy_path = Path(tempfile.mkdtemp()) / "toy.json"
    seeds = [int(x) for x in args.cfm_seeds.split(",")]
    r = run([str(build / "src" / "cli" / "hpn"), "flow", "toy", "--method", "otcfm", "--iterations",
             str(args.cfm_iterations), "--seeds", args.cfm_seeds, "--threads", threads, "-q", "--out", str(toy_path)])
    if r.returncode != 0:
        raise SystemExit(f"bench-report: hpn flow toy failed: {r.stderr.strip()}")
    toy = json.loads(toy_path.read_text())

    peers = {
        "train": peer("train_dynamics_torch.py", "--threads", threads),
        "train_habit": peer("train_dynamics_torch.py", "--threads", threads, "--hidden", "64"),
        "score": peer("reverse_score_torch.py", "--threads", threads),
        "cfm": mean_over_seeds([peer("cfm_torchcfm.py", "--threads", threads, "--iterations",
                                     str(args.cfm_iterations), "--seed", str(seed)) for seed in seeds]),
        "ot": peer("ot_pot.py"),
        "ode": peer("ode_scipy.py"),
        "pixel": peer("pixel_model_torch.py", "--threads", threads),
    }

    def row(workload, hpn_value, unit, peer_key, peer_field, peer_name, faster_is_higher=True, note=""):
        p = peers[peer_key]
        peer_value = None if "missing" in p else p.get(peer_field)
        if peer_value is None:
            ratio = None
        else:
            ratio = hpn_value / peer_value if faster_is_higher else peer_value / hpn_value
        return {"workload": workload, "hpn": hpn_value, "unit": unit, "peer": peer_value,
                "peer_name": peer_name if "missing" not in p else f"{peer_name}: missing ({p['missing']})",
                "ratio": ratio, "note": note}

    t = threads
    f32 = f"BM_TrainResidualDynamics/hidden:256/bits:32/threads:{t}/iterations:3/real_time"
    f64 = f"BM_TrainResidualDynamics/hidden:256/bits:64/threads:{t}/iterations:3/real_time"
    habit = f"BM_TrainHabitSet/bits:32/threads:{t}/iterations:3/real_time"
    gemm = f"BM_TrainingGemms/hidden:256/bits:32/threads:{t}/real_time"
    f32_rate = counter(training, f32, "loop_samples_per_second")
    gemm_rate = counter(training, gemm, "samples_per_second")
    rows = [
        row("train f 14-256-256-7, float32", f32_rate, "samples/s", "train", "samples_per_second_float32",
            "train_dynamics_torch.py float32",
            note=f"Adam loop (validation included); whole fit {counter(training, f32, 'samples_per_second'):,.0f}/s; "
                 f"{100 * f32_rate / gemm_rate:.0f}% of the same-run GEMM-only rate ({gemm_rate:,.0f}/s)"),
        row("train f 14-256-256-7, float64", counter(training, f64, "loop_samples_per_second"), "samples/s", "train",
            "samples_per_second_float64", "train_dynamics_torch.py float64"),
        row("train K = 8 habits 14-64-64-7, float32", counter(training, habit, "samples_per_second"), "samples/s",
            "train_habit", "samples_per_second_float32", "train_dynamics_torch.py --hidden 64 float32",
            note="hpn: the 8 networks' whole fit (split, normalisers, validation, noise), concurrently; peer: one "
                 "such network's Adam loop, its rate training the 8 one after another"),
        row("reverse scoring, float32", counter(scoring, "BM_ReverseScoring/bits:32/chunk:64/real_time",
                                                "candidates_per_second"), "candidates/s", "score",
            "candidates_per_second_float32", "reverse_score_torch.py float32"),
        row("reverse scoring, float64", counter(scoring, "BM_ReverseScoring/bits:64/chunk:64/real_time",
                                                "candidates_per_second"), "candidates/s", "score",
            "candidates_per_second_float64", "reverse_score_torch.py float64"),
        row(f"OT-CFM toy training ({args.cfm_iterations} iterations)", toy["iterations_per_second"], "it/s", "cfm",
            "iterations_per_second", "torchcfm tutorial loop (cfm_torchcfm.py)",
            note=f"W2 at equal iterations, mean +/- std over seeds {args.cfm_seeds}: hpn "
                 f"{plus_minus(toy['w2'], toy.get('std', {}).get('w2'))}, torchcfm " +
                 (plus_minus(peers["cfm"]["w2"], peers["cfm"]["std_w2"]) if "w2" in peers["cfm"] else "-")),
    ]
    for n in (256, 512, 1024):
        ms = milliseconds(transport, f"BM_ExactOtPlan/assignment/n:{n}")
        rows.append(row(f"exact OT plan, n = {n}", ms, "ms", "ot", f"emd_ms_{n}", "POT ot.emd (ot_pot.py)",
                        faster_is_higher=False, note="hpn: its assignment solver; POT: network simplex"))
        rows.append(row(f"exact OT plan as an assignment, n = {n}", ms, "ms", "ot", f"linear_sum_assignment_ms_{n}",
                        "SciPy linear_sum_assignment (ot_pot.py)", faster_is_higher=False,
                        note="both assignment solvers"))
    rows.append(row("ODE sampling, 2000 particles", milliseconds(flows, "BM_FlowSampling/adams"), "ms",
                    "ode", "rk45_ms", "SciPy solve_ivp RK45 (ode_scipy.py)", faster_is_higher=False,
                    note=f"hpn: CVODE Adams, {counter(flows, 'BM_FlowSampling/adams', 'nfe'):.0f} evaluations; RK45 "
                         f"{peers['ode'].get('rk45_nfe', '-')}; both rtol = atol = 1e-5, fields of the same shape "
                         "with their own random weights"))
    for name, key in (("TrainStep", "train"), ("Inference", "inference")):
        rows.append(row(f"pixel model {key}, 64 x 64, batch 64",
                        counter(pixels, f"BM_Pixel{name}/threads:{t}/min_time:2.000", "images_per_second"),
                        "images/s", "pixel", f"{key}_images_per_second", "pixel_model_torch.py"))

    # Workloads without a peer: hpn's figure alone.
    alone = [
        ("arm7 default corpus (30,720 transitions)", f"{milliseconds(world, 'BM_GenerateDefaultCorpus'):.0f} ms"),
        ("HDF5 read / write", f"{counter(io, 'BM_ReadDataset/hdf5', 'bytes_per_second') / 1e6:.0f} / "
                              f"{counter(io, 'BM_WriteDataset/hdf5', 'bytes_per_second') / 1e6:.0f} MB/s"),
        ("CSV read / write", f"{counter(io, 'BM_ReadDataset/csv', 'bytes_per_second') / 1e6:.0f} / "
                             f"{counter(io, 'BM_WriteDataset/csv', 'bytes_per_second') / 1e6:.0f} MB/s"),
    ]
    for shape, name in ((0, "f"), (1, "g")):
        forward = counter(mlp, f"BM_MlpForward<float>/shape_f0_g1:{shape}", "GFLOPs")
        gemm = counter(mlp, f"BM_GemmSameShapes<float>/shape_f0_g1:{shape}", "GFLOPs")
        alone.append((f"batched forward of {name}, float32, one thread",
                      f"{forward:.0f} GFLOP/s, {100 * forward / gemm:.0f}% of the same-shape GEMM ({gemm:.0f})"))

    facts = machine_facts()
    seconds = (datetime.datetime.now(datetime.timezone.utc) - started).total_seconds()
    lines = [
        "# hpn benchmarks beside their peers",
        "",
        f"Measured {started:%Y-%m-%d %H:%M} UTC by `make bench-report` ({seconds:.0f} s), hpn and every peer on "
        f"{t} threads, in one sitting on one machine. Ratios are hpn over the peer (> 1: hpn faster); machines are "
        "shared and noisy, so compare ratios of one report, never figures of two. Regenerate with "
        "`make bench-report`.",
        "",
        "![hpn over its peers](figures/benchmarks.svg)",
        "",
        "| workload | hpn | peer | peer program | ratio | note |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        lines.append(f"| {r['workload']} | {figure(r['hpn'], r['unit'])} | {figure(r['peer'], r['unit'])} | "
                     f"{r['peer_name']} | {ratio_text(r['ratio'])} | {r['note']} |")
    lines += ["", "Without a peer:", "", "| workload | hpn |", "| --- | --- |"]
    lines += [f"| {w} | {v} |" for w, v in alone]
    lines += ["", "## The machine", "", f"- CPU: {facts['cpu']}, {facts['threads']} hardware threads; Linux "
              f"{facts['kernel']}",
              "- Packages: " + ", ".join(f"{k} {v}" for k, v in facts["packages"].items()),
              "- Environment: " + ", ".join(f"{k}={v}" for k, v in facts["environment"].items()),
              "", "## The peers", "",
              "hpn's own programs in `bench/peers/` (Python, for Debian's `/usr/bin/python3`), each the same "
              "workload as the hpn benchmark beside it: `train_dynamics_torch.py` (training_benchmark), "
              "`reverse_score_torch.py` (reverse_scoring_benchmark), `cfm_torchcfm.py` (`hpn flow toy`; the real "
              "torchcfm from `TORCHCFM_SRC`), `ot_pot.py` (optimal_transport_benchmark), `ode_scipy.py` "
              "(flow_benchmark's sampling), `pixel_model_torch.py` (pixel_model_benchmark). Their raw output:",
              "", "```json", json.dumps(peers, indent=1), "```", ""]
    write_atomically(out, "\n".join(lines))
    bar_chart(rows, out.parent / "figures" / "benchmarks.svg")
    log(f"wrote {out} and {out.parent / 'figures' / 'benchmarks.svg'}")


if __name__ == "__main__":
    main()
