#!/bin/bash
# Instructions the CPU runs for one steady-state frame of prism-render on lavapipe, counted by valgrind
# (callgrind): a measure that, unlike a frame's milliseconds, the machine's other load does not move, for
# comparing two builds or two shader folders on a noisy machine. Run to run it repeats to ~0.1 M instructions.
#
#   tests/bench/frame_instructions.sh [--bin PRISM_RENDER] [--shader-dir DIR] [--frames N] SCENE [ARGS...]
#
# ARGS go to prism-render (e.g. --path visibility, --size 640x360). The frame's count is the difference between a
# run of 1 + N timed frames and a run of 1 (each after --bench's warm-up frame), divided by N: what both runs
# share (start-up, loading, pipeline compilation) cancels. lavapipe rasterizes on the calling thread
# (LP_NUM_THREADS=0) so that the count does not depend on how its threads interleave; a first, uncounted run
# fills Mesa's shader cache for the CPU valgrind presents (its features differ from the real CPU's, so a cache
# filled without valgrind is not used), and the runs share a private PRISM_CACHE_DIR, so that a concurrent
# run cannot replace the pipeline cache between them. Takes minutes: a frame runs ~50x slower under valgrind.
# Prints one JSON line: {"scene", "frames", "instructionsPerFrame"}.
set -euo pipefail

here=$(cd "$(dirname "$0")/../.." && pwd)
bin="$here/build/release/bin/prism-render"
frames=2
shader_dir=""
while [[ $# -gt 0 ]]; do
    case "$1" in
        --bin) bin=$2; shift 2 ;;
        --shader-dir) shader_dir=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) break ;;
    esac
done
if [[ $# -lt 1 ]]; then
    echo "frame_instructions.sh: no scene given (see --help)" >&2
    exit 2
fi
scene=$1; shift
command -v valgrind >/dev/null || { echo "frame_instructions.sh: valgrind is not installed (apt install valgrind)" >&2; exit 2; }
[[ -x "$bin" ]] || { echo "frame_instructions.sh: $bin: not an executable" >&2; exit 2; }
[[ "$frames" =~ ^[1-9][0-9]*$ ]] || { echo "frame_instructions.sh: --frames $frames: expected a positive integer" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/prism-frame-instructions.XXXXXX")
trap 'rm -rf "$work"' EXIT
export PRISM_CACHE_DIR="$work/cache" LP_NUM_THREADS=0
[[ -n "$shader_dir" ]] && export PRISM_SHADER_DIR="$shader_dir"

# Instructions of a run of `--bench N` (callgrind's total), or a one-line error with the run's last words.
count() {
    local n=$1; shift
    if ! valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" "$scene" --bench "$n" -q \
            -o "$work/out.png" "$@" >"$work/run.log" 2>&1; then
        echo "frame_instructions.sh: prism-render $scene --bench $n failed: $(grep -v '^==' "$work/run.log" | tail -1)" >&2
        exit 1
    fi
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/run.log"
}

echo "frame_instructions.sh: warming the shader cache under valgrind..." >&2
count 1 "$@" >/dev/null
echo "frame_instructions.sh: counting 1 and $((1 + frames)) frames..." >&2
one=$(count 1 "$@")
more=$(count $((1 + frames)) "$@")
per=$(( (more - one) / frames ))
name=$(printf '%s' "$scene" | sed 's/\\/\\\\/g; s/"/\\"/g')
printf '{"scene": "%s", "frames": %d, "instructionsPerFrame": %d}\n' "$name" "$frames" "$per"
