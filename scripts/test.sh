#!/usr/bin/env bash
# The test suite (README: "Run the tests"): every test in debug (every feature: the explorer, its UI tests, recordings, figures), then the long numerical tests
# (marked #[ignore]) in release, solver only, so that they finish in minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
log=target/test-output.log
mkdir -p target
cargo test --all-targets --features full,ui-tests 2>&1 | tee "$log"
cargo test --release --no-default-features -- --ignored 2>&1 | tee -a "$log"
# One plain line with the totals of every `test result:` line above, and the tests that skipped
# (each skip prints a line with SKIPPED past the harness's capture, saying what it needs).
# (The #[ignore] tests are counted once, where they run: in the release pass.)
grep "SKIPPED" "$log" | sort -u > target/test-skipped.txt || true
awk -v skipped="$(wc -l < target/test-skipped.txt)" \
    '/^test result:/ { p += $4; f += $6 }
     END { printf "gearscope: %d passed, %d failed, %d skipped\n", p, f, skipped }' "$log" \
  | tee target/test-summary.txt
