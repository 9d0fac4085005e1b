#!/usr/bin/env bash
# The steering figure of one robot: the steering preset's yaw in percent of its 90° over the
# ensemble of nine runs, kp 2990/3000/3010 × friction 0.89/0.90/0.91 (docs/simulation.md).
#
# Usage: ./scripts/steering-ensemble.sh [ROBOT] [diaco simulate options]...
#   ROBOT: go1, a1, anymal_c, a robot file or URDF (default: our own robot). The options
#   after it go to every run, e.g. `--set step_height_m=0.03`. Build first
#   (`cargo build --release`); DIACO=PATH runs another binary. Nine runs take about 5 s.
#
# Prints one row per run (kp, friction, yaw %, status, max tilt, the four cycles' yaw) and
# the ensemble's mean ± standard deviation, range, runs not completed and largest tilt.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${DIACO:-target/release/diaco}
if [ ! -x "$bin" ]; then
  echo "error: $bin is not built; run cargo build --release (or set DIACO)" >&2
  exit 2
fi
robot=()
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then
  robot=(--robot "$1")
  shift
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "kp	friction	yaw_%	status	max_tilt_deg	cycles_deg"
for kp in 2990 3000 3010; do
  for friction in 0.89 0.90 0.91; do
    "$bin" simulate --preset steering --json "${robot[@]}" --set kp=$kp --set friction=$friction "$@" \
      >"$tmp/out.json" 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
    jq -r --arg kp $kp --arg f $friction '[$kp, $f,
        (.yaw_ratio_percent * 10 | round / 10), .status, (.max_tilt_deg * 10 | round / 10),
        (.per_cycle_yaw_deg | map(. * 10 | round / 10) | join(" "))] | @tsv' "$tmp/out.json" |
      tee -a "$tmp/rows"
  done
done
awk -F'\t' '{ n++; s += $3; q += $3 * $3; if (n == 1 || $3 < lo) lo = $3; if (n == 1 || $3 > hi) hi = $3;
    if ($4 != "completed") bad++; if ($5 > tilt) tilt = $5 }
  END { m = s / n; v = q / n - m * m; if (v < 0) v = 0;
    printf "ensemble: %.1f ± %.1f %% (range %.1f–%.1f, n = %d), %d not completed, max tilt %.1f°\n",
      m, sqrt(v), lo, hi, n, bad, tilt }' "$tmp/rows"
