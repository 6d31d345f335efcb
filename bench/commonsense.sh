#!/usr/bin/env bash
# Times the commonsense index against SQLite on a synthetic ConceptNet file:
# import (edges/s, wall and per CPU second, up to the index synced to disk)
# and random out-edge look-ups (p50/p99; one look-up = concept key -> edges ->
# each edge's relation, end concept key and weight), printing the ratios and
# the load average around the run (2 cores: a busy machine halves the wall figures).
#   bench/commonsense.sh [EDGES] [LOOKUPS]     (defaults: 5000000 edges, 1000000 look-ups)
set -euo pipefail
edges="${1:-5000000}"
lookups="${2:-1000000}"
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${BENCH_DIR:-${TMPDIR:-/tmp}/candor-commonsense-bench}"
mkdir -p "$work"
cd "$root"
cargo build --release -q -p candor-commonsense --features sqlite-bench \
  --example gen_conceptnet --example commonsense_bench
bin="${CARGO_TARGET_DIR:-$root/target}/release/examples"
input="$work/synthetic-$edges.csv"
if [ ! -s "$input" ]; then
  echo "generating $edges synthetic ConceptNet edges into $input"
  "$bin/gen_conceptnet" "$edges" "$input"
fi
"$bin/commonsense_bench" "$input" "$work" "$lookups"
