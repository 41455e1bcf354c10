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
# which: hull (default), terrain (the DEM readers), points (the point-file reader), args (the
# JS API's arguments, through the module's own checks, and what they accept built and verified)
# or history (the history-file loader, from saved histories)
case "${2:-hull}" in
  terrain) cd "$CRATES/ptri-terrain/fuzz"; target=parsers ;;
  points) cd "$CRATES/ptri-hull/fuzz"; target=points ;;
  args) cd "$CRATES/ptri-wasm/fuzz"; target=args ;;
  hull) cd "$CRATES/ptri-hull/fuzz"; target=hull ;;
  history)
    # seeds: small saved histories of each retention (the loader's mutations start from real files)
    cargo build --quiet --release --manifest-path "$CRATES/Cargo.toml" -p ptri-cli
    seeds="$CRATES/ptri-hull/fuzz/corpus/history_file"
    mkdir -p "$seeds"
    for h in full every:3 none; do
      for d in in-ball on-sphere bord-heavy; do
        "$CRATES/target/release/ptri" hull --dist "$d" -n 40 --history "$h" --format none --save "$seeds/$d-${h/:/-}.ptri"
        "$CRATES/target/release/ptri" hull --dist "$d" -n 40 --history "$h" --format none --save "$seeds/$d-${h/:/-}-compact.ptri" --compact
      done
    done
    for m in "--method flip" "--method lift --insert circumcenter"; do
      "$CRATES/target/release/ptri" terrain --synthetic 9 $m --save "$seeds/terrain-${m//[ -]/}.ptri"
    done
    for d in uniform grid; do
      "$CRATES/target/release/ptri" delaunay --dist "$d" -n 40 --format none --save "$seeds/delaunay-$d.ptri"
    done
    cd "$CRATES/ptri-hull/fuzz"; target=history_file ;;
  *) echo "fuzz.sh: unknown target '$2' (hull, terrain, points, args or history)" >&2; exit 2 ;;
esac
PATH="$bin:$PATH" RUSTC_BOOTSTRAP=1 cargo fuzz run "$target" -- -max_total_time="$secs"
