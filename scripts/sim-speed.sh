#!/usr/bin/env bash
# The simulation's speed and accuracy: the defaults (one substep of 8 solver iterations,
# contact recycling off) against the settings before them (8 substeps of one iteration,
# recycling on), run back to back in this one script so both see the same machine load.
#
# Usage: ./scripts/sim-speed.sh [--avoidance | --only-avoidance]
#   Build first (`cargo build --release`); DIACO=PATH runs another binary, ROUNDS=N sets the
#   speed rounds (default 3). --avoidance also walks the whole avoidance preset (1560 s)
#   with the defaults between two steering runs with the old settings, which takes a minute
#   or two; --only-avoidance does only that. All of it takes about 15 minutes on two busy
#   cores, most of it the old settings' ensembles.
#
# Prints, per run: the machine's 1-minute load average when it started, the yaw achieved in
# percent of the 90° commanded, the real-time factor of the physics loop (simulated over wall
# seconds, from --json) and over the process's CPU seconds, the status and the largest tilt.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${DIACO:-target/release/diaco}
rounds=${ROUNDS:-3}
avoidance=false
steering=true
case "${1:-}" in
  --avoidance) avoidance=true ;;
  --only-avoidance) avoidance=true steering=false ;;
  "") ;;
  *)
    echo "error: unknown option $1 (expected --avoidance or --only-avoidance)" >&2
    exit 2
    ;;
esac
if [ ! -x "$bin" ]; then
  echo "error: $bin is not built; run cargo build --release (or set DIACO)" >&2
  exit 2
fi
old=(--set substeps=8 --set solver_iterations=1 --set contact_recycling=on)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Robot files that differ from assets/robot.json in one mass each.
jq '.body.mass_kg = 15' assets/robot.json >"$tmp/body-15kg.json"
jq '.body.mass_kg = 25' assets/robot.json >"$tmp/body-25kg.json"
jq '.hip_link.mass_kg = 1.0' assets/robot.json >"$tmp/hip-1kg.json"

