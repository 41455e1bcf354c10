#!/usr/bin/env bash
# Fuzz the hull (or, with a second argument, another target: see below) with cargo fuzz (libFuzzer + AddressSanitizer) for SECONDS (default 60).
# Installs cargo-fuzz into the ptri cache once. Stable Rust with RUSTC_BOOTSTRAP=1 is enough.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
secs="${1:-60}"
bin="$PTRI_CACHE_DIR/cargo-fuzz/bin"
if [ ! -x "$bin/cargo-fuzz" ]; then
  say "installing cargo-fuzz into $PTRI_CACHE_DIR/cargo-fuzz (once)"
  cargo install cargo-fuzz --root "$PTRI_CACHE_DIR/cargo-fuzz" --quiet
fi
# which: hull (default), terrain (the DEM readers), points (the point-file reader) or args (the
# JS API's arguments, through the module's own checks, and what they accept built and verified)
case "${2:-hull}" in
  terrain) cd "$CRATES/ptri-terrain/fuzz"; target=parsers ;;
  points) cd "$CRATES/ptri-hull/fuzz"; target=points ;;
  args) cd "$CRATES/ptri-wasm/fuzz"; target=args ;;
  hull) cd "$CRATES/ptri-hull/fuzz"; target=hull ;;
  *) echo "fuzz.sh: unknown target '$2' (hull, terrain, points or args)" >&2; exit 2 ;;
esac
PATH="$bin:$PATH" RUSTC_BOOTSTRAP=1 cargo fuzz run "$target" -- -max_total_time="$secs"
