#!/usr/bin/env bash
# The hardening suite with one summary table: the misuse / resource / thread tests against
# every packaged FMU, valgrind memcheck over a full scenario run of each FMU, and cargo fuzz
# on the protocol decoder and the FMI value-access surface (FUZZ_SECONDS each, default 60).
# Needs the FMUs in dist/ (cargo run --release -p fmu-build -- build) and valgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
tmp=$(mktemp -d)
trap 'pkill -f "rig-emulator --duration" 2>/dev/null || true; rm -rf "$tmp"' EXIT
rows=()
# Each row carries the wall time since the previous one, so the table shows where the suite's
# minutes go ("(above)": measured within the row above, as the cycles are in the misuse suite).
last=$SECONDS
row() {
  local took="$((SECONDS - last)) s"
  [ -z "${4:-}" ] || took=$4
  rows+=("$(printf '| %-44s | %-8s | %7s | %s |' "$1" "$2" "$took" "$3")")
  last=$SECONDS
}

# 1. Misuse, 10,000 cycles, threads (Rust, dlopen of every packaged FMU).
if timeout -k 10 900 cargo test --release --locked -q --test hardening -- --nocapture > "$tmp/hardening.log" 2>&1; then
  row "misuse: every call x state, bad args ($(grep -c '"identifier"' dist/catalogue.json) FMUs)" pass "$(grep -Eo '[0-9]+ passed' "$tmp/hardening.log" | tail -1)"
else
  cat "$tmp/hardening.log"; row "misuse / cycles / threads" FAIL "see log"; fail=1
fi
while read -r line; do
  name=${line%%:*}
  row "10000 cycles: $name" pass "${line#*: 10000 cycles, }" "(above)"
done < <(grep -Eo '[A-Za-z]+: 10000 cycles.*' "$tmp/hardening.log" || true)

# 1b. The same over the FMI 3.0 binaries (dist/fmi3/): both interfaces' state tables, bad
#     arguments, 10,000 cycles.
if timeout -k 10 900 cargo test --release --locked -q --test fmi3_hardening -- --nocapture > "$tmp/fmi3.log" 2>&1; then
  row "FMI 3.0 misuse: every call x state, CS and ME" pass "$(grep -Eo '[0-9]+ passed' "$tmp/fmi3.log" | tail -1)"
else
  cat "$tmp/fmi3.log"; row "FMI 3.0 misuse / cycles" FAIL "see log"; fail=1
fi
while read -r line; do
  name=${line%%:*}
  row "10000 FMI 3.0 cycles: $name" pass "${line#*: 10000 FMI 3.0 cycles, }" "(above)"
done < <(grep -Eo '[A-Za-z]+: 10000 FMI 3.0 cycles.*' "$tmp/fmi3.log" || true)

# 2. valgrind memcheck over full runs: the three simulation FMUs (scenario C, both
#    controllers, 60 s each), and the rig adapter against the emulator (5 s).
vg=(timeout -k 10 900 valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=9 -q)
run=(target/release/fmu-build run --dist "$ROOT/dist")
if "${vg[@]}" "${run[@]}" --scenario C --controller both --out "$tmp/vg" > "$tmp/vg.log" 2>&1; then
  row "valgrind: signals+controller+plant, C x2" pass "0 errors, 0 bytes definitely lost"
else
  cat "$tmp/vg.log"; row "valgrind: simulation FMUs" FAIL "see log"; fail=1
fi
target/release/rig-emulator --duration 60 > "$tmp/port" &
for _ in $(seq 50); do [ -s "$tmp/port" ] && break; sleep 0.1; done
port=$(head -1 "$tmp/port")
if "${vg[@]}" "${run[@]}" --plant rig --port "$port" --scenario A --controller lqi --duration 5 \
   --plant-set arm_delay=0.05 --plant-set max_lateness=1 --plant-set comm_timeout=1 \
   --plant-set rig_watchdog_ms=500 --out "$tmp/vgrig" > "$tmp/vgrig.log" 2>&1; then
  row "valgrind: RigAdapter vs emulator, A 5 s" pass "0 errors, 0 bytes definitely lost"
else
  rc=$?
  # Under valgrind the host runs ~30x slower, so steps come late and the runner judges
  # the link degraded (exit 5, the run and its outputs complete). That verdict is about
  # timing, not memory: valgrind's own errors exit 9.
  if [ "$rc" = 5 ] && grep -q "LINK DEGRADED" "$tmp/vgrig.log" && [ -s "$tmp/vgrig/metrics.json" ]; then
    row "valgrind: RigAdapter vs emulator, A 5 s" pass "0 errors, 0 bytes definitely lost (link judged degraded under valgrind's slowdown, exit 5)"
  else
    cat "$tmp/vgrig.log"; row "valgrind: RigAdapter" FAIL "exit $rc, see log"; fail=1
  fi
