#!/usr/bin/env bash
# Every check, in the order a failure is cheapest to see: formatting, lints, Rust tests (with doc
# tests, the README's Rust example among them), benches compiled, ptri-complex without counters,
# the fuzz targets compiled, TypeScript types, Vitest (Node, and Chromium for the pages). Run by `npm test` after scripts/setup.sh.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$ROOT"
M=(--manifest-path "$CRATES/Cargo.toml")

say "cargo fmt --check"
cargo fmt "${M[@]}" --all -- --check
say "cargo clippy -D warnings"
cargo clippy "${M[@]}" --workspace --all-targets --quiet -- -D warnings
say "cargo test (workspace)"
cargo test "${M[@]}" --workspace --quiet
say "the record on a host's pool (ptri-terrain --features pool; ptri-wasm --features threads linted)"
cargo clippy "${M[@]}" -p ptri-terrain --features pool --all-targets --quiet -- -D warnings
cargo clippy "${M[@]}" -p ptri-wasm --features threads --quiet -- -D warnings
cargo test "${M[@]}" -p ptri-terrain --features pool --test pool --quiet
say "benches compile"
cargo bench "${M[@]}" --workspace --no-run --quiet
say "ptri-complex without its counters feature (cargo test --no-default-features)"
cargo test "${M[@]}" -p ptri-complex --no-default-features --lib --test counters --test persistence --quiet
say "fuzz targets compile (their own workspaces)"
for f in ptri-hull ptri-terrain ptri-wasm; do
  CARGO_TARGET_DIR="$CRATES/target/fuzz-check" cargo check --manifest-path "$CRATES/$f/fuzz/Cargo.toml" --bins --quiet
done
say "TypeScript type check"
npx tsc --noEmit
say "Vitest (Node + WASM)"
npx vitest run
