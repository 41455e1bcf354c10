#!/usr/bin/env bash
# Builds crates/ptri-wasm for wasm32-unknown-unknown and runs wasm-bindgen into dist/wasm/.
# Toolchain: rustup's wasm32 target where it is installed or can be installed; otherwise Debian's
# rustc-web (1.96) with -Z build-std (see docs/TOOLCHAIN.md).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$ROOT"

TARGET=wasm32-unknown-unknown
OUT="$ROOT/dist/wasm"
# where cargo builds (a packing test points a clean copy at this checkout's, to reuse its build)
WASM_TARGET_DIR="${PTRI_WASM_TARGET_DIR:-$CRATES/target-wasm}"
WBG_VERSION="$(wasm_bindgen_version)"
WBG="$PTRI_CACHE_DIR/wasm-bindgen-cli-$WBG_VERSION/bin/wasm-bindgen"
[ -x "$WBG" ] || die "wasm-bindgen $WBG_VERSION is missing." "Run scripts/setup.sh (npm start / npm test do) to install it."

rustup_has_target() {
  command -v rustup >/dev/null 2>&1 && rustup target list --installed 2>/dev/null | grep -qx "$TARGET"
}

debian_wasm_ok() {
  [ -x /usr/bin/rustc ] && [ -x /usr/bin/cargo ] && [ -d /usr/lib/rustlib/src/rust/library ] || return 1
  local minor
  minor="$(/usr/bin/rustc --version | awk '{print $2}' | cut -d. -f2)"
  [ "${minor:-0}" -ge 90 ] || return 1
  wasm_linker >/dev/null
}

wasm_linker() {
  local l
  for l in wasm-ld-22 wasm-ld-21 wasm-ld-20 wasm-ld-19 wasm-ld; do
    if command -v "$l" >/dev/null 2>&1; then command -v "$l"; return 0; fi
  done
  l="$(ls "$HOME"/.rustup/toolchains/*/lib/rustlib/*/bin/rust-lld 2>/dev/null | head -n 1 || true)"
  [ -n "$l" ] && { echo "$l"; return 0; }
  return 1
}

route=""
if rustup_has_target; then
  route=rustup
elif debian_wasm_ok; then
  route=debian
else
  if command -v rustup >/dev/null 2>&1; then
    say "trying: rustup target add $TARGET (30 s limit)"
    if timeout 30 rustup target add "$TARGET" >/dev/null 2>&1; then route=rustup; fi
  fi
  if [ -z "$route" ]; then
    say "the Rust distribution server is out of reach; falling back to Debian's rustc-web + build-std"
    if apt_install rustc-web cargo-web rust-web-src lld-22 && debian_wasm_ok; then
      route=debian
    else
      die "no Rust toolchain for $TARGET." \
        "Either: rustup target add $TARGET" \
        "or (Debian, as root): apt-get install rustc-web cargo-web rust-web-src lld-22"
    fi
  fi
fi

if [ "$route" = rustup ]; then
  cargo build --quiet --manifest-path "$CRATES/Cargo.toml" -p ptri-wasm --target "$TARGET" \
    --profile wasm --target-dir "$WASM_TARGET_DIR"
else
  # Debian's compiler, named explicitly (rustup's may come first on PATH); its own std sources.
  RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1 \
    CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER="$(wasm_linker)" \
    /usr/bin/cargo build --quiet --manifest-path "$CRATES/Cargo.toml" -p ptri-wasm --target "$TARGET" \
    --profile wasm --target-dir "$WASM_TARGET_DIR-debian" -Z build-std=std,panic_abort
fi

