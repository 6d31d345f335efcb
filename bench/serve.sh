#!/usr/bin/env bash
# The service under load: SESSIONS concurrent WebSocket sessions on
# loopback (127.0.0.1 only), each playing the recorded ~50-event week
# bench/serve-week.events.jsonl on the paper's state8 case, against SQLite
# and against PostgreSQL. Prints, per backend, event->action p50/p99,
# events per second, the server's peak memory (VmHWM) and lost or
# reordered actions. Bounded: SESSIONS sessions, TIME_LIMIT seconds each run.
#
# usage: bash bench/serve.sh [SESSIONS=1000] [PACE_MS=3000] [TIME_LIMIT=900]
#   PACE_MS: pause between a session's events after their actions came; the
#   default is the recorded week's own spacing (its events are 3 s apart), a
#   person's pace, and sessions start staggered over one pace. PACE_MS=0
#   sends every event as soon as the last one's actions came: a throughput
#   test, whose latencies are queueing, not service.
#   CANDOR_BENCH_POSTGRES=postgres://... uses that server; else one is
#   started in a temporary folder (Debian's postgresql package), or the
#   PostgreSQL run is skipped with a note when there is none.
#
# Recorded 2026-12-21 at f035a85 on the 2-core machine (server, PostgreSQL
# and load generator on the same two cores), 1000 sessions, PACE_MS=3000:
#   sqlite:   325 events/s, p50 5.9 ms, p99 48.8 ms, max 277 ms, 647 MB, 0 lost, 0 reordered
#   postgres: 314 events/s, p50 21.7 ms, p99 1373 ms, max 1968 ms, 228 MB, 0 lost, 0 reordered
# The targets (p99 <= 20 ms, <= 500 MB) are not met.
set -euo pipefail
cd "$(dirname "$0")/.."
SESSIONS=${1:-1000}
PACE=${2:-3000}
LIMIT=${3:-900}
TARGET=${CARGO_TARGET_DIR:-target}
cargo build -q --release -p candor
cargo build -q --release -p candor-serve --example load
CANDOR="$TARGET/release/candor"
LOAD="$TARGET/release/examples/load"
WORK=$(mktemp -d /tmp/candor-bench-serve.XXXXXX)
PG_STARTED=""
cleanup() {
  [ -n "${SERVER:-}" ] && kill -KILL "$SERVER" 2>/dev/null || true
  if [ -n "$PG_STARTED" ]; then as_pg "'$PG_BIN/pg_ctl' -D '$WORK/pg' -m fast -w stop" >/dev/null 2>&1 || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
ulimit -n 65536 2>/dev/null || ulimit -n 8192 2>/dev/null || true

as_pg() {
  if [ "$(id -u)" = 0 ]; then
    id candor-ci >/dev/null 2>&1 || useradd --system --no-create-home --shell /bin/sh candor-ci
    chown candor-ci "$WORK"
    su candor-ci -s /bin/sh -c "$*"
  else
    sh -c "$*"
  fi
}

PEOPLE=(--person solo)
for ((n = 0; n < SESSIONS; n++)); do PEOPLE+=(--person "p$n"); done

# run NAME DB: one backend's run.
run() {
  local name=$1 db=$2 port=$3
  local token
  token=$("$CANDOR" serve token create --db "$db" --role robot "${PEOPLE[@]}" | tail -n 1)
  RUST_LOG=warn "$CANDOR" serve --listen "127.0.0.1:$port" --db "$db" \
    --case "week=scenarios/paper/state8.krf" --uploads "$WORK/uploads" 2>"$WORK/$name.log" &
  SERVER=$!
  for _ in $(seq 100); do
    (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null && break
    sleep 0.1
  done
  "$LOAD" "127.0.0.1:$port" "$token" bench/serve-week.events.jsonl "$SESSIONS" "$PACE" "$LIMIT" | sed "s/^/$name /"
  echo "$name peak_memory_mb $(awk '/VmHWM/ {printf "%.0f", $2 / 1024}' "/proc/$SERVER/status")"
  kill -TERM "$SERVER"
  wait "$SERVER" || echo "$name note: the server exited with $?"
  SERVER=""
}

run sqlite "$WORK/users.db" 17878

if [ -z "${CANDOR_BENCH_POSTGRES:-}" ]; then
  PG_BIN=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1 || true)
  [ -n "$PG_BIN" ] || PG_BIN=$(dirname "$(command -v pg_ctl 2>/dev/null || echo /nonexistent/pg_ctl)")
  if [ -x "$PG_BIN/pg_ctl" ]; then
    as_pg "'$PG_BIN/initdb' -D '$WORK/pg' -U candor --auth=trust" >/dev/null
    as_pg "'$PG_BIN/pg_ctl' -D '$WORK/pg' -l '$WORK/pg.log' -w -o \"-p 54339 -k $WORK -c listen_addresses=127.0.0.1 -c max_connections=200\" start" >/dev/null
    PG_STARTED=1
    as_pg "'$PG_BIN/createdb' -h 127.0.0.1 -p 54339 -U candor candor_bench"
    CANDOR_BENCH_POSTGRES="postgres://candor@127.0.0.1:54339/candor_bench"
  fi
fi
if [ -n "${CANDOR_BENCH_POSTGRES:-}" ]; then
  run postgres "$CANDOR_BENCH_POSTGRES" 17879
else
  echo "postgres note: no PostgreSQL server (install Debian's postgresql or set CANDOR_BENCH_POSTGRES); skipped"
fi
echo "targets: p99 <= 20 ms, peak memory <= 500 MB, 0 lost, 0 reordered"
