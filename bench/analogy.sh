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
#
# Recorded 2026-12-21 on the shared 2-core machine (load average 8.7-9.2),
# three runs of this script: per match, the fastest round of the three runs
# and the median of their medians (CPU time), and the speed-up of each.
#   rand100 default   0.65 / 0.74 ms    74x /   65x
#   rand100 sme3b     0.63 / 0.73 ms    74x /   64x
#   rand250 default   3.13 / 3.63 ms   265x /  228x
#   rand250 sme3b     3.12 / 3.64 ms   254x /  218x
#   rand250nf default 1.61 / 2.13 ms   177x /  134x
#   rand250nf sme3b   1.63 / 1.88 ms   187x /  163x
#   generated 129     1.41 / 1.63 ms    64x /   55x
#   generated 262     7.41 / 8.24 ms   171x /  154x
#   generated 525     36 / 40 ms      1222x / 1100x
#   generated 1046    210 / 230 ms    1229x / 1122x
# The 1046-fact pair's best mapping misses some renamed entity pairs (the
# last column says NO); the smaller ones recover all.
set -eu
cd "$(dirname "$0")/.."
cargo run --quiet --release -p candor-analogy --example scaling
