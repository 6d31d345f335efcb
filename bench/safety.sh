#!/usr/bin/env bash
# The Session-level safety property (crates/agent/tests/safety.rs) over many
# random weeks: random prescriptions, calendars, double doses and event
# streams through the real robot, each action checked by an oracle written
# from the prescriptions alone. Prints the number of weeks, violations found
# and the time.
#
#   bash bench/safety.sh [WEEKS]       # default 100000, split over the cores
#
# Recorded 2026-12-21 at 4143f04 on the 2-core machine: 100000 weeks in 2
# processes, 0 violations, 1210.9 s (82.6 weeks/s).
set -euo pipefail
cd "$(dirname "$0")/.."
weeks=${1:-100000}
jobs=$(nproc)
per=$(( (weeks + jobs - 1) / jobs ))
cargo test --release -p candor-agent --test safety --no-run >/dev/null 2>&1
start=$(date +%s.%N)
pids=()
logs=()
for i in $(seq 1 "$jobs"); do
  log=$(mktemp)
  logs+=("$log")
  # Each process draws its own weeks: proptest's seed differs per process.
  PROPTEST_CASES=$per PROPTEST_RNG_SEED=$((7919 * i)) PROPTEST_MAX_SHRINK_ITERS=64 \
    cargo test --release -q -p candor-agent --test safety >"$log" 2>&1 &
  pids+=($!)
done
failed=0
for pid in "${pids[@]}"; do wait "$pid" || failed=$((failed + 1)); done
end=$(date +%s.%N)
total=$(( per * jobs ))
secs=$(echo "$end - $start" | bc)
echo "weeks: $total (in $jobs processes of $per)"
echo "processes that found a violation: $failed"
printf 'time: %.1f s, %.1f weeks/s\n' "$secs" "$(echo "$total / $secs" | bc -l)"
if [ "$failed" -gt 0 ]; then
  for log in "${logs[@]}"; do grep -A20 'minimal failing' "$log" || true; done
  exit 1
fi
rm -f "${logs[@]}"
