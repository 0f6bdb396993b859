#!/usr/bin/env bash
# Paired timing of two builds of a lesson on the benchmark scene (BENCHMARKS.md):
#   benches/paired.sh OLD_BINARY NEW_BINARY [RUNS] [extra flags...]
# Runs the two alternately, RUNS times each (default 21), on one thread unless the extra flags
# say otherwise, and prints each one's fastest and median render time (the `seconds` of
# --stats: the render alone, no loading or PNG) and the ratio old/new of both. Alternating
# makes both see the same machine: a noisy neighbour slows both, not one.
set -euo pipefail
old=$1 new=$2 runs=${3:-21}
shift $(( $# < 3 ? $# : 3 ))
cd "$(dirname "$0")/.."
flags=(--scene scenes/bench_whitted.toml --max-depth 4 --width 1024 --height 768
       --threads 1 --quiet --stats --out "${TMPDIR:-/tmp}/paired.png" "$@")
seconds() { "$1" "${flags[@]}" 2>/dev/null | sed -E 's/.*"seconds":([0-9.e-]+).*/\1/'; }
for _ in $(seq "$runs"); do
    echo "old $(seconds "$old")"
    echo "new $(seconds "$new")"
done | awk '
    { t[$1, ++n[$1]] = $2 }
    function stat(k,   i, j, x, m) {
        for (i = 1; i <= n[k]; i++) s[i] = t[k, i]
        for (i = 2; i <= n[k]; i++) { x = s[i]; for (j = i - 1; j > 0 && s[j] > x; j--) s[j + 1] = s[j]; s[j + 1] = x }
        lo[k] = s[1]; med[k] = s[int((n[k] + 1) / 2)]
    }
    END {
        stat("old"); stat("new")
        printf "old: fastest %.4f s, median %.4f s\n", lo["old"], med["old"]
        printf "new: fastest %.4f s, median %.4f s\n", lo["new"], med["new"]
        printf "old/new: %.3f (fastest), %.3f (median), %d runs each\n", lo["old"] / lo["new"], med["old"] / med["new"], n["old"]
    }'
