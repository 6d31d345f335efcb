#!/usr/bin/env bash
# Runs Candor's HTN planner and HyperTensioN (the IPC 2020 total-order
# winner) on every problem of the IPC 2020 total-order domains under DIR (one
# folder per domain, each with domain.hddl or one NAME-domain.hddl per
# problem), one after the other on each problem, LIMIT seconds each. Every
# plan either prints is checked by the competition's verifier
# (pandaPIparser's verify mode); a problem counts as solved only when the
# verifier accepts its plan. Prints per domain: each planner's coverage, the
# median of Candor's time over HyperTensioN's on problems both solve, the
# problems only one solves, and any plan the verifier rejected.
#
#   PANDAPIPARSER=CHECKOUT HYPERTENSION=CHECKOUT \
#     bash bench/ipc.sh ../shared/data/htn/ipc2020-total-order [LIMIT_SECONDS]
#   bash bench/ipc.sh DIR LIMIT PANDAPIPARSER_CHECKOUT HYPERTENSION_CHECKOUT
#
# The checkouts are public source (github.com/panda-planner-dev/pandaPIparser,
# github.com/Maumagnaguagno/HyperTensioN): a work tree, or a bare git
# directory whose HEAD is used. Both are copied into a scratch folder
# (BENCH_SCRATCH, else a fresh temporary one) and pandaPIparser is built there
# (it needs g++, make, flex, bison and gengetopt); nothing is written into
# this repository but Cargo's target folder. HyperTensioN needs Ruby. Set
# DOMAINS="Depots Towers" to run some domains only, and MAX_PROBLEMS=N to run
# the first N problems of each (the table then says how many ran).
set -euo pipefail
dir=${1:?usage: bench/ipc.sh DIR [LIMIT_SECONDS] [PANDAPIPARSER] [HYPERTENSION]}
limit=${2:-30}
panda_src=${3:-${PANDAPIPARSER:-}}
ht_src=${4:-${HYPERTENSION:-}}
[ -n "$panda_src" ] || { echo "bench/ipc.sh: give a pandaPIparser checkout (third argument or PANDAPIPARSER)" >&2; exit 2; }
[ -n "$ht_src" ] || { echo "bench/ipc.sh: give a HyperTensioN checkout (fourth argument or HYPERTENSION)" >&2; exit 2; }
command -v ruby >/dev/null || { echo "bench/ipc.sh: HyperTensioN needs Ruby (apt-get install ruby)" >&2; exit 2; }
for tool in g++ make flex bison gengetopt; do
  command -v "$tool" >/dev/null || { echo "bench/ipc.sh: building pandaPIparser needs $tool (apt-get install $tool)" >&2; exit 2; }
