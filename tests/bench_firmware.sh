#!/usr/bin/env bash
# Figures of the firmware in simavr (BENCHMARKS.md, "The firmware in simavr"): a benchmark, not
# a test. Runs the swap (scenario A, LQI, 20 s) against rig-sim with its loop profile on, the
# model run beside it, and rig-sim free-running on random input; prints one table.
# Needs what tests/run.sh installs (avr-gcc, simavr) and the packaged FMUs in dist/.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'kill "$sim" 2>/dev/null || true; rm -rf "$tmp"' EXIT
bash rig-adapter/firmware/build_avr.sh "$PWD/target/firmware" >/dev/null
cargo build --release -q -p rig-sim -p fmu-build
elf=target/firmware/rig_firmware.elf
target/release/rig-sim --elf "$elf" --duration 26 --report "$tmp/swap.json" >"$tmp/port" 2>"$tmp/sim.err" &
sim=$!
for _ in $(seq 50); do [ -s "$tmp/port" ] && break; sleep 0.1; done
port=$(head -1 "$tmp/port")
common=(--scenario A --controller lqi --duration 20)
target/release/fmu-build run --plant rig --port "$port" --plant-set arm_delay=0.05 --plant-set max_lateness=0.5 \
  --plant-set comm_timeout=0.5 --plant-set rig_watchdog_ms=400 --out "$tmp/rig" "${common[@]}" >/dev/null 2>"$tmp/rig.err"
target/release/fmu-build run --out "$tmp/model" "${common[@]}" >/dev/null
wait "$sim"
t0=$(date +%s.%N)
target/release/rig-sim --elf "$elf" --fuzz-uart 30 >/dev/null
t1=$(date +%s.%N)
python3 - "$tmp" "$t0" "$t1" <<'PY'
import csv, json, sys
tmp, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
r = json.load(open(f"{tmp}/swap.json"))
def theta(path):
    with open(path) as f:
        return [float(row["theta"]) for row in csv.DictReader(f)]
a, b = theta(f"{tmp}/rig/A/lqi.csv"), theta(f"{tmp}/model/A/lqi.csv")
diff = max(abs(x - y) for x, y in zip(a, b))
print("| figure | value |")
print("|---|---|")
print(f"| telemetry period, mean (simulated time) | {r['telemetry_period_mean_us']:.2f} us over {r['telemetry_frames']} frames |")
print(f"| telemetry jitter, mean / worst | {r['telemetry_jitter_mean_us']:.2f} / {r['telemetry_jitter_worst_us']:.2f} us |")
print(f"| CPU busy per 2 ms tick (32,000 cycles) | {r['busy_cycles_per_tick']:.0f} cycles ({100 * r['cpu_busy_fraction']:.1f} %), headroom {100 * (1 - r['cpu_busy_fraction']):.1f} % |")
print(f"| longest loop() iteration / idle iteration | {r['loop_longest_cycles']} / {r['loop_idle_cycles']} cycles |")
print(f"| UART bytes per tick, rig to host / host to rig (50 fit at 250000 baud) | {r['tx_bytes_per_tick']:.2f} / {r['rx_bytes_per_tick']:.2f} |")
print(f"| simulated / wall time, locked to the wall clock, profiling on | {r['speed_vs_real_time']:.3f} |")
print(f"| simulated / wall time, free-running (30 s of random input) | {30 / (t1 - t0):.2f} |")
print(f"| swap: max abs(theta_firmware - theta_model), 20 s of A | {diff:.4f} rad |")
print(f"| swap: theta difference at 20 s | {abs(a[-1] - b[-1]):.4f} rad |")
PY
grep -q "cannot keep up" "$tmp/sim.err" && grep "cannot keep up" "$tmp/sim.err" | tail -1 || true
