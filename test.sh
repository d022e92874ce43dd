#!/usr/bin/env bash
# Every test suite, on a fresh machine with a Rust toolchain and Python 3:
# the Rust workspace (the viewer's browser tests included: they install
# Debian's Chromium and playwright-core when missing; CHIARO_SKIP_BROWSER_TESTS=1
# leaves them out), then the Python package in a virtualenv (.venv, with
# maturin and the test dependencies: python/tests/run.sh).
set -euo pipefail
cd "$(dirname "$0")"
cargo test --workspace --release
bash python/tests/run.sh
