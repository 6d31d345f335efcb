#!/usr/bin/env bash
# The simulated-user study at full size: 1000 people x 4 weeks x 4 arms
# through the real agent, on every core. Prints the wall time and the
# people-weeks per second (the target is 16,000 people-weeks in 120 s,
# about 133 per second, on a 2-core machine).
#   bash bench/study.sh [PEOPLE] [WEEKS] [OUT]   (default 1000 4, a scratch folder)
set -euo pipefail
cd "$(dirname "$0")/.."
people=${1:-1000}
weeks=${2:-4}
out=${3:-}
if [ -z "$out" ]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
cargo build --release -q -p candor
candor="${CARGO_TARGET_DIR:-target}/release/candor"
start=$(date +%s.%N)
"$candor" study --people "$people" --weeks "$weeks" --seed 7 \
  --arms candor,no-memory,frequency,oracle --out "$out"
end=$(date +%s.%N)
python3 - "$people" "$weeks" "$start" "$end" <<'PY'
import sys
people, weeks, start, end = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
wall = end - start
pw = people * weeks * 4
print(f"study: {pw} people-weeks in {wall:.1f} s wall: {pw / wall:.1f} people-weeks per second "
      f"(target 16000 in 120 s: {16000 / 120:.1f} per second)")
PY
