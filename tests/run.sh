#!/usr/bin/env bash
# The project's whole test suite, runnable on a fresh machine with the Rust toolchain:
# installs what the tests need (Debian packages, a pinned Python venv), builds and
# packages the FMUs, then runs the Rust tests and the fmpy / fmutool / xmllint tests.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

step() { printf '\n==> %s (%s)\n' "$*" "$(date -u +%H:%M:%S)"; }
export CARGO_TERM_COLOR=never

# A hang must name itself, not eat the CI budget: every long step runs under `timeout`, and
# this watcher prints, once per process, what a test process running for over 4 minutes is
# blocked on (per thread: kernel wait channel and stack, and a gdb backtrace when gdb is
# there), on stderr, while the step is still running.
watch_stuck() {
  local seen=" " pid age t
  # (sleep without the output pipe: a sleep left behind must not hold the CI log open)
  while sleep 20 </dev/null >/dev/null 2>&1; do
    # (Not pytest itself, which runs for minutes by design: pytest-timeout dumps the stacks of
    # a test stuck past --timeout; nor the timeout and tee wrappers of a step.)
    for pid in $(pgrep -f 'target/release/(deps/|fmu-build|rig-)|cargo-fuzz' || true); do
      case "$(cat "/proc/$pid/comm" 2>/dev/null)" in timeout | tee) continue ;; esac
      age=$(ps -o etimes= -p "$pid" 2>/dev/null | tr -d ' ')
      [ "${age:-0}" -gt 240 ] && [[ $seen != *" $pid "* ]] || continue
      seen+="$pid "
      {
        echo "!! pid $pid has run ${age} s: $(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null | cut -c1-300)"
        for t in /proc/"$pid"/task/*; do
          echo "   thread $(cat "$t/comm" 2>/dev/null) wchan=$(cat "$t/wchan" 2>/dev/null)"
          sed 's/^/      /' "$t/stack" 2>/dev/null | head -8
        done
        # gdb only on our own binaries (not valgrind's tool process, not Python).
        if command -v gdb >/dev/null && [[ $(readlink "/proc/$pid/exe" 2>/dev/null) == */target/* ]]; then
          timeout 60 gdb -p "$pid" -batch -ex 'thread apply all bt 12' 2>/dev/null | grep -E '^(Thread|#)' | head -80
        fi
      } >&2
    done
  done
}
watch_stuck &
watcher=$!
trap 'kill "$watcher" 2>/dev/null || true' EXIT

# The checkout must be left as the suite found it (every file a test writes goes under the
# ignored target/, out/, dist/ or a temporary folder).
checkout_before=$(git status --porcelain --untracked-files=all 2>/dev/null || true)

step "system packages"
missing=()
command -v xmllint >/dev/null || missing+=(libxml2-utils)
command -v nm >/dev/null || missing+=(binutils)
python3 -c 'import venv, ensurepip' 2>/dev/null || missing+=(python3-venv)
command -v avr-gcc >/dev/null || missing+=(gcc-avr binutils-avr)
command -v valgrind >/dev/null || missing+=(valgrind)
command -v g++ >/dev/null || missing+=(g++) # libFuzzer for cargo fuzz
[ -f /usr/lib/avr/include/avr/io.h ] || missing+=(avr-libc)
# The firmware in the loop (rig-sim): simavr's library and headers, libelf; clang's libFuzzer.
[ -f /usr/include/simavr/sim_avr.h ] || missing+=(simavr libsimavr-dev libsimavrparts1)
[ -f /usr/include/libelf.h ] || missing+=(libelf-dev)
command -v clang >/dev/null || missing+=(clang)
# The live view's test runs it in a real terminal.
command -v tmux >/dev/null || missing+=(tmux)
# The FMI 3.0 importer of the Rust tests (the fmi crate) generates its bindings with bindgen.
ls /usr/lib/llvm-*/lib/libclang.so* /usr/lib/x86_64-linux-gnu/libclang*.so* >/dev/null 2>&1 || missing+=(libclang-dev)
if ((${#missing[@]})); then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

step "python venv (.venv, pinned in tests/requirements.txt)"
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -r tests/requirements.txt

step "style: rustfmt and clippy (warnings denied)"
cargo fmt --all -- --check
cargo clippy --release --locked --workspace --all-targets -q -- -D warnings

step "build and package the FMUs"
cargo run --release --locked -q -p fmu-build -- build
# The flavour for masters without Enumeration support (libcosim): dist-integer/.
cargo run --release --locked -q -p fmu-build -- build --integer-enumerations > /dev/null

step "portable FMUs (glibc 2.17 with cargo-zigbuild and zig from the venv) into target/dist-portable"
PATH="$ROOT/.venv/bin:$PATH" timeout -k 30 1200 cargo run --release --locked -q -p fmu-build -- \
  build --portable --out target/dist-portable

step "firmware: the sketch for the ATmega328P with avr-gcc (target/firmware, the ELF rig-sim runs)"
bash rig-adapter/firmware/build_avr.sh "$ROOT/target/firmware"

step "Rust tests (models, FMI layer, packaged FMUs through the fmi-rs importer)"
# cargo-nextest (on the machine with the toolchain) runs each test in its own process, kills
# a test stuck past .config/nextest.toml's limit and names it; plain cargo test otherwise.
if cargo nextest --version >/dev/null 2>&1; then
  set +e
  # (The misuse suites, tests/hardening.rs and tests/fmi3_hardening.rs, run once, in the
  # hardening step below, which prints their table.)
  timeout -k 30 1800 cargo nextest run --release --locked --workspace --profile ci \
    -E 'not (binary(hardening) | binary(fmi3_hardening))' 2>&1 |
    tee "$ROOT/target/cargo-test.log" | grep --line-buffered -E '^ +(PASS|FAIL|FLAKY|SLOW|TIMEOUT|TRY|SIGSEGV|SIGABRT|ABORT)|Summary|^error|^warning|panicked'
  rc=${PIPESTATUS[0]}
  set -e
  if [ "$rc" != 0 ]; then
    echo "cargo nextest failed (exit $rc)"; tail -80 "$ROOT/target/cargo-test.log"; exit 1
  fi
  nextest_run=1
  rust_passed=$(grep -Eo 'tests run: [0-9]+ passed' "$ROOT/target/cargo-test.log" | tail -1 | grep -Eo '[0-9]+ passed' | grep -Eo '[0-9]+')
else
  set +e
  timeout -k 30 1800 cargo test --release --locked --workspace 2>&1 | tee "$ROOT/target/cargo-test.log" |
    grep --line-buffered -E '^(test |running|test result|error|warning|thread)|^ +Running'
  rc=${PIPESTATUS[0]}
  set -e
  if [ "$rc" != 0 ] || grep -qE '^test result: FAILED|^error' "$ROOT/target/cargo-test.log"; then
    echo "cargo test failed (exit $rc)"; tail -80 "$ROOT/target/cargo-test.log"; exit 1
  fi
  rust_passed=$(grep -Eo '^test result: ok\. [0-9]+ passed' "$ROOT/target/cargo-test.log" | awk '{s+=$4} END {print s+0}')
fi

# The doc tests (nextest does not run them): among them the compile-fail proof that a model
# claiming Model Exchange without implementing it does not build.
if ! timeout -k 30 600 cargo test --release --locked --doc -p vtol-fmi -q > "$ROOT/target/doc-test.log" 2>&1; then
  echo "doc tests failed"; tail -40 "$ROOT/target/doc-test.log"; exit 1
fi
doc_passed=$(grep -Eo '[0-9]+ passed' "$ROOT/target/doc-test.log" | awk '{s+=$1} END {print s+0}')
echo "doc tests: $doc_passed passed"
[ -z "${nextest_run:-}" ] || rust_passed=$((rust_passed + doc_passed))

# mdbook (for the book's test) compiles on one core while the fuzzing and valgrind steps below,
# mostly single-threaded, use the other: about 3 minutes of compile that no step waits for.
mkdir -p target
if [ ! -x target/tools/bin/mdbook ]; then
  (timeout -k 30 1500 cargo install -q --locked -j 1 mdbook --version 0.5.4 --no-default-features \
    --root target/tools > target/mdbook-install.log 2>&1) &
  mdbook_install=$!
fi

step "firmware: the protocol decoder under libFuzzer (clang, ASan, UBSan), 60 s"
timeout -k 30 300 bash rig-adapter/firmware/fuzz/run.sh 60

step "hardening: valgrind over full runs, fuzzing (tests/hardening.sh prints the summary)"
timeout -k 30 2400 bash tests/hardening.sh | tee target/hardening.log
hardening_passed=$(grep -Eo '\| [0-9]+ passed \|' target/hardening.log | grep -Eo '[0-9]+' | awk '{s+=$1} END {print s+0}')
# nextest left them to this step; plain cargo test ran them already.
[ -z "${nextest_run:-}" ] || rust_passed=$((rust_passed + hardening_passed))

step "mdbook (the book in docs/book; tests/python/test_book.py builds it and runs its blocks)"
if [ -n "${mdbook_install:-}" ] && ! wait "$mdbook_install"; then
  echo "cargo install mdbook failed:"; tail -30 target/mdbook-install.log; exit 1
fi
export MDBOOK="$ROOT/target/tools/bin/mdbook"
"$MDBOOK" --version

step "Python tests (fmpy, fmutool, xmllint, cross-master, rig swap, the book)"
cd tests/python
set +e
timeout -k 30 1800 "$ROOT/.venv/bin/python" -m pytest -q -p no:cacheprovider --timeout=300 --durations=15 2>&1 |
  tee "$ROOT/target/pytest.log"
rc=${PIPESTATUS[0]}
set -e
[ "$rc" = 0 ] || { echo "pytest failed (exit $rc)"; exit 1; }
cd "$ROOT"
py_passed=$(grep -Eo '[0-9]+ passed' target/pytest.log | tail -1 | awk '{print $1}')

checkout_after=$(git status --porcelain --untracked-files=all 2>/dev/null || true)
if [ "$checkout_before" != "$checkout_after" ]; then
  echo "the suite changed the checkout (files a test wrote beside the sources):"
  diff <(printf '%s\n' "$checkout_before") <(printf '%s\n' "$checkout_after") | head -20
  exit 1
fi

echo "Rust tests: $rust_passed passed (the misuse suites' $hardening_passed among them); Python tests: ${py_passed:-0} passed"
echo "summary: $((rust_passed + ${py_passed:-0})) passed, 0 failed"