tdir="$WASM_TARGET_DIR"
[ "$route" = debian ] && tdir="$WASM_TARGET_DIR-debian"
mkdir -p "$OUT"
"$WBG" --target web --out-dir "$OUT" "$tdir/$TARGET/wasm/ptri_wasm.wasm"
# binaryen's optimiser (the npm package: no system install): smaller and faster code, the same
# IEEE arithmetic (no fast-math), so every output stays exact and identical to the native build's
# (a packing test's clean copy points PTRI_WASM_OPT at this checkout's)
WASM_OPT="${PTRI_WASM_OPT:-$ROOT/node_modules/binaryen/bin/wasm-opt}"
[ -f "$WASM_OPT" ] || die "binaryen's wasm-opt is missing." "Run npm ci (scripts/setup.sh does) to install the npm dependencies."
node "$WASM_OPT" -O3 "$OUT/ptri_wasm_bg.wasm" -o "$OUT/ptri_wasm_bg.wasm"
say "built dist/wasm/ptri_wasm.wasm ($route toolchain, $(wc -c <"$OUT/ptri_wasm_bg.wasm") bytes, $(gzip -9 -c "$OUT/ptri_wasm_bg.wasm" | wc -c) gzipped)"
# --- the threaded build (dist/wasm-mt): the same crate with `threads`, atomics and a shared memory --
# A pinned nightly with rust-src (scripts/setup.sh installs it), or Debian's rustc-web with
# RUSTC_BOOTSTRAP; std rebuilt with atomics (-Z build-std). The linker arguments make the memory
# shared and imported and export the TLS symbols: without them wasm-bindgen emits single-threaded
# glue without a word (rust-lang/rust#147225). See docs/TOOLCHAIN.md.
MT_OUT="$ROOT/dist/wasm-mt"
MT_FLAGS="-C target-feature=+atomics,+bulk-memory,+mutable-globals -C link-arg=--shared-memory -C link-arg=--import-memory -C link-arg=--max-memory=4294967296 -C link-arg=--export=__wasm_init_tls -C link-arg=--export=__tls_size -C link-arg=--export=__tls_align -C link-arg=--export=__tls_base"
mt_route=""
if command -v rustup >/dev/null 2>&1 && rustup run "$PTRI_NIGHTLY" rustc --version >/dev/null 2>&1 &&
  [ -d "$(rustup run "$PTRI_NIGHTLY" rustc --print sysroot)/lib/rustlib/src/rust/library" ]; then
  mt_route=nightly
elif debian_wasm_ok; then
  mt_route=debian
fi
if [ -z "$mt_route" ]; then
  [ "${PTRI_ALLOW_SKIP:-}" = 1 ] || die "no toolchain for the threaded build (dist/wasm-mt)." \
    "Run scripts/setup.sh (it installs $PTRI_NIGHTLY with rust-src), or as root: apt-get install rustc-web cargo-web rust-web-src lld-22" \
    "(PTRI_ALLOW_SKIP=1 builds only the single-threaded one)"
  say "skipped the threaded build: no toolchain (PTRI_ALLOW_SKIP=1)"
else
  if [ "$mt_route" = nightly ]; then
    CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="$MT_FLAGS" \
      cargo "+$PTRI_NIGHTLY" build --quiet --manifest-path "$CRATES/Cargo.toml" -p ptri-wasm --features threads \
      --target "$TARGET" --profile wasm --target-dir "$WASM_TARGET_DIR-mt" -Z build-std=std,panic_abort
    mt_dir="$WASM_TARGET_DIR-mt"
  else
    RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1 CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="$MT_FLAGS" \
      CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER="$(wasm_linker)" \
      /usr/bin/cargo build --quiet --manifest-path "$CRATES/Cargo.toml" -p ptri-wasm --features threads --target "$TARGET" \
      --profile wasm --target-dir "$WASM_TARGET_DIR-mt-debian" -Z build-std=std,panic_abort
    mt_dir="$WASM_TARGET_DIR-mt-debian"
  fi
  mkdir -p "$MT_OUT"
  "$WBG" --target web --out-dir "$MT_OUT" "$mt_dir/$TARGET/wasm/ptri_wasm.wasm"
  grep -q "shared:true" "$MT_OUT/ptri_wasm.js" || die "the threaded build's glue is single-threaded (no shared memory): the linker arguments did not apply."
  node "$WASM_OPT" -O3 --enable-threads --enable-bulk-memory --enable-mutable-globals "$MT_OUT/ptri_wasm_bg.wasm" -o "$MT_OUT/ptri_wasm_bg.wasm"
  say "built dist/wasm-mt/ptri_wasm.wasm ($mt_route toolchain, threaded, $(wc -c <"$MT_OUT/ptri_wasm_bg.wasm") bytes, $(gzip -9 -c "$MT_OUT/ptri_wasm_bg.wasm" | wc -c) gzipped)"
fi

# the package's facade: TypeScript compiled with its declarations (js/*.ts -> js/*.js + js/*.d.ts),
# type-checked against wasm-bindgen's declarations of the module just built (a packing test's clean
# copy points PTRI_TSC at this checkout's compiler)
TSC="${PTRI_TSC:-$ROOT/node_modules/typescript/bin/tsc}"
[ -f "$TSC" ] || die "the TypeScript compiler is missing." "Run npm ci (scripts/setup.sh does) to install the npm dependencies."
node "$TSC" -p "$ROOT/js" || die "the package's facade (js/*.ts) does not compile."
say "compiled the facade (js/*.ts -> js/*.js, js/*.d.ts)"