fi
pkill -f "rig-emulator --duration" 2>/dev/null || true
# The Model Exchange interface: instantiate, initialise, event iteration, Continuous-Time
# Mode, states, derivatives, a trim and every directional derivative, free.
if "${vg[@]}" target/release/fmu-build linearize "$ROOT/dist/AeroPendulum.fmu" --at theta=60deg --at gravity=sin \
   --at v_db=0.5 --free u --out "$tmp/lin.json" > "$tmp/vglin.log" 2>&1; then
  row "valgrind: AeroPendulum as Model Exchange" pass "0 errors, 0 bytes definitely lost"
else
  cat "$tmp/vglin.log"; row "valgrind: Model Exchange" FAIL "see log"; fail=1
fi

# The loop FMU (signals, controller and plant in one instance) in the bench's C host: A with
# LQ-RVI, its defaults, 60 s (30,000 cycles of fmi2DoStep and fmi2GetReal).
loop_fmu=dist/AeroPendulumLoop.fmu
python3 -c "import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extract('binaries/linux64/AeroPendulumLoop.so', sys.argv[2])" \
  "$loop_fmu" "$tmp/loop"
guid=$(python3 -c "import re, sys, zipfile; print(re.search(r'guid=\"([^\"]+)\"', zipfile.ZipFile(sys.argv[1]).read('modelDescription.xml').decode()).group(1))" "$loop_fmu")
if cc -O2 -o "$tmp/cycle_host" fmu-build/bench/cycle_host.c -ldl -lm &&
   "${vg[@]}" "$tmp/cycle_host" "$tmp/loop/binaries/linux64/AeroPendulumLoop.so" "$guid" 30000 "" 1 > "$tmp/vgloop.log" 2>&1; then
  row "valgrind: AeroPendulumLoop in the C host, A 60 s" pass "0 errors, 0 bytes definitely lost"
else
  cat "$tmp/vgloop.log"; row "valgrind: AeroPendulumLoop" FAIL "see log"; fail=1
fi

# FMI 3.0: the three simulation FMUs through the runner's FMI 3.0 importer (C, both
# controllers), and Model Exchange, the golden files and the terminals through the fmi crate.
if "${vg[@]}" "${run[@]}" --fmi 3 --scenario C --controller both --out "$tmp/vg3" > "$tmp/vg3.log" 2>&1; then
  row "valgrind: FMI 3.0 signals+controller+plant, C x2" pass "0 errors, 0 bytes definitely lost"
else
  cat "$tmp/vg3.log"; row "valgrind: FMI 3.0 simulation FMUs" FAIL "see log"; fail=1
fi
importer=$(cargo test --release --locked -q --test fmi3_importer --no-run --message-format=json 2>/dev/null |
  grep -Eo '"executable":"[^"]+"' | tail -1 | cut -d'"' -f4)
if [ -n "$importer" ] && "${vg[@]}" "$importer" --test-threads=1 > "$tmp/vgimp.log" 2>&1; then
  row "valgrind: FMI 3.0 CS and ME via the fmi crate" pass "0 errors, 0 bytes definitely lost"
else
  cat "$tmp/vgimp.log" 2>/dev/null; row "valgrind: FMI 3.0 via the fmi crate" FAIL "see log"; fail=1
fi

# 3. cargo fuzz (libFuzzer + ASan) on the stable toolchain: RUSTC_BOOTSTRAP lets it use the
#    sanitizer flags. The committed corpus under fuzz/corpus/ is read only: libFuzzer writes
#    the inputs it finds into its first corpus folder, here target/fuzz-corpus/<target>, so a
#    run leaves the checkout as it found it (and the grown corpus survives between runs).
if ! command -v cargo-fuzz >/dev/null; then
  timeout -k 10 1200 cargo install cargo-fuzz --locked --version 0.13.2 -q
fi
for target in protocol_decode fmi_value_access; do
  mkdir -p "$ROOT/target/fuzz-corpus/$target"
  if (cd fuzz && RUSTC_BOOTSTRAP=1 timeout -k 10 1200 cargo fuzz run "$target" "$ROOT/target/fuzz-corpus/$target" \
        "corpus/$target" -- \
        -max_total_time="$FUZZ_SECONDS" -timeout=10 -max_len=256 -print_final_stats=1) > "$tmp/fuzz-$target.log" 2>&1; then
    execs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$tmp/fuzz-$target.log" | grep -Eo '[0-9]+$' || echo "?")
    row "cargo fuzz: $target (${FUZZ_SECONDS} s)" pass "$execs runs, no crash"
  else
    tail -40 "$tmp/fuzz-$target.log"; row "cargo fuzz: $target" FAIL "crash: see fuzz/artifacts"; fail=1
  fi
done

printf '\n| %-44s | %-8s | %7s | %s |\n|---|---|---|---|\n' "check" "result" "time" "figures"
printf '%s\n' "${rows[@]}"
exit "${fail:-0}"
