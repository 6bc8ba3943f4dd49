#!/usr/bin/env bash
# Builds decode_fuzz.c against the firmware's rig_protocol.c with clang's libFuzzer, ASan and
# UBSan, and fuzzes it for SECONDS (default 60) from the committed corpus (new inputs go to a
# scratch copy, so the tree stays clean). Prints libFuzzer's final stats; exits non-zero on a
# crash, leaving the reproducer in the scratch directory it names.
set -euo pipefail
cd "$(dirname "$0")"
secs=${1:-60}
work=$(mktemp -d)
clang -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -I../rig_firmware \
  decode_fuzz.c ../rig_firmware/rig_protocol.c -o "$work/decode_fuzz"
cp -r corpus "$work/corpus"
cd "$work"
status=0
./decode_fuzz -max_total_time="$secs" -max_len=512 -print_final_stats=1 corpus > fuzz.log 2>&1 || status=$?
grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb|INFO: seed corpus)|ERROR|SUMMARY' fuzz.log || true
if [ "$status" != 0 ]; then tail -40 fuzz.log; echo "libFuzzer found a crash: $work"; exit 1; fi
rm -rf "$work"
echo "firmware decoder fuzzed for ${secs} s: no crash"
