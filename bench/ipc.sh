#!/usr/bin/env bash
# Runs Candor's HTN planner on every problem of the IPC 2020 total-order
# domains under DIR (one folder per domain, each with domain.hddl and its
# problems), 30 s per problem, checking each plan with the built-in checker,
# and prints per domain the problems solved and the times. Compare with the
# table of ../shared/data/htn/README.md (HyperTensioN, Lilotane, SHOP3 on
# this kind of machine).
#
#   bench/ipc.sh ../shared/data/htn/ipc2020-total-order [LIMIT_SECONDS]
set -euo pipefail
dir=${1:?usage: bench/ipc.sh DIR [LIMIT_SECONDS]}
limit=${2:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
(cd "$root" && cargo build --release -q -p candor)
candor=$target/release/candor
# HyperTensioN's and SHOP3's seconds from ../shared/data/htn/README.md (same
# kind of machine, 30 s limit; 99 = not solved within it).
declare -A HT=( [Depots/p10]=0.04 [Depots/p20]=0.07 [Blocksworld-GTOHP/p04]=0.05
  [Blocksworld-GTOHP/p10]=6.87 [Rover-GTOHP/p10]=0.10 [Rover-GTOHP/p20]=1.06
  [Childsnack/p10]=0.04 [Childsnack/p20]=0.03 [Barman-BDI/pfile03]=0.05
  [Transport/pfile03]=0.03 [Transport/pfile20]=0.04 [Towers/pfile_04]=0.04 )
declare -A SHOP3=( [Depots/p10]=0.52 [Depots/p20]=9.60 [Blocksworld-GTOHP/p04]=0.71
  [Blocksworld-GTOHP/p10]=99 [Rover-GTOHP/p10]=0.84 [Rover-GTOHP/p20]=12.78
  [Childsnack/p10]=99 [Childsnack/p20]=99 [Barman-BDI/pfile03]=7.63
  [Transport/pfile03]=99 [Transport/pfile20]=99 [Towers/pfile_04]=0.59 )
declare -A OURS=()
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
      OURS[$name/${p%.hddl}]=$t
    else
      line="$line ${p%.hddl}:-"
      OURS[$name/${p%.hddl}]=unsolved
    fi
  done
  printf '%-20s %3d/%-3d %9.2f %s\n' "$name" "$solved" "$count" "$total" "$line"
done
echo
printf '%-26s %9s %13s %9s\n' problem candor_s HyperTensioN SHOP3
for k in $(printf '%s\n' "${!HT[@]}" | sort); do
  case ${OURS[$k]:-} in
    '') shown='not run' ;;
    unsolved) shown=">$limit" ;;
    *) shown=$(printf '%.2f' "${OURS[$k]}") ;;
  esac
  printf '%-26s %9s %13s %9s\n' "$k" "$shown" "${HT[$k]}" "${SHOP3[$k]/#99/>30}"
done
