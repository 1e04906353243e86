#!/bin/bash
# plansd ingesting a saturated CAN bus (issue 5): CPU use of plansd idle and with 8 000 valid PLANS
# frames/s on vcan0 (a saturated 1 Mbit/s bus of 8-byte frames, sent by bench/can_flood in sendmmsg()
# batches), the API's /api/v1/position latency meanwhile, what the sender achieved against what
# plansd counted, and what was lost on the way. Then, for comparison, cangen's flood of random
# payloads on the odometer's ID ("garbage": every frame fails its CRC), at whatever rate cangen
# reaches with one write() per frame. Needs vcan: run it through the UML harness from the
# repository root, with a build that has plansd and can_flood:
#   tests/uml/run-in-uml --timeout 150 -- bench/can_load_in_uml.sh build
# Environment: CAN_LOAD_RATE (frames/s, default 8000), CAN_LOAD_SECONDS (the CPU window, default 10),
# CAN_LOAD_GARBAGE=0 to skip the cangen run. Prints the figures; exit status 0 when it could measure.
set -euo pipefail
[ -n "${PLANS_BENCH_TRACE:-}" ] && set -x
build=${1:-build}
rate=${CAN_LOAD_RATE:-8000}
window_s=${CAN_LOAD_SECONDS:-10}
plansd=$build/plansd
flood=$build/bench/can_flood
for p in "$plansd" "$flood"; do
  [ -x "$p" ] || { echo "can_load_in_uml.sh: $p not found: build the plansd and can_flood targets in $build" >&2; exit 1; }
