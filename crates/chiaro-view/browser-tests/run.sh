#!/usr/bin/env bash
# The viewer in a real browser: installs what is missing (Debian's chromium
# and chromium-driver, the npm packages of the lockfile), builds `chiaro` if
# needed, and runs the tests (each test file starts `chiaro view` on a free
# port itself). Screenshots are left in artefacts/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
if [ ! -x /usr/bin/chromium ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium chromium-driver >/dev/null
fi
cd "$here"
if [ ! -d node_modules/playwright-core ]; then
  npm ci --no-audit --no-fund
fi
# CHIARO names the binary to test (the Rust test that runs this script
# passes its own); otherwise chiaro is built (a no-op when up to date).
if [ -z "${CHIARO:-}" ]; then
  export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
  (cd "$root" && cargo build --release -p chiaro-cli)
  export CHIARO="$CARGO_TARGET_DIR/release/chiaro"
fi
mkdir -p artefacts
node --test "$@"
