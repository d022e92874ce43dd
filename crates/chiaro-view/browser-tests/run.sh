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
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
export CHIARO="${CHIARO:-$CARGO_TARGET_DIR/release/chiaro}"
if [ ! -x "$CHIARO" ] || [ -n "$(find "$root/crates" -newer "$CHIARO" -name '*.rs' -o -newer "$CHIARO" -path '*/page/*' | head -1)" ]; then
  (cd "$root" && cargo build --release -p chiaro-cli)
fi
mkdir -p artefacts
node --test "$@"
