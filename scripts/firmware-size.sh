#!/usr/bin/env bash
# Code size of the Cortex-M4F firmware example (docs/benchmarks.md): `.text` of the whole image
# built with no model, with the f32/built-in variants only, the f64/built-in variants only, and
# both; and the bytes of the generated functions themselves (the out-of-line wrappers and the
# helpers the compiler kept out of line), from readelf's symbol table.
set -euo pipefail
cd "$(dirname "$0")/../examples/firmware"
elf=target/thumbv7em-none-eabihf/release/eqln-firmware
printf '%-22s %12s %22s\n' build ".text bytes" "generated functions"
for features in "none:--no-default-features" "f32:--no-default-features --features f32" \
    "f64:--no-default-features --features f64" "f32+f64:"; do
    name=${features%%:*}
    # shellcheck disable=SC2086
    cargo build --quiet --release ${features#*:} 2>/dev/null
    text=$(readelf -SW "$elf" | awk '$3 == ".text" || $2 == ".text" { for (i = 1; i <= NF; i++) if ($i == ".text") print $(i + 4) }')
    generated=$(readelf -sW "$elf" | awk '$4 == "FUNC" && $8 ~ /eqln_(firmware|generated)/ && $8 !~ /cortex_m_rt_main|_motions/ { s += $3 } END { print s + 0 }')
    printf '%-22s %12d %22d\n' "$name" "$((16#$text))" "$generated"
done
cargo build --quiet --release
