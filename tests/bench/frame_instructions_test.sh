#!/bin/bash
# The instruction counter's command line (a count itself takes minutes, so none runs here): --help, and every
# bad argument a one-line error and exit 2; with valgrind installed, a scene prism-render refuses is exit 1 with
# prism-render's message.
set -u
tool=$1 bin=$2
fail=0
check() {  # check WANT_RC WANT_TEXT ARGS...: the exit status and a fragment of the output
    local want=$1 text=$2; shift 2
    local out rc
    out=$("$tool" "$@" 2>&1); rc=$?
    if [[ $rc -ne $want || "$out" != *"$text"* ]]; then
        echo "FAIL: $* -> rc $rc (want $want), output: $out (want: $text)"
        fail=1
    fi
}
check 0 "Instructions the CPU runs for one steady-state frame" --help
check 2 "no scene given" --bin "$bin"
check 2 "--frames 0: expected a positive integer" --bin "$bin" --frames 0 scene.json
check 2 "--frames x: expected a positive integer" --bin "$bin" --frames x scene.json
check 2 "/nonexistent/prism-render: not an executable" --bin /nonexistent/prism-render scene.json
if command -v valgrind >/dev/null; then
    check 1 "/nonexistent/scene.json: No such file or directory" --bin "$bin" /nonexistent/scene.json
fi
[[ $fail -eq 0 ]] && echo "frame_instructions.sh: all checks passed"
exit $fail
