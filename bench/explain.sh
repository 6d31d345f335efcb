#!/usr/bin/env bash
# Explanation latency on the paper's case: the bundled commonsense subset
# against a synthetic ConceptNet index (merged with the subset, so the case's
# concepts are found), p50/p99/max of each and their ratio.
#   bench/explain.sh [EDGES] [ITERATIONS]     (defaults: 3000000 edges, 1000 explanations)
# Set CRITERION=1 to run the criterion bench on both indexes afterwards.
set -euo pipefail
edges="${1:-3000000}"
iterations="${2:-1000}"
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${BENCH_DIR:-${TMPDIR:-/tmp}/candor-explain-bench}"
mkdir -p "$work"
cd "$root"
cargo build --release -q -p candor-commonsense --example gen_conceptnet
cargo build --release -q -p candor-explain --example explain_latency
bin="${CARGO_TARGET_DIR:-$root/target}/release/examples"
input="$work/synthetic-$edges.csv"
if [ ! -s "$input" ]; then
  echo "generating $edges synthetic ConceptNet edges into $input"
  "$bin/gen_conceptnet" "$edges" "$input"
fi
"$bin/explain_latency" "$input" "$iterations"
if [ "${CRITERION:-0}" = 1 ]; then
  CANDOR_EXPLAIN_INDEX="$input.idx" cargo bench -q -p candor-explain --bench explain
fi
