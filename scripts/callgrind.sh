#!/usr/bin/env bash
# Instructions per call of the generated code (docs/benchmarks.md), measured with valgrind's
# callgrind: each variant runs with 1 and with 100 001 calls, and the difference in executed
# instructions is divided by 100 000.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --release -p eqln-generated --example calls
bin=target/release/examples/calls
# shellcheck source=scripts/callgrind-count.sh
. scripts/callgrind-count.sh
printf '%-6s %-24s %s\n' task variant instructions/call
for task in phi1 phi3; do
    for variant in ${VARIANTS:-network_forward rust_f64_std rust_f64_builtin rust_f32_builtin traj_eval_f64_std traj_eval_f64_builtin traj_eval_f32_builtin}; do
        one=$(instructions "$bin" "$task" "$variant" 1)
        many=$(instructions "$bin" "$task" "$variant" 100001)
        printf '%-6s %-24s %s\n' "$task" "$variant" "$(( (many - one) / 100000 ))"
    done
done