done
export PLANS_DATA_DIR=${PLANS_DATA_DIR:-$build/share/plans}
dir=$(mktemp -d)
pid= gen= sender=
cleanup() {
  for p in $gen $sender $pid; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
port=18947
url=http://127.0.0.1:$port/api/v1
cat > "$dir/plansd.toml" <<TOML
[can]
interface = "vcan0"
[receiver]
device = ""
[api]
listen = "127.0.0.1:$port"
[storage]
database = "$dir/plans.db"
[filter.start]
lat_deg = 65.0
lon_deg = -100.0
TOML
"$plansd" --config "$dir/plansd.toml" 2> "$dir/log" &
pid=$!
for _ in $(seq 100); do grep -q "plansd started" "$dir/log" && break; sleep 0.1; done
grep -q "plansd started" "$dir/log" || { echo "plansd did not start:" >&2; cat "$dir/log" >&2; exit 1; }

ticks() { awk '{print $14 + $15}' "/proc/$pid/stat"; }
hz=$(getconf CLK_TCK)
cpu_over() {  # percent of one core used by plansd (all its threads) over $1 seconds
  local a b
  a=$(ticks); sleep "$1"; b=$(ticks)
  awk -v a="$a" -v b="$b" -v hz="$hz" -v s="$1" 'BEGIN { printf "%.1f", 100 * (b - a) / hz / s }'
}
latency() {  # median and 95th percentile of 30 GETs of /position, each on a new connection, ms
  local i
  for i in $(seq 30); do printf 'url = "%s"\noutput = "/dev/null"\n' "$url/position"; done > "$dir/curl30"
  # One curl for all 30 (starting a process is slow in UML); "Connection: close" makes each
  # request connect afresh, as a polling client without keep-alive does. Only 200s count.
  curl -s -H 'Connection: close' -w '%{http_code} %{time_total}\n' -K "$dir/curl30" |
    awk '$1 == 200 { print $2 }' | sort -n |
    awk '{ v[NR] = $1 * 1000 } END { if (NR == 0) { printf "no answer"; exit }
           printf "median %.2f ms, p95 %.2f ms", v[int((NR + 1) / 2)], v[int(NR * 0.95 + 0.999)] }'
}
# One health reply, parsed by one awk (every process started in the guest takes CPU from plansd):
# sets h_frames, h_errors, h_rate (sums over the six CAN sensors), h_overflow, h_late and h_time
# (the snapshot's own time, the filter's clock as UTC: rates over it do not depend on how long
# curl took to start).
health() {
  local line
  line=$(curl -s "$url/health" | awk '
    {
      s = $0
      for (i = 1; i <= 6; i++) {
        name = sensor[i]
        if (match(s, "\"" name "\":\\{[^}]*\\}")) {
          o = substr(s, RSTART, RLENGTH)
          frames += field(o, "frames"); errors += field(o, "errors"); rate += field(o, "rate_hz")
        }
      }
      if (match(s, "\"bus\":\\{[^}]*\\}")) { b = substr(s, RSTART, RLENGTH); overflow = field(b, "overflow"); late = field(b, "late") }
      if (match(s, "\"time\":\"[^\"]*\"")) t = substr(s, RSTART + 8, RLENGTH - 9)
    }
    function field(o, key) { return match(o, "\"" key "\":[-0-9.e]+") ? substr(o, RSTART + length(key) + 3, RLENGTH - length(key) - 3) + 0 : 0 }
    BEGIN { split("odometer gyro fluxvalve mag3 attitude baro", sensor, " ") }
    END { printf "%d %d %.1f %d %d %s\n", frames, errors, rate, overflow, late, t }')
  read -r h_frames h_errors h_rate h_overflow h_late h_time <<< "$line"
}
json_key() { grep -o "\"$1\":[0-9.a-z]*" "$2" | cut -d: -f2; }
seconds_of() { date -d "$1" +%s.%N; }

# A second of traffic first gives the filter its start (it waits for the odometer), so that
# /position answers with a solution idle as well as loaded; then the bus is quiet.
"$flood" --interface vcan0 --rate 1000 --duration 1 > /dev/null
sleep 2
idle_cpu=$(cpu_over 5)
idle_latency=$(latency)
health
frames_0=$h_frames errors_0=$h_errors overflow_0=$h_overflow late_0=$h_late

# --- 8 000 valid frames/s -----------------------------------------------------------------------
# The sender runs until it is told to stop (SIGINT: it then prints what it achieved), so that every
# figure below is taken while it runs, however slowly the guest starts each curl.
"$flood" --interface vcan0 --rate "$rate" --duration 3600 --json > "$dir/flood.json" 2> "$dir/flood.err" &
sender=$!
sleep 2
health; a_frames=$h_frames a_time=$h_time
load_cpu=$(cpu_over "$window_s")
health; b_frames=$h_frames b_time=$h_time rate_hz=$h_rate
position=$(curl -s "$url/position")
load_latency=$(latency)
kill -INT "$sender"
wait "$sender" || { echo "can_flood failed:" >&2; cat "$dir/flood.err" >&2; exit 1; }
sender=
sleep 1.5  # the reorder window (0.5 s) and what is still queued
health
frames_1=$h_frames errors_1=$h_errors overflow_1=$h_overflow late_1=$h_late
sent=$(json_key frames_sent "$dir/flood.json")
sent_s=$(json_key seconds "$dir/flood.json")
sent_fps=$(json_key frames_per_s "$dir/flood.json")
enobufs=$(json_key enobufs "$dir/flood.json")
mean_batch=$(json_key mean_batch "$dir/flood.json")
counted=$((frames_1 - frames_0))
plansd_fps=$(awk -v n=$((b_frames - a_frames)) -v a="$(seconds_of "$a_time")" -v b="$(seconds_of "$b_time")" \
  'BEGIN { printf "%.0f", n / (b - a) }')
speed=$(echo "$position" | grep -o '"speed_kmh":[-0-9.e]*' | cut -d: -f2 | xargs printf '%.1f')
status=$(echo "$position" | grep -o '"status":"[a-z]*"' | cut -d'"' -f4)

# --- cangen's garbage ----------------------------------------------------------------------------
if [ "${CAN_LOAD_GARBAGE:-1}" != 0 ]; then
  cangen vcan0 -I 300 -L 8 -g 0.125 &
  gen=$!
  sleep 1
  health; g_a=$h_frames g_time_a=$h_time
  garbage_cpu=$(cpu_over 5)
  health; g_b=$h_frames g_time_b=$h_time
  kill "$gen"; wait "$gen" 2>/dev/null || true; gen=
  garbage_fps=$(awk -v n=$((g_b - g_a)) -v a="$(seconds_of "$g_time_a")" -v b="$(seconds_of "$g_time_b")" \
    'BEGIN { printf "%.0f", n / (b - a) }')
fi

echo "plansd on vcan0 inside $(uname -r), $(nproc) CPU:"
echo "  idle:   CPU ${idle_cpu}% of one core; /position latency ${idle_latency}"
echo "  loaded: CPU ${load_cpu}% of one core; /position latency ${load_latency}"
echo "  sender (can_flood, $rate frames/s requested, until stopped): $sent frames in $sent_s s = $sent_fps frames/s," \
  "sendmmsg batches of $mean_batch frames on average, ENOBUFS $enobufs"
echo "  plansd counted (/api/v1/health, the six CAN sensors): $plansd_fps frames/s over the ${window_s} s window" \
  "(their rate_hz: $rate_hz); $counted of the $sent frames sent in all"
echo "  lost: $((sent - counted)) frames (sent - counted: the socket's SO_RXQ_OVFL drops and anything else);" \
  "bus queue overflow $((overflow_1 - overflow_0)), late $((late_1 - late_0)) measurements;" \
  "frame errors $((errors_1 - errors_0)) (rolling-counter skips: one per loss; the first frame of each ID" \
  "after the priming second counts as one too)"
echo "  filter while loaded: status $status, speed ${speed} km/h (the traffic drives at 36 km/h)"
if [ -n "${garbage_fps:-}" ]; then
  echo "  garbage (cangen -g 0.125, random payloads on 0x300, one write() per frame): CPU ${garbage_cpu}% of" \
    "one core at $garbage_fps frames/s counted"
fi