# One `diaco simulate --json` run with the arguments given; prints a tab-separated row:
# load, yaw %, real-time factor (wall), real-time factor (CPU), status, max tilt, contacts,
# goal reached, max and mean path deviation.
run() {
  local load
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%U %S" -o "$tmp/time" "$bin" simulate --json "$@" >"$tmp/out.json" 2>/dev/null
  local cpu
  cpu=$(awk '{ print $1 + $2 }' "$tmp/time")
  jq -r --arg load "$load" --arg cpu "$cpu" '[
      ($load | tonumber),
      ((.yaw_ratio_percent // 0) * 10 | round / 10),
      (.real_time_factor * 10 | round / 10),
      (.sim_time_s / ($cpu | tonumber) * 10 | round / 10),
      .status,
      (.max_tilt_deg * 10 | round / 10),
      .obstacle_contacts,
      .reached_goal,
      (.max_path_deviation_m * 1000 | round / 1000),
      (.mean_path_deviation_m * 1000 | round / 1000)
    ] | @tsv' "$tmp/out.json"
}

# The mean ± standard deviation, range and count of the numbers on stdin.
stats() {
  awk '{ n++; s += $1; q += $1 * $1; if (n == 1 || $1 < lo) lo = $1; if (n == 1 || $1 > hi) hi = $1 }
    END { m = s / n; v = q / n - m * m; if (v < 0) v = 0;
      printf "%.1f ± %.1f (range %.1f–%.1f, n = %d)", m, sqrt(v), lo, hi, n }'
}

# The median of the numbers on stdin.
median() {
  sort -g | awk '{ a[n++] = $1 } END { print (n % 2) ? a[int(n / 2)] : (a[n / 2 - 1] + a[n / 2]) / 2 }'
}

echo "# diaco simulate speed and accuracy, $(date -u +%FT%TZ), $(nproc) cores, binary $bin"
if $steering; then
  echo
  echo "## Speed: steering preset, defaults and old settings alternating ($rounds rounds)"
  echo "settings	load	yaw_%	rtf_wall	rtf_cpu	status	max_tilt_deg"
  : >"$tmp/new" && : >"$tmp/old"
  for _ in $(seq "$rounds"); do
    row=$(run --preset steering)
    echo "defaults	$(cut -f1-6 <<<"$row")"
    cut -f3,4 <<<"$row" >>"$tmp/new"
    row=$(run --preset steering "${old[@]}")
    echo "old	$(cut -f1-6 <<<"$row")"
    cut -f3,4 <<<"$row" >>"$tmp/old"
  done
  for column in 1 2; do
    name=$([ $column = 1 ] && echo wall || echo CPU)
    new_median=$(cut -f$column "$tmp/new" | median)
    old_median=$(cut -f$column "$tmp/old" | median)
    awk -v n="$new_median" -v o="$old_median" -v name="$name" \
      'BEGIN { printf "median real-time factor (%s): defaults %.1f, old %.1f, ratio %.2f×\n", name, n, o, n / o }'
  done

  echo
  echo "## Speed with foot springs: defaults (4 substeps of 2) and old settings alternating"
  echo "settings	load	yaw_%	rtf_wall	rtf_cpu	status	max_tilt_deg"
  : >"$tmp/new" && : >"$tmp/old"
  for _ in $(seq "$rounds"); do
    row=$(run --preset steering --set foot_spring=on)
    echo "defaults	$(cut -f1-6 <<<"$row")"
    cut -f3 <<<"$row" >>"$tmp/new"
    row=$(run --preset steering --set foot_spring=on "${old[@]}")
    echo "old	$(cut -f1-6 <<<"$row")"
    cut -f3 <<<"$row" >>"$tmp/old"
  done
  awk -v n="$(median <"$tmp/new")" -v o="$(median <"$tmp/old")" \
    'BEGIN { printf "median real-time factor (wall): defaults %.1f, old %.1f, ratio %.2f×\n", n, o, n / o }'

  # The steering preset's yaw over kp 2990/3000/3010 × friction 0.89/0.90/0.91.
  ensemble() {
    local label=$1
    shift
    : >"$tmp/yaw"
    local falls=0 tilt=0
    for kp in 2990 3000 3010; do
      for friction in 0.89 0.90 0.91; do
        row=$(run --preset steering --set kp=$kp --set friction=$friction "$@")
        cut -f2 <<<"$row" >>"$tmp/yaw"
        [ "$(cut -f5 <<<"$row")" = completed ] || falls=$((falls + 1))
        tilt=$(awk -v a="$tilt" -v b="$(cut -f6 <<<"$row")" 'BEGIN { print (b > a) ? b : a }')
      done
    done
    echo "$label	$(stats <"$tmp/yaw")	$falls	$tilt"
  }

  echo
  echo "## Yaw ensemble: steering preset, kp 2990/3000/3010 × friction 0.89/0.90/0.91"
  echo "variant	yaw_% mean ± sd (range)	not_completed	max_tilt_deg"
  ensemble "defaults"
  ensemble "defaults, foot springs on (4 substeps of 2)" --set foot_spring=on
  ensemble "foot springs on, 1 substep of 8" --set foot_spring=on --set substeps=1 --set solver_iterations=8
  ensemble "defaults, box feet" --set foot_shape=box
  ensemble "defaults, robot body 15 kg" --robot "$tmp/body-15kg.json"
  ensemble "defaults, robot body 25 kg" --robot "$tmp/body-25kg.json"
  ensemble "defaults, hip links 1 kg" --robot "$tmp/hip-1kg.json"
  ensemble "1 substep of 8, contact recycling on" --set contact_recycling=on
  ensemble "old settings" "${old[@]}"
  ensemble "old settings, contact recycling off" "${old[@]}" --set contact_recycling=off
  ensemble "old settings, foot springs on" "${old[@]}" --set foot_spring=on
  ensemble "old settings, box feet" "${old[@]}" --set foot_shape=box
  ensemble "old settings, robot body 15 kg" "${old[@]}" --robot "$tmp/body-15kg.json"
  ensemble "old settings, robot body 25 kg" "${old[@]}" --robot "$tmp/body-25kg.json"
  ensemble "old settings, hip links 1 kg" "${old[@]}" --robot "$tmp/hip-1kg.json"

fi

if $avoidance; then
  echo
  echo "## The whole avoidance walk (1560 s) with the defaults, between two old steering runs"
  echo "run	load	rtf_wall	rtf_cpu	status	max_tilt_deg	contacts	goal	max_dev_m	mean_dev_m"
  : >"$tmp/old"
  row=$(run --preset steering "${old[@]}")
  echo "old steering	$(cut -f1,3- <<<"$row")"
  cut -f3,4 <<<"$row" >>"$tmp/old"
  walk=$(run --preset avoidance)
  echo "avoidance	$(cut -f1,3- <<<"$walk")"
  row=$(run --preset steering "${old[@]}")
  echo "old steering	$(cut -f1,3- <<<"$row")"
  cut -f3,4 <<<"$row" >>"$tmp/old"
  awk -v w="$(cut -f3 <<<"$walk")" -v c="$(cut -f4 <<<"$walk")" \
    -v ow="$(cut -f1 "$tmp/old" | median)" -v oc="$(cut -f2 "$tmp/old" | median)" \
    'BEGIN { printf "avoidance over the old steering real-time factor: %.2f× (wall), %.2f× (CPU)\n", w / ow, c / oc }'
fi