done
root=$(cd "$(dirname "$0")/.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
scratch=${BENCH_SCRATCH:-$(mktemp -d)}
mkdir -p "$scratch"

# A checkout (work tree or bare git directory) copied to $2.
copy_checkout() {
  local src=$1 to=$2
  rm -rf "$to"; mkdir -p "$to"
  if [ -d "$src/objects" ] && [ -f "$src/HEAD" ]; then
    git --git-dir="$src" archive HEAD | tar -x -C "$to"
  else
    (cd "$src" && tar -c --exclude=.git .) | tar -x -C "$to"
  fi
}

if [ ! -x "$scratch/pandaPIparser/pandaPIparser" ]; then
  copy_checkout "$panda_src" "$scratch/pandaPIparser"
  (cd "$scratch/pandaPIparser" && make >"$scratch/pandaPIparser.build.log" 2>&1) ||
    { echo "bench/ipc.sh: pandaPIparser did not build; see $scratch/pandaPIparser.build.log" >&2; exit 1; }
fi
verifier=$scratch/pandaPIparser/pandaPIparser
[ -f "$scratch/HyperTensioN/Hype.rb" ] || copy_checkout "$ht_src" "$scratch/HyperTensioN"
(cd "$root" && cargo build --release -q -p candor)
candor=$target/release/candor
# HyperTensioN's own advice for large problems (docs/IPC.md): more VM stack.
export RUBY_THREAD_VM_STACK_SIZE=$((256 * 1024 * 1024))

now() { date +%s.%N; }
# verify DOMAIN PROBLEM PLAN: true when pandaPIparser accepts the plan. Its
# lenient mode ignores the case of names: Candor reads HDDL case-folded (as
# PDDL defines it) and prints names in lower case, pandaPIparser compares
# them case-sensitively otherwise. Both planners' plans get the same check.
verify() {
  "$verifier" --verify --lenient "$1" "$2" "$3" 2>&1 | sed 's/\x1b\[[0-9;]*m//g' |
    grep -q 'Plan verification result: true'
}
median() { sort -g | awk '{a[NR]=$1} END {if (NR==0) print "-"; else if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }

work=$scratch/runs
mkdir -p "$work"
printf '%-30s %5s %7s %7s %9s %9s  %s\n' domain ran candor HyperT ratio rejected "only one solves"
tc=0; th=0; tr=0; all_ratios=$work/all.ratios; : >"$all_ratios"
for d in "$dir"/*/; do
  name=$(basename "$d")
  if [ -n "${DOMAINS:-}" ] && ! [[ " $DOMAINS " == *" $name "* ]]; then continue; fi
  problems=$(ls "$d" | grep -E '\.hddl$' | grep -v -E '(^domain|-domain)\.hddl$' | sort)
  [ -n "$problems" ] || continue
  ran=0; cs=0; hs=0; rejected=0; only=""; : >"$work/ratios"
  for p in $problems; do
    if [ -n "${MAX_PROBLEMS:-}" ] && [ "$ran" -ge "$MAX_PROBLEMS" ]; then break; fi
    ran=$((ran + 1))
    stem=${p%.hddl}
    dom=$d/domain.hddl
    [ -f "$d/$stem-domain.hddl" ] && dom=$d/$stem-domain.hddl
    out=$work/$name.$stem
    c_ok=0; h_ok=0
    start=$(now)
    # Both get the same wall-clock allowance (a second over the limit, for
    # process start on a busy machine); a plan counts only within the limit.
    if timeout --kill-after=5 "$((limit + 1))" "$candor" plan --ipc --time-limit "$limit" "$dom" "$d/$p" >"$out.candor" 2>"$out.candor.err"; then
      ct=$(echo "$(now) - $start" | bc)
      if [ "$(echo "$ct > $limit" | bc)" = 1 ]; then :
      elif verify "$dom" "$d/$p" "$out.candor"; then c_ok=1; else rejected=$((rejected + 1)); echo "rejected: Candor's plan for $name/$stem ($out.candor)" >&2; fi
    fi
    start=$(now)
    if (cd "$scratch/HyperTensioN" && timeout --kill-after=5 "$((limit + 1))" ruby -s Hype.rb -IPC "$dom" "$d/$p" typredicate pullup dejavu run) >"$out.ht" 2>"$out.ht.err" &&
       grep -q '^==>' "$out.ht"; then
      ht=$(echo "$(now) - $start" | bc)
      if [ "$(echo "$ht > $limit" | bc)" = 1 ]; then :
      elif verify "$dom" "$d/$p" "$out.ht"; then h_ok=1; else rejected=$((rejected + 1)); echo "rejected: HyperTensioN's plan for $name/$stem ($out.ht)" >&2; fi
    fi
    cs=$((cs + c_ok)); hs=$((hs + h_ok))
    if [ $c_ok = 1 ] && [ $h_ok = 1 ]; then
      echo "$ct / $ht" | bc -l >>"$work/ratios"
    elif [ $c_ok = 1 ]; then only="$only +$stem"
    elif [ $h_ok = 1 ]; then only="$only -$stem"
    fi
  done
  cat "$work/ratios" >>"$all_ratios"
  ratio=$(median <"$work/ratios")
  [ "$ratio" = - ] || ratio=$(printf '%.3f' "$ratio")
  printf '%-30s %5d %7d %7d %9s %9d  %s\n' "$name" "$ran" "$cs" "$hs" "$ratio" "$rejected" "${only:- none}"
  tc=$((tc + cs)); th=$((th + hs)); tr=$((tr + rejected))
done
ratio=$(median <"$all_ratios")
[ "$ratio" = - ] || ratio=$(printf '%.3f' "$ratio")
printf '%-30s %5s %7d %7d %9s %9d\n' total "" "$tc" "$th" "$ratio" "$tr"
echo
echo "ratio: median of Candor's seconds / HyperTensioN's on problems both solve (wall clock, process start included)."
echo "only one solves: +P only Candor, -P only HyperTensioN. Limit $limit s each; plans verified by pandaPIparser --verify --lenient."
