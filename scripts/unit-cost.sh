#!/usr/bin/env bash
# Instructions per evaluation of each unit with the built-in math (docs/benchmarks.md),
# measured with valgrind's callgrind: 1 and 100 001 evaluations, the difference / 100 000.
# The `none` row is the loop and call overhead that every other row includes.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --release -p eqln-codegen --example unit_cost
bin=target/release/examples/unit_cost
# shellcheck source=scripts/callgrind-count.sh
. scripts/callgrind-count.sh
printf '%-10s %s\n' unit instructions/evaluation
for unit in ${UNITS:-none sin cos exp square gauss div sigmoid sech sin_f32 cos_f32 exp_f32 gauss_f32 div_f32}; do
    one=$(instructions "$bin" "$unit" 1)
    many=$(instructions "$bin" "$unit" 100001)
    printf '%-10s %s\n' "$unit" "$(( (many - one) / 100000 ))"
done
