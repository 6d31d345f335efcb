#!/usr/bin/env bash
# Runs Candor's HTN planner on every problem of the IPC 2020 total-order
# domains under DIR (one folder per domain, each with domain.hddl and its
# problems), 30 s per problem, checking each plan with the built-in checker,
# and prints per domain the problems solved and the times. Compare with the
# table of ../shared/data/htn/README.md (HyperTensioN, Lilotane, SHOP3 on
# this kind of machine).
#
#   bench/ipc.sh /work/shared/data/htn/ipc2020-total-order [LIMIT_SECONDS]
set -euo pipefail
dir=${1:?usage: bench/ipc.sh DIR [LIMIT_SECONDS]}
limit=${2:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
(cd "$root" && cargo build --release -q -p candor)
candor=$target/release/candor
printf '%-20s %7s %9s  %s\n' domain solved total_s "per-problem seconds (- = unsolved)"
for d in "$dir"/*/; do
  name=$(basename "$d")
  [ -f "$d/domain.hddl" ] || continue
  solved=0; count=0; total=0; line=""
  for p in $(ls "$d" | grep -E '\.hddl$' | grep -v '^domain' | sort); do
    count=$((count + 1))
    start=$(date +%s.%N)
    if timeout $((limit + 5)) "$candor" plan --ipc --check --time-limit "$limit" "$d/domain.hddl" "$d/$p" >/dev/null 2>&1; then
      end=$(date +%s.%N)
      t=$(echo "$end - $start" | bc)
      solved=$((solved + 1)); total=$(echo "$total + $t" | bc)
      line="$line ${p%.hddl}:$(printf '%.2f' "$t")"
    else
      line="$line ${p%.hddl}:-"
    fi
  done
  printf '%-20s %3d/%-3d %9.2f %s\n' "$name" "$solved" "$count" "$total" "$line"
done
