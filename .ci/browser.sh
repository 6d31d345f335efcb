#!/usr/bin/env bash
# The organizer page in a real browser (crates/serve/tests/browser.rs): the
# workspace run leaves it ignored; here it runs against a chromedriver on a
# free local port, which is stopped after. Screenshots land in target/browser/.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v chromedriver >/dev/null 2>&1; then
  echo "error: chromedriver is not installed (apt-get install chromium chromium-driver)" >&2
  exit 1
fi
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
mkdir -p target
chromedriver --port="$port" >target/chromedriver.log 2>&1 &
driver=$!
for _ in $(seq 1 100); do
  (echo >"/dev/tcp/127.0.0.1/$port") 2>/dev/null && break
  sleep 0.1
done
status=0
CANDOR_WEBDRIVER="http://127.0.0.1:$port" cargo test -p candor-serve --test browser -- --ignored || status=$?
kill "$driver" 2>/dev/null || true
wait "$driver" 2>/dev/null || true
exit "$status"
