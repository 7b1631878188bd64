#!/usr/bin/env bash
# How arm7's difficulty knobs move the readouts the presets are chosen by: runs `hpn demo`
# once per (value, seed) and prints a CSV of the value, the seed, operator identification
# (top1 per test episode, chance 1/K) and f's one-step shuffle ratio.
#
#   scripts/sweep_world_difficulty.sh HPN KNOB "V1 V2 ..." "SEEDS" [extra demo flags]
#   scripts/sweep_world_difficulty.sh build/tool/hpn habit-spread "0.1 0.3 1" "0 1 2" --action-noise-scale 2
#
# The subtle preset's spread is the value whose mean top1 over seeds 0-2 is nearest 0.25
# (the middle of the 0.15-0.35 band); droid-like's process noise the one whose shuffle
# ratio is nearest 12x (docs/method.md §6).
set -euo pipefail
hpn=$1 knob=$2 values=$3 seeds=$4
shift 4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "$knob,seed,operator_id_top1,shuffle_ratio"
for v in $values; do
  for s in $seeds; do
    "$hpn" demo --quiet --seed "$s" --trials 200 --out-dir "$work/run" "--$knob" "$v" "$@" >/dev/null
    python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print(sys.argv[2], sys.argv[3], r["operator_id_top1"], r["ratios"]["shuffle"], sep=",")' \
      "$work/run/report.json" "$v" "$s"
  done
done
