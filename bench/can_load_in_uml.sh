#!/bin/bash
# plansd ingesting a saturated CAN bus: CPU use of plansd idle and with ~8 000 frames/s on vcan0
# (1 Mbit/s of 8-byte frames), and the API's /api/v1/position latency meanwhile. Needs vcan: run it
# through the UML harness from the repository root:
#   tests/uml/run-in-uml --timeout 120 -- bench/can_load_in_uml.sh build
# Prints the figures; exit status 0 when it could measure.
set -euo pipefail
[ -n "${PLANS_BENCH_TRACE:-}" ] && set -x
build=${1:-build}
plansd=$build/plansd
dir=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
port=18947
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
PLANS_DATA_DIR=${PLANS_DATA_DIR:-$build/share/plans} "$plansd" --config "$dir/plansd.toml" 2> "$dir/log" &
pid=$!
for _ in $(seq 50); do grep -q "plansd started" "$dir/log" && break; sleep 0.1; done

ticks() { awk '{print $14 + $15}' "/proc/$pid/stat"; }
hz=$(getconf CLK_TCK)
cpu_over() {  # percent of one core over $1 seconds
  local a b
  a=$(ticks); sleep "$1"; b=$(ticks)
  awk -v a="$a" -v b="$b" -v hz="$hz" -v s="$1" 'BEGIN { printf "%.1f", 100 * (b - a) / hz / s }'
}
latency() {  # median and 95th percentile of 30 GETs, ms
  for _ in $(seq 30); do
    curl -s -o /dev/null -w '%{time_total}\n' "http://127.0.0.1:$port/api/v1/position"
  done | sort -n | awk '{ v[NR] = $1 * 1000 } END { printf "median %.2f ms, p95 %.2f ms", v[int(NR / 2)], v[int(NR * 0.95)] }'
}

idle_cpu=$(cpu_over 5)
idle_latency=$(latency)
# 8 000 frames/s on the odometer's ID (random payloads: each one is received, decoded, CRC-checked,
# counted and handed to the filter thread as a rejection).
cangen vcan0 -I 300 -L 8 -g 0.125 &
gen=$!
sleep 1
odometer_frames() {
  curl -s "http://127.0.0.1:$port/api/v1/health" | grep -o '"odometer":{[^}]*}' | grep -o '"frames":[0-9]*' | cut -d: -f2
}
frames_before=$(odometer_frames)
t_before=$(date +%s.%N)
load_cpu=$(cpu_over 5)
load_latency=$(latency)
frames_after=$(odometer_frames)
t_after=$(date +%s.%N)
kill "$gen"
echo "plansd on vcan0 inside $(uname -r):"
echo "  idle:   CPU ${idle_cpu}% of one core; /position latency ${idle_latency}"
echo "  loaded: CPU ${load_cpu}% of one core; /position latency ${load_latency}"
awk -v n=$((frames_after - frames_before)) -v a="$t_before" -v b="$t_after" \
  'BEGIN { printf "  frames received and decoded while loaded: %d in %.1f s = %.0f frames/s\n", n, b - a, n / (b - a) }'
