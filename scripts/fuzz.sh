#!/usr/bin/env bash
# Runs the coverage-guided fuzz targets of diaco::fuzz under AFL++.
# Usage: ./scripts/fuzz.sh TARGET SECONDS       one target for SECONDS seconds
#        ./scripts/fuzz.sh all SECONDS [JOBS]   every target for SECONDS each, JOBS at a time
#                                               (default: one per core), then a table of them
#        ./scripts/fuzz.sh list                 the targets and their seed file endings
# Needs cargo-afl (`cargo install cargo-afl`, then `cargo afl config --build` once). The
# instrumented build lives in fuzz/target; findings in fuzz/out/TARGET/default/crashes and hangs.
# DIACO_FUZZ_GUI=1 builds the harness with the app's readers too (the `lesson` target).
# Replay one with: fuzz/target/release/diaco-fuzz TARGET < FILE
set -euo pipefail
cd "$(dirname "$0")/.."

usage="usage: $0 TARGET SECONDS | all SECONDS [JOBS] | list"
if ! cargo afl --version >/dev/null 2>&1; then
  echo "error: cargo-afl is missing: cargo install cargo-afl && cargo afl config --build" >&2
  exit 1
fi
features=()
[ -n "${DIACO_FUZZ_GUI:-}" ] && features=(--features gui)
(cd fuzz && cargo afl build --release --quiet "${features[@]}")
harness=fuzz/target/release/diaco-fuzz
# The targets and their seed endings come from the harness, which reads diaco::fuzz::TARGETS.
listing=$("$harness" list)
targets=$(cut -d' ' -f1 <<<"$listing" | tr '\n' ' ')

if [ "${1:-}" = list ]; then
  echo "$listing"
  exit 0
fi
if [ $# -lt 2 ] || ! [[ "$2" =~ ^[0-9]+$ ]]; then
  echo "$usage" >&2
  exit 2
fi
seconds=$2

# One campaign: the seeds, AFL for $seconds, its figures in fuzz/out/TARGET/summary.
campaign() {
  local target=$1
  # The seed corpus: the target's files under tests/data, maps and assets (what
  # tests/fuzz_smoke.rs feeds it), each below 64 KiB.
  local seeds="fuzz/seeds/$target" out="fuzz/out/$target" n=0 end
  rm -rf "$seeds"
  mkdir -p "$seeds" "$out"
  for end in $(grep "^$target " <<<"$listing" | cut -d' ' -f2-); do
    while IFS= read -r -d '' file; do
      n=$((n + 1))
      cp "$file" "$seeds/$n-$(basename "$file")"
    done < <(find tests/data maps assets -type f -name "*$end" -size -64k -print0 | sort -z)
  done
  # Resume a campaign when its output is there; AFL_SKIP_CPUFREQ and the core-pattern override
  # let it run on machines (containers, CI) where those cannot be set.
  local resume="-i $seeds"
  [ -d "$out/default/queue" ] && resume="-i -"
  # shellcheck disable=SC2086
  cargo afl fuzz $resume -o "$out" -V "$seconds" -t 20000 -m none -- "$harness" "$target" \
    >"$out/afl.log" 2>&1 || true
  local stats="$out/default/fuzzer_stats"
  [ -f "$stats" ] || { echo "$target: AFL wrote no statistics, see $out/afl.log" >"$out/summary"; return; }
  awk -v target="$target" '
    { value[$1] = $3 }
    END { printf "%s %s %d %.0f %s %s %s\n", target, value["run_time"],
          value["execs_done"], value["execs_per_sec"], value["corpus_count"],
          value["stability"], value["saved_crashes"] "/" value["saved_hangs"] }' \
    "$stats" >"$out/summary"
}

export AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_UI=1
if [ "$1" = all ]; then
  jobs=${3:-$(nproc)}
  # More campaigns than cores share them instead of each asking AFL for a core of its own.
  [ "$jobs" -gt "$(nproc)" ] && export AFL_NO_AFFINITY=1
  chosen=($targets)
else
  [[ " $targets " == *" $1 "* ]] || { echo "$usage (TARGET one of: $targets)" >&2; exit 2; }
  jobs=1
  chosen=("$1")
fi
for target in "${chosen[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  echo "$(date +%T) $target: $seconds s" >&2
  campaign "$target" &
done
wait
echo "target run_time_s executions exec_per_s corpus stability crashes/hangs"
found=0
for target in "${chosen[@]}"; do
  cat "fuzz/out/$target/summary"
  grep -q ' 0/0$' "fuzz/out/$target/summary" || found=1
done
exit $found
