#!/usr/bin/env bash
# The timing-based rig tests under load (issue 22.8): the rig-adapter and rig-sim test
# binaries (faults against the emulator on real pseudo-terminals, the firmware in simavr:
# conformance, pin safety) N times in a row with both cores busy (stress-ng), and the flake
# count, which must be 0. Not part of tests/run.sh (about a minute per round); run it after
# `tests/run.sh` has installed stress-ng's package list and built the firmware:
#     bash tests/stress_rig.sh 20
set -uo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-20}
command -v stress-ng >/dev/null || { apt-get install -y -qq stress-ng >/dev/null; }
cargo test --release --locked -q -p rig-adapter -p rig-sim --no-run 2>/dev/null
stress-ng --cpu 2 --timeout 0 --quiet &
load=$!
trap 'kill $load 2>/dev/null' EXIT
failed_rounds=0
failures=()
for i in $(seq 1 "$rounds"); do
  log=$(cargo test --release --locked -q -p rig-adapter -p rig-sim 2>&1)
  rc=$?
  printf '%s\n' "$log" > "target/stress-round-$i.log"
  if [ $rc -ne 0 ]; then
    failed_rounds=$((failed_rounds + 1))
    failures+=("round $i: $(grep -E '^ {4}[a-z_:]+$|^test .* FAILED' <<<"$log" | tr '\n' ' ')")
  fi
  echo "round $i of $rounds: $(grep -c 'test result: ok' <<<"$log") binaries ok, failed rounds so far: $failed_rounds"
done
printf '%s\n' "${failures[@]}"
echo "flakes: $failed_rounds of $rounds rounds failed (both cores busy with stress-ng --cpu 2)"
[ "$failed_rounds" -eq 0 ]
