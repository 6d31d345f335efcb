#!/bin/sh
# SME speed: times candor-analogy's SME on SME v4's random oracle pairs
# (100 and 250 facts, both parameter sets) and on generated pairs of 129,
# 262, 525 and 1046 facts over 12 relations (target = renamed copy, 10 %
# noise). SME v4 is not run: beside each time it prints SME v4's own match
# time as recorded in crates/analogy/tests/data/sme/oracle/ (the fastest of
# its recorded runs), or for the generated pairs the published figures
# (Forbus et al. 2017: 0.09, 1.27, 44 and 258 s), each labelled as not
# measured in this run, and whether every entity pair was recovered.
# Candor's time per match is taken over 7 rounds of about half a second
# each; the fastest and the median round are printed (CPU time, which on a
# loaded machine still varies from round to round).
set -eu
cd "$(dirname "$0")/.."
cargo run --quiet --release -p candor-analogy --example scaling
