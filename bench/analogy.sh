#!/bin/sh
# SME scaling: times candor-analogy's SME on random case pairs of 129, 262,
# 525 and 1046 facts over 12 relations (target = renamed copy, 10 % noise)
# and prints each time against SME v4's published figures under SBCL
# (Forbus et al. 2017: 0.09, 1.27, 44 and 258 s), with whether every entity
# pair was recovered.
set -eu
cd "$(dirname "$0")/.."
cargo run --quiet --release -p candor-analogy --example scaling
