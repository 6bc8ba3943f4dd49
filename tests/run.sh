#!/usr/bin/env bash
# The project's whole test suite, runnable on a fresh machine with the Rust toolchain:
# installs what the tests need (Debian packages, a pinned Python venv), builds and
# packages the FMUs, then runs the Rust tests and the fmpy / fmutool / xmllint tests.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

step() { printf '\n==> %s\n' "$*"; }

step "system packages"
missing=()
command -v xmllint >/dev/null || missing+=(libxml2-utils)
command -v nm >/dev/null || missing+=(binutils)
python3 -c 'import venv, ensurepip' 2>/dev/null || missing+=(python3-venv)
command -v avr-gcc >/dev/null || missing+=(gcc-avr binutils-avr)
command -v valgrind >/dev/null || missing+=(valgrind)
command -v g++ >/dev/null || missing+=(g++) # libFuzzer for cargo fuzz
[ -f /usr/lib/avr/include/avr/io.h ] || missing+=(avr-libc)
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

step "Rust tests (models, FMI layer, packaged FMUs through the fmi-rs importer)"
cargo test --release --locked --workspace 2>&1 | tee "$ROOT/target/cargo-test.log" | grep -E '^(test |running|test result|error|warning|thread)' || true
if grep -qE '^test result: FAILED|^error' "$ROOT/target/cargo-test.log" || ! grep -q '^test result: ok' "$ROOT/target/cargo-test.log"; then
  echo "cargo test failed"; tail -50 "$ROOT/target/cargo-test.log"; exit 1
fi
rust_passed=$(grep -Eo '^test result: ok\. [0-9]+ passed' "$ROOT/target/cargo-test.log" | awk '{s+=$4} END {print s+0}')

step "firmware: the sketch for the ATmega328P with avr-gcc"
bash rig-adapter/firmware/build_avr.sh "$(mktemp -d)"

step "hardening: valgrind over full runs, fuzzing (tests/hardening.sh prints the summary)"
bash tests/hardening.sh

step "Python tests (fmpy, fmutool, xmllint, cross-master, rig swap)"
cd tests/python
"$ROOT/.venv/bin/python" -m pytest -q -p no:cacheprovider 2>&1 | tee "$ROOT/target/pytest.log"
cd "$ROOT"
py_passed=$(grep -Eo '[0-9]+ passed' target/pytest.log | tail -1 | awk '{print $1}')

echo "Rust tests: $rust_passed passed; Python tests: ${py_passed:-0} passed"
echo "summary: $((rust_passed + ${py_passed:-0})) passed, 0 failed"
