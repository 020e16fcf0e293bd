# Sourced by scripts/callgrind.sh and scripts/unit-cost.sh: `instructions BIN ARGS...` prints
# the instructions valgrind's callgrind counts for one run of BIN.
instructions() {
    local out
    out=$(mktemp)
    valgrind --tool=callgrind --callgrind-out-file="$out" "$@" >/dev/null 2>&1
    callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ { gsub(",", "", $1); print $1 }'
    rm -f "$out"
}
