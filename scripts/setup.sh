#!/usr/bin/env bash
# Installs whatever is missing for building and testing ptri, then builds the WASM core.
# Idempotent: a second run only checks and rebuilds what changed.
#   npm dependencies            -> node_modules (npm ci)
#   wasm32 Rust toolchain       -> rustup target, or Debian's rustc-web + build-std (scripts/build-wasm.sh)
#   wasm-bindgen-cli (pinned)   -> $PTRI_CACHE_DIR, outside the clone, so CI reuses it
#   the threaded build's nightly -> rustup toolchain $PTRI_NIGHTLY with rust-src (or Debian's rustc-web)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$ROOT"

# --- Node and npm --------------------------------------------------------------------------------
command -v node >/dev/null 2>&1 || die "Node.js is not installed." "Install Node.js 20 or newer (https://nodejs.org), then run this again."
node_major="$(node -p 'process.versions.node.split(".")[0]')"
[ "$node_major" -ge 20 ] || die "Node.js $(node --version) is too old." "ptri needs Node.js 20 or newer."

if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm dependencies (npm ci)"
  npm ci --no-audit --no-fund --loglevel=error
fi

# --- Rust (host) ----------------------------------------------------------------------------------
command -v cargo >/dev/null 2>&1 || die "cargo is not installed." "Install Rust with rustup (https://rustup.rs), then run this again."

# --- wasm-bindgen-cli at the version in Cargo.lock -------------------------------------------------
WBG_VERSION="$(wasm_bindgen_version)"
[ -n "$WBG_VERSION" ] || die "cannot read the wasm-bindgen version from crates/Cargo.lock."
WBG_ROOT="$PTRI_CACHE_DIR/wasm-bindgen-cli-$WBG_VERSION"
if [ ! -x "$WBG_ROOT/bin/wasm-bindgen" ]; then
  say "building wasm-bindgen-cli $WBG_VERSION into $WBG_ROOT (once per machine, a few minutes)"
  mkdir -p "$PTRI_CACHE_DIR"
  # No --locked: the registry mirror here lacks one version pinned in its lockfile.
  cargo install wasm-bindgen-cli --version "$WBG_VERSION" --root "$WBG_ROOT" --quiet ||
    die "could not build wasm-bindgen-cli $WBG_VERSION." "Check that crates.io is reachable, or install it yourself:" \
      "cargo install wasm-bindgen-cli --version $WBG_VERSION --root $WBG_ROOT"
fi

# --- the threaded wasm build's toolchain: a pinned nightly with rust-src, else Debian's rustc-web -----
if command -v rustup >/dev/null 2>&1 && ! rustup run "$PTRI_NIGHTLY" rustc --version >/dev/null 2>&1; then
  say "installing $PTRI_NIGHTLY with rust-src for the threaded wasm build (once per machine)"
  timeout 300 rustup toolchain install "$PTRI_NIGHTLY" --profile minimal -c rust-src -t wasm32-unknown-unknown >/dev/null 2>&1 ||
    say "could not install $PTRI_NIGHTLY: the threaded build will try Debian's rustc-web"
fi
if ! { command -v rustup >/dev/null 2>&1 && rustup run "$PTRI_NIGHTLY" rustc --version >/dev/null 2>&1; } && [ ! -d /usr/lib/rustlib/src/rust/library ]; then
  apt_install rustc-web cargo-web rust-web-src lld-22 || say "no toolchain for the threaded wasm build: install $PTRI_NIGHTLY (rustup) or rustc-web"
fi

# --- qconvex (Debian qhull-bin): the peer the hull tests and benchmarks compare against -------------
if ! command -v qconvex >/dev/null 2>&1; then
  apt_install qhull-bin || say "qconvex not found and not installable here: the hull tests that compare with it will fail (install qhull-bin, or set PTRI_ALLOW_SKIP=1 to skip them)"
fi

# --- Chromium for the browser tests (Debian's; a test tool's own browser download fails here) ------
if [ ! -x /usr/bin/chromium ] && [ -z "${PTRI_CHROMIUM:-}" ]; then
  apt_install chromium || say "chromium not found and not installable here: the browser tests will fail (install Debian's chromium or set PTRI_CHROMIUM, or PTRI_ALLOW_SKIP=1 to skip them)"
fi

# --- build the WASM core ---------------------------------------------------------------------------
bash "$ROOT/scripts/build-wasm.sh"
