#!/usr/bin/env bash
# Builds the explorer as a static web page into web/dist/ (README: "Open it in a browser").
#
# Picks what the machine has:
#   1. rustup with the wasm32-unknown-unknown target (`rustup target add wasm32-unknown-unknown`);
#   2. else Debian's rustc-web + rust-web-src + lld (`apt-get install rustc-web rust-web-src lld`):
#      the standard library built from source (-Z build-std under RUSTC_BOOTSTRAP=1), wasm-ld.
# Then wasm-bindgen (the version in Cargo.lock: `cargo install wasm-bindgen-cli --version X`)
# writes the JavaScript glue, and the finite-element tables of the paper preset are built natively
# (`gearscope stiffness`, the compliance cache format with its key and checksum) and shipped in
# web/dist/tables/, so that the page's first run does not build them.
#
# Environment: GEARSCOPE_WEB_OUT (default web/dist), CARGO_TARGET_DIR (default target),
# GEARSCOPE_WEB_TABLES=0 to ship no tables (the browser builds them), GEARSCOPE_BIN=PATH to build
# the tables with an existing native gearscope instead of `cargo build --release`.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${GEARSCOPE_WEB_OUT:-web/dist}
target_dir=${CARGO_TARGET_DIR:-target}
wasm_target=wasm32-unknown-unknown
features=(--no-default-features --features web)
# getrandom (the GUI stack's hashers) uses the browser's crypto.getRandomValues.
rustflags='--cfg getrandom_backend="wasm_js"'

say() { echo "web.sh: $*"; }
fail() { echo "web.sh: $*" >&2; exit 1; }

echo "== the wasm module"
if command -v rustup >/dev/null && rustup target list --installed 2>/dev/null | grep -qx "$wasm_target"; then
  say "rustup's $wasm_target target"
  CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="$rustflags" CARGO_PROFILE_RELEASE_DEBUG=false \
    cargo rustc --release --target "$wasm_target" --lib "${features[@]}" --crate-type cdylib
elif [ -x /usr/bin/rustc ] && [ -d /usr/lib/rustlib/src/rust/library ] && command -v wasm-ld >/dev/null; then
  say "Debian's rustc-web ($(/usr/bin/rustc --version)), the standard library built from source"
  RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 \
    CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="-C linker=wasm-ld $rustflags" \
    CARGO_PROFILE_RELEASE_DEBUG=false \
    cargo rustc --release --target "$wasm_target" --lib "${features[@]}" --crate-type cdylib \
      -Z build-std=std,panic_abort
else
  fail "no wasm32 toolchain: run \`rustup target add $wasm_target\`, or on Debian/Ubuntu \`apt-get install rustc-web rust-web-src lld\`"
fi
wasm="$target_dir/$wasm_target/release/gearscope.wasm"
[ -f "$wasm" ] || fail "the build wrote no $wasm"

echo "== wasm-bindgen"
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
command -v wasm-bindgen >/dev/null \
  || fail "no wasm-bindgen: \`cargo install wasm-bindgen-cli --version $want\`"
have=$(wasm-bindgen --version | awk '{ print $2 }')
[ "$have" = "$want" ] \
  || fail "wasm-bindgen $have, but Cargo.lock has $want: \`cargo install wasm-bindgen-cli --version $want\`"
rm -rf "$out"
mkdir -p "$out"
wasm-bindgen --target web --no-typescript --out-dir "$out" "$wasm"
if command -v wasm-opt >/dev/null; then
  say "wasm-opt -O2 (binaryen)"
  wasm-opt -O2 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
    "$out/gearscope_bg.wasm" -o "$out/gearscope_bg.wasm.opt" && mv "$out/gearscope_bg.wasm.opt" "$out/gearscope_bg.wasm"
fi
cp web/index.html web/worker.js "$out/"

echo "== the paper preset's finite-element tables"
mkdir -p "$out/tables"
if [ "${GEARSCOPE_WEB_TABLES:-1}" != 0 ]; then
  bin=${GEARSCOPE_BIN:-}
  if [ -z "$bin" ]; then
    cargo build -q --release --no-default-features --bin gearscope
    bin="$target_dir/release/gearscope"
  fi
  "$bin" stiffness --steps 2 --cache-dir "$out/tables" >/dev/null
fi
(cd "$out/tables" && python3 -c 'import json, glob; print(json.dumps({"files": sorted(glob.glob("flex-*.bin"))}))' > manifest.json)

echo "== $out"
for f in "$out"/gearscope_bg.wasm "$out"/gearscope.js "$out"/tables/*.bin; do
  [ -f "$f" ] || continue
  printf '%-48s %10d bytes raw %10d gzip -9\n' "$f" "$(stat -c %s "$f")" "$(gzip -9 -c "$f" | wc -c)"
done
say "serve it with: python3 -m http.server 8080 --bind 127.0.0.1 --directory $out  (then open http://127.0.0.1:8080/)"
