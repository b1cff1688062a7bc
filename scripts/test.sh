#!/usr/bin/env bash
# The test suite (README: "Run the tests"): every test in debug (every feature: the explorer, its UI tests, recordings, figures), then the long numerical tests
# (marked #[ignore]) in release, solver only, so that they finish in minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
log=target/test-output.log
mkdir -p target
cargo test --all-targets --features full,ui-tests 2>&1 | tee "$log"
cargo test --release --no-default-features -- --ignored 2>&1 | tee -a "$log"
# One plain line with the totals of every `test result:` line above.
# (The #[ignore] tests are counted once, where they run: in the release pass.)
awk '/^test result:/ { p += $4; f += $6 }
     END { printf "gearscope tests: %d passed, %d failed\n", p, f }' "$log" \
  | tee target/test-summary.txt
