#!/usr/bin/env python3
"""Compares two trees of hpn reports (report.json files) field by field.

    scripts/compare_reports.py OLD_DIR NEW_DIR [--ignore KEY ...] [--details]

Pairs the report.json files by their path under each folder and, for every leaf, says
whether it is identical, moved (numbers: by how much, and by how many of the report's own
seed std at the same key, std.<key>), changed (other values), or present on one side
only. Timing and version fields are ignored (--ignore adds more). Ends with one summary
line per report and a total; exit code 0 whatever the differences (it reports, it does
not judge).
"""
import argparse
import json
import math
import os
import sys

VOLATILE = {"seconds", "elapsed_seconds", "wall_seconds", "hpn_version", "timing", "time", "threads",
            "candidates_per_second", "transitions_per_second", "throughput"}


def leaves(node, prefix=""):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from leaves(value, f"{prefix}.{key}" if prefix else key)
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from leaves(value, f"{prefix}[{i}]")
    else:
        yield prefix, node


def volatile(path, ignore):
    parts = path.replace("[", ".").split(".")
    return any(p in ignore or p.endswith("_per_second") or p.endswith("_seconds") for p in parts)


def compare(old, new, ignore, details):
    a = {p: v for p, v in leaves(old) if not volatile(p, ignore)}
    b = {p: v for p, v in leaves(new) if not volatile(p, ignore)}
    same = moved = changed = 0
    worst = (0.0, None)  # (|delta| / std, key) over keys that have a std
    lines = []
    for path in sorted(set(a) & set(b)):
        x, y = a[path], b[path]
        if x == y:
            same += 1
            continue
        numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (x, y))
        if numbers:
            moved += 1
            std = b.get("std." + path)
            ratio = abs(y - x) / std if isinstance(std, (int, float)) and std and std > 0 else None
            if ratio is not None and ratio > worst[0]:
                worst = (ratio, path)
            rel = abs(y - x) / max(abs(x), 1e-300) if x else math.inf
            lines.append(f"  moved   {path}: {x!r} -> {y!r} (rel {rel:.3g}" +
                         (f", {ratio:.2f} std)" if ratio is not None else ")"))
        else:
            changed += 1
            lines.append(f"  changed {path}: {json.dumps(x)[:80]} -> {json.dumps(y)[:80]}")
    only_old = sorted(set(a) - set(b))
    only_new = sorted(set(b) - set(a))
    for p in only_old:
        lines.append(f"  removed {p}")
    for p in only_new:
        lines.append(f"  added   {p}")
    return same, moved, changed, only_old, only_new, worst, lines


def reports(root):
    found = {}
    for folder, _, files in os.walk(root):
        for name in files:
            if name == "report.json":
                path = os.path.join(folder, name)
                found[os.path.relpath(path, root)] = path
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--ignore", nargs="*", default=[])
    parser.add_argument("--details", action="store_true", help="print every moved, changed, added or removed leaf")
    args = parser.parse_args()
    ignore = VOLATILE | set(args.ignore)
    old, new = reports(args.old), reports(args.new)
    totals = [0, 0, 0, 0, 0]
    print(f"{'report':48s} {'same':>7s} {'moved':>6s} {'changed':>7s} {'-keys':>6s} {'+keys':>6s}  largest move in std")
    for rel in sorted(set(old) | set(new)):
        if rel not in old or rel not in new:
            print(f"{rel:48s} only in {'old' if rel in old else 'new'}")
            continue
        with open(old[rel]) as f:
            x = json.load(f)
        with open(new[rel]) as f:
            y = json.load(f)
        same, moved, changed, only_old, only_new, worst, lines = compare(x, y, ignore, args.details)
        for i, v in enumerate((same, moved, changed, len(only_old), len(only_new))):
            totals[i] += v
        tail = f"{worst[0]:.2f} ({worst[1]})" if worst[1] else "-"
        print(f"{rel:48s} {same:7d} {moved:6d} {changed:7d} {len(only_old):6d} {len(only_new):6d}  {tail}")
        if args.details:
            for line in lines:
                print(line)
    print(f"{'total':48s} {totals[0]:7d} {totals[1]:6d} {totals[2]:7d} {totals[3]:6d} {totals[4]:6d}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
