#!/usr/bin/env bash
# The test suite (README: "Run the tests"): every test in debug, then the long numerical tests
# (marked #[ignore]) in release, solver only, so that they finish in minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --all-targets
cargo test --release --no-default-features -- --ignored
