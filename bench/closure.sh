#!/usr/bin/env bash
# Transitive closure of a chain of N nodes by forward chaining, with full
# justifications, in Candor and in CLIPS (Debian package `clips`), run in one
# go. Prints each one's wall time and peak memory, and the ratio.
#   bash bench/closure.sh [N]      (default 1200: 719,400 derived path facts)
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-1200}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! command -v clips >/dev/null 2>&1; then
  echo "installing clips (Debian package) ..."
  apt-get install -y -qq clips >/dev/null
fi
cargo build --release -q -p candor

python3 - "$n" "$work" <<'PY'
import sys
n, work = int(sys.argv[1]), sys.argv[2]
with open(f"{work}/chain.krf", "w") as f:
    for i in range(n - 1):
        f.write(f"(edge n{i} n{i+1})\n")
    f.write("(<- (path ?x ?y) (edge ?x ?y))\n(<- (path ?x ?z) (path ?x ?y) (edge ?y ?z))\n")
with open(f"{work}/chain.clp", "w") as f:
    f.write("(deftemplate edge (slot from) (slot to))\n(deftemplate path (slot from) (slot to))\n")
    f.write("(defrule base (edge (from ?x) (to ?y)) => (assert (path (from ?x) (to ?y))))\n")
    f.write("(defrule step (path (from ?x) (to ?y)) (edge (from ?y) (to ?z)) => (assert (path (from ?x) (to ?z))))\n")
    f.write("(deffacts chain\n")
    for i in range(n - 1):
        f.write(f"  (edge (from n{i}) (to n{i+1}))\n")
    f.write(")\n(reset)\n(run)\n(printout t (length$ (find-all-facts ((?p path)) TRUE)) \" path facts\" crlf)\n(exit)\n")
PY

measure() { # label, command...
  local label=$1; shift
  local start end
  start=$(date +%s.%N)
  /usr/bin/time -f "%M" -o "$work/$label.mem" "$@" >"$work/$label.out"
  end=$(date +%s.%N)
  echo "$(echo "$end - $start" | bc)" >"$work/$label.time"
}

measure candor "${CARGO_TARGET_DIR:-target}/release/candor" kb derive "$work/chain.krf" --summary
measure clips clips -f2 "$work/chain.clp"

ct=$(cat "$work/candor.time"); cm=$(cat "$work/candor.mem")
lt=$(cat "$work/clips.time"); lm=$(cat "$work/clips.mem")
echo "chain of $n nodes"
echo "candor: $(cat "$work/candor.out" | tail -1); ${ct}s, peak $((cm / 1024)) MB"
echo "clips:  $(grep 'path facts' "$work/clips.out" | tail -1); ${lt}s, peak $((lm / 1024)) MB"
echo "ratio (clips time / candor time): $(echo "scale=1; $lt / $ct" | bc)x; memory: $(echo "scale=1; $lm / $cm" | bc)x"
