#!/usr/bin/env bash
# Runs one coverage-guided fuzz target (diaco::fuzz) under AFL++ for SECONDS seconds.
# Usage: ./scripts/fuzz.sh TARGET SECONDS      (./scripts/fuzz.sh list: the targets)
# Needs cargo-afl (`cargo install cargo-afl`, then `cargo afl config --build` once). The
# instrumented build lives in fuzz/target; findings in fuzz/out/TARGET/default/crashes and hangs.
# Replay one with: fuzz/target/release/diaco-fuzz TARGET < FILE
set -euo pipefail
cd "$(dirname "$0")/.."

targets="map_json map_literature map_movingai map_ros_yaml map_pgm map_png scen run path gait_json gait_csv robot sim_log"
if [ "${1:-}" = list ]; then
  echo "$targets"
  exit 0
fi
if [ $# -ne 2 ] || ! [[ "$2" =~ ^[0-9]+$ ]] || ! [[ " $targets " == *" $1 "* ]]; then
  echo "usage: $0 TARGET SECONDS   (TARGET one of: $targets)" >&2
  exit 2
fi
target=$1
seconds=$2
if ! cargo afl --version >/dev/null 2>&1; then
  echo "error: cargo-afl is missing: cargo install cargo-afl && cargo afl config --build" >&2
  exit 1
fi

(cd fuzz && cargo afl build --release --quiet)

# The seed corpus: the target's files under tests/data, maps and assets (what
# tests/fuzz_smoke.rs feeds it), each below 64 KiB.
seeds="fuzz/seeds/$target"
rm -rf "$seeds"
mkdir -p "$seeds"
case $target in
  map_json) ends=".json" ;;
  map_literature) ends=".json" ;;
  map_movingai) ends=".map" ;;
  map_ros_yaml) ends=".yaml" ;;
  map_pgm) ends=".pgm" ;;
  map_png) ends=".png" ;;
  scen) ends=".scen" ;;
  run) ends="run.json" ;;
  path) ends="path.json" ;;
  gait_json) ends="gait.json" ;;
  gait_csv) ends="gait.csv" ;;
  robot) ends="robot.json" ;;
  sim_log) ends="sim.csv" ;;
esac
n=0
while IFS= read -r -d '' file; do
  n=$((n + 1))
  cp "$file" "$seeds/$n-$(basename "$file")"
done < <(find tests/data maps assets -type f -name "*$ends" -size -64k -print0 | sort -z)

out="fuzz/out/$target"
mkdir -p "$out"
# Resume a campaign when its output is there; AFL_SKIP_CPUFREQ and the core-pattern override
# let it run on machines (containers, CI) where those cannot be set.
export AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_UI=1
resume="-i $seeds"
[ -d "$out/default/queue" ] && resume="-i -"
# shellcheck disable=SC2086
cargo afl fuzz $resume -o "$out" -V "$seconds" -t 20000 -m none -- fuzz/target/release/diaco-fuzz "$target" || true
stats="$out/default/fuzzer_stats"
if [ -f "$stats" ]; then
  grep -E '^(execs_done|execs_per_sec|corpus_count|saved_crashes|saved_hangs) ' "$stats"
  crashes=$(awk '/^saved_crashes/ {print $3}' "$stats")
  hangs=$(awk '/^saved_hangs/ {print $3}' "$stats")
  [ "$crashes" = 0 ] && [ "$hangs" = 0 ]
fi
