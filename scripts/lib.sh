# Shared helpers for the set-up scripts. Sourced, not run.
# shellcheck shell=bash

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CRATES="$ROOT/crates"
PTRI_CACHE_DIR="${PTRI_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/ptri}"
# the pinned nightly of the threaded wasm build (dist/wasm-mt: -Z build-std needs a nightly and rust-src)
PTRI_NIGHTLY="${PTRI_NIGHTLY:-nightly-2026-11-11}"

say() { printf '\033[1m[ptri]\033[0m %s\n' "$*" >&2; }
die() {
  printf '\033[1;31m[ptri] error:\033[0m %s\n' "$1" >&2
  shift
  for line in "$@"; do printf '        %s\n' "$line" >&2; done
  exit 1
}

is_root() { [ "$(id -u)" = 0 ]; }

# apt-get install, once per machine state; only where we are root on a Debian-like system.
apt_install() {
  command -v apt-get >/dev/null 2>&1 || return 1
  is_root || return 1
  if [ ! -f /tmp/.ptri-apt-updated ]; then
    say "apt-get update"
    apt-get update -qq >/dev/null 2>&1 || return 1
    touch /tmp/.ptri-apt-updated
  fi
  say "apt-get install $*"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$@" >/dev/null 2>&1
}

# The wasm-bindgen version pinned in crates/Cargo.lock.
wasm_bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$CRATES/Cargo.lock"
}
