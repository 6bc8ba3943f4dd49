#!/usr/bin/env bash
# The CLI's timing-based rig tests under load (issue 35): the stop records, the Uno's reset on
# open, the landing, and test_hardware_day.py's timing tests (SIGINT, the arming, faults, the
# live view and its terminal in tmux, bad frames, kill -9), all through `fmu-build run` against
# rig-sim and the emulator, N rounds in a row with both cores busy (stress-ng), and the flake
# count, which must be 0. Not part of tests/run.sh (about 150 s a round); run it after
# `tests/run.sh` has installed the packages, the venv and the firmware:
#     bash tests/stress_cli.sh 20
# It uses its own tmux server and temporary folders, so it may run beside the suite.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
rounds=${1:-20}
command -v stress-ng >/dev/null || { apt-get install -y -qq stress-ng >/dev/null; }
stress-ng --cpu 2 --timeout 0 --quiet &
load=$!
trap 'kill $load 2>/dev/null' EXIT
export VTOL_TEST_TMUX=vtol-stress-cli
failed=0
failures=()
for i in $(seq 1 "$rounds"); do
  log="$root/target/stress-cli-round-$i.log"
  (cd tests/python && "$root/.venv/bin/python" -m pytest -q -p no:cacheprovider --timeout=300 \
    --basetemp="$root/target/stress-cli-tmp" \
    test_stop_records.py test_uno_reset.py test_landing.py \
    test_hardware_day.py::test_sigint_stops_within_20_ms_keeps_every_row_and_says_when \
    test_hardware_day.py::test_two_signals_during_the_arming_end_it_at_once \
    test_hardware_day.py::test_a_fault_mid_run_keeps_every_row_and_names_the_time \
    test_hardware_day.py::test_live_view_in_a_real_terminal_stops_on_its_key \
    test_hardware_day.py::test_closing_the_terminal_stops_the_run_and_keeps_it \
    test_hardware_day.py::test_single_bad_and_lost_frames_are_counted_the_run_completes_and_the_link_is_judged \
    test_hardware_day.py::test_a_killed_runner_loses_at_most_the_last_100_ms) > "$log" 2>&1
  rc=$?
  if [ $rc -ne 0 ]; then
    failed=$((failed + 1))
    failures+=("round $i: $(grep -E '^FAILED' "$log" | tr '\n' ' ')")
  fi
  echo "round $i of $rounds: $(tail -1 "$log"), failed rounds so far: $failed"
done
printf '%s\n' "${failures[@]}"
echo "flakes: $failed of $rounds rounds failed (both cores busy with stress-ng --cpu 2)"
[ "$failed" -eq 0 ]
