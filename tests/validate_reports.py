#!/usr/bin/python3
"""Validates hpn reports against their JSON Schemas in docs/schemas/.

  validate_reports.py SCHEMA_DIR REPORT.json...   validate the given reports
  validate_reports.py SCHEMA_DIR --run HPN_TOOL   run the tool on a tiny world, writing
                                                  every report kind it has, and validate them

A report's kind comes from its "hpn_format" (hpn.report.<kind>); its schema is
SCHEMA_DIR/<kind>.schema.json. Besides the schema, the seeded reports' counts must agree
(num_seeds == len(seeds) == len(per_seed)). Uses Debian's python3-jsonschema.
"""
import json
import pathlib
import subprocess
import sys
import tempfile

import jsonschema


def load_schemas(schema_dir):
    schemas = {}
    for path in sorted(schema_dir.glob("*.schema.json")):
        schema = json.loads(path.read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        schemas[path.name] = schema
    return schemas


def validator_for(kind, schema_dir, schemas):
    name = f"{kind}.schema.json"
    if name not in schemas:
        raise SystemExit(f"no schema {schema_dir / name} for report kind '{kind}'")
    store = {(schema_dir / n).resolve().as_uri(): s for n, s in schemas.items()}
    base = (schema_dir / name).resolve().as_uri()
    resolver = jsonschema.RefResolver(base_uri=base, referrer=schemas[name], store=store)
    return jsonschema.Draft202012Validator(schemas[name], resolver=resolver)


def problems_of(path, schema_dir, schemas):
    report = json.loads(pathlib.Path(path).read_text())
    fmt = report.get("hpn_format", "")
    if not isinstance(fmt, str) or not fmt.startswith("hpn.report."):
        return [f"hpn_format is {fmt!r}, not hpn.report.<kind>"]
    validator = validator_for(fmt[len("hpn.report."):], schema_dir, schemas)
    problems = [f"{'/'.join(map(str, e.absolute_path)) or '(top)'}: {e.message}"
                for e in sorted(validator.iter_errors(report), key=lambda e: list(map(str, e.absolute_path)))]
    if "num_seeds" in report:
        if report["num_seeds"] != len(report.get("seeds", [])):
            problems.append(f"num_seeds is {report['num_seeds']} but seeds has {len(report.get('seeds', []))}")
        if "per_seed" in report and len(report["per_seed"]) != report["num_seeds"]:
            problems.append(f"num_seeds is {report['num_seeds']} but per_seed has {len(report['per_seed'])}")
    return problems


def run_tool(tool, out):
    """Every report kind the tool writes, on a world small enough to take seconds."""
    def hpn(*args):
        subprocess.run([tool, *args, "-q"] if args[0] != "info" else [tool, *args], check=True,
                       stdout=subprocess.DEVNULL if args[0] != "info" else (out / "info.json").open("w"))

    d, f, g, p = (str(out / n) for n in ("d.h5", "f.json", "g.json", "p.json"))
    hpn("generate", "--seed", "1", "--operators", "3", "--tasks", "2", "--episodes", "2", "--steps", "30", "--out", d)
    hpn("train", "dynamics", "--data", d, "--hidden", "8", "--epochs", "3", "--out", f)
    hpn("train", "habit", "--data", d, "--hidden", "8", "--epochs", "3", "--out", g)
    hpn("train", "habit", "--pooled", "--data", d, "--hidden", "8", "--epochs", "3", "--out", p)
    r = lambda name: str(out / f"{name}.json")
    hpn("score", "--data", d, "--dynamics", f, "--habits", g, "--pooled-habits", p, "--candidates", "8",
        "--trials", "6", "--seeds", "0,1", "--out", r("score"))
    # Mixture habits and a state prior: a score report that names them.
    gm, sp = str(out / "gm.json"), str(out / "sp.json")
    hpn("train", "habit", "--density", "mixture", "--components", "2", "--data", d, "--hidden", "8", "--epochs", "3",
        "--out", gm)
    hpn("train", "state-prior", "--data", d, "--components", "2", "--out", sp)
    hpn("score", "--data", d, "--dynamics", f, "--habits", gm, "--pooled-habits", p, "--state-prior", sp,
        "--candidates", "8", "--trials", "6", "--seeds", "0,1", "--out", r("score_mixture"))
    hpn("intervene", "--data", d, "--dynamics", f, "--seeds", "0,1", "--spread", "--out", r("intervene"))
    hpn("multistep", "--data", d, "--dynamics", f, "--horizons", "1,2", "--windows", "5", "--out", r("multistep"))
    hpn("louo", "--data", d, "--hidden", "8", "--epochs", "2", "--seeds", "0,1", "--out", r("louo"))
    hpn("cross-task", "--data", d, "--f-hidden", "8", "--f-epochs", "2", "--habit-hidden", "8", "--habit-epochs", "2",
        "--trials", "6", "--candidates", "8", "--seeds", "0,1", "--out", r("cross_task"))
    hpn("fingerprint", "--data", d, "--habits", p, "--out", r("fingerprint"))
    hpn("adapt", "--data", d, "--dynamics", f, "--regime", "freeze", "--shots", "5", "--operator", "1", "--epochs", "2",
        "--out", r("adapt"))
    hpn("past", "--data", d, "--dynamics", f, "--habits", g, "--map", "--trials", "3", "--out", r("past"))
    hpn("assign", "--data", d, "--habits", g, "--out", r("assign"))
    hpn("flow", "physics", "--data", d, "--iterations", "20", "--hidden", "8", "--out", r("flow_physics"))
    hpn("flow", "adapt", "--data", d, "--iterations", "20", "--hidden", "8", "--shots", "5,10", "--heldout", "10",
        "--interface-iterations", "5", "--scratch-iterations", "5", "--out", r("flow_adapt"))
    hpn("flow", "toy", "--iterations", "20", "--samples", "50", "--out", r("flow_toy"))
    hpn("info", d, "--json")
    # The stack world: its dataset summary, an adapted interface and a closed-loop rollout.
    s, sf, si = (str(out / n) for n in ("s.h5", "sf.json", "si.json"))
    hpn("generate", "--world", "stack", "--seed", "1", "--operators", "2", "--tasks", "1", "--episodes", "2",
        "--steps", "40", "--out", s)
    subprocess.run([tool, "info", s, "--json"], check=True, stdout=(out / "info_stack.json").open("w"))
    hpn("train", "dynamics", "--data", s, "--hidden", "8", "--epochs", "2", "--out", sf)
    hpn("adapt", "--data", s, "--dynamics", sf, "--regime", "freeze", "--shots", "20", "--operator", "1", "--epochs",
        "2", "--save-interface", si, "--out", r("adapt_stack"))
    hpn("rollout", "--interface", si, "--episodes", "2", "--seeds", "0,1", "--out", r("rollout"))
    # A rendered dataset, a pixel model file and its evaluation.
    px, pm = str(out / "px.h5"), str(out / "pm.json")
    hpn("generate", "--seed", "1", "--operators", "2", "--tasks", "1", "--episodes", "2", "--steps", "20",
        "--render", "cam0", "--image-size", "16", "--out", px)
    hpn("pixel", "train", "--data", px, "--channels", "4,4,4", "--latent", "4", "--epochs", "2", "--out", pm)
    hpn("pixel", "eval", "--model", pm, "--data", px, "--appearance", "--out", r("pixel_eval"))
    hpn("demo", "--quick", "--epochs", "3", "--trials", "6", "--candidates", "8", "--out-dir", str(out / "demo"))
    (out / "demo.json").write_text((out / "demo" / "report.json").read_text())
    return sorted(out.glob("*.json"))


def main(argv):
    if len(argv) < 3:
        raise SystemExit(__doc__)
    schema_dir = pathlib.Path(argv[1])
    schemas = load_schemas(schema_dir)
    with tempfile.TemporaryDirectory() as tmp:
        if argv[2] == "--run":
            reports = [p for p in run_tool(argv[3], pathlib.Path(tmp)) if p.name not in ("f.json", "g.json", "p.json", "gm.json", "sp.json", "sf.json", "si.json", "pm.json")]
            kinds = {json.loads(p.read_text())["hpn_format"] for p in reports}
            print(f"the tool wrote {len(reports)} reports of {len(kinds)} kinds")
        else:
            reports = argv[2:]
        failed = 0
        for path in reports:
            problems = problems_of(path, schema_dir, schemas)
            for problem in problems:
                print(f"{path}: {problem}")
            failed += bool(problems)
    if failed:
        raise SystemExit(f"{failed} of {len(reports)} reports do not match their schema")
    print(f"{len(reports)} reports match their schemas")


if __name__ == "__main__":
    main(sys.argv)
