# Shared by the command-line contract tests (tests/*/cli_test.sh). Source it after setting
#   tool       the binary under test (absolute path)
#   tool_name  the name its one-line errors start with ("prism-render")
# It provides:
#   fail MSG                 count a failure (the caller exits non-zero when $failures > 0)
#   run ARGS...              the tool with stdout in out.txt, stderr in err.txt; sets rc
#   no_validation ARGS...    fail if stderr mentions the validation layer
#   expect_ok ARGS...        exit 0 and no validation messages
#   expect_error CODE NEEDLE OUTPUT -- ARGS...
#                            exit CODE, exactly one stderr line "TOOL: ..." containing NEEDLE, nothing on stdout,
#                            OUTPUT (unless "-") absent afterwards, and no temporaries (OUTPUT.tmp*, ./*.tmp*,
#                            ./*.old-*) left behind
#   leftovers GLOB...        the paths that match any GLOB, one a line (nothing when none does)
#   interrupt WHEN SIG ARGS...
#                            the tool, sent SIGSIG (INT, TERM, HUP) after WHEN seconds, or with WHEN = when:GLOB
#                            as soon as a path matches GLOB, unless it is done by then; sets rc (0..255, or
#                            128 + the signal's number as a shell reports a kill)
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

run() {
  "$tool" "$@" >out.txt 2>err.txt
  rc=$?
}

no_validation() {
  if grep -qi validation err.txt; then fail "$*: validation messages: $(grep -i validation err.txt | head -3)"; fi
}

leftovers() {
  local g
  for g in "$@"; do compgen -G "$g" || true; done
}

expect_ok() {
  run "$@"
  [ "$rc" -eq 0 ] || fail "$*: exit $rc: $(cat err.txt)"
  no_validation "$@"
}

expect_error() {
  local code=$1 needle=$2 output=$3
  shift 4
  run "$@"
  local lines left
  lines=$(wc -l <err.txt)
  [ "$rc" -eq "$code" ] || fail "$*: exit $rc, expected $code: $(cat err.txt)"
  [ "$lines" -eq 1 ] || fail "$*: $lines stderr lines, expected 1: $(cat err.txt)"
  grep -q "^$tool_name: " err.txt || fail "$*: stderr does not start with '$tool_name: ': $(cat err.txt)"
  grep -qF -- "$needle" err.txt || fail "$*: stderr does not name '$needle': $(cat err.txt)"
  [ ! -s out.txt ] || fail "$*: wrote to stdout: $(head -c 200 out.txt)"
  if [ "$output" != - ]; then
    [ ! -e "$output" ] || fail "$*: $output was left behind"
    left=$(leftovers "$output.tmp*")
    [ -z "$left" ] || fail "$*: temporaries left behind: $left"
  fi
  left=$(leftovers './*.tmp*' './*.old-*')
  [ -z "$left" ] || fail "$*: temporaries left behind: $left"
}

interrupt() {
  local when=$1 sig=$2
  shift 2
  # Python, not `tool &`: a shell without job control starts background jobs with SIGINT ignored.
  python3 -c '
import glob, signal, subprocess, sys, time
when, sig, cmd = sys.argv[1], getattr(signal, "SIG" + sys.argv[2]), sys.argv[3:]
p = subprocess.Popen(cmd)
if when.startswith("when:"):
    while p.poll() is None and not glob.glob(when[5:]):
        time.sleep(0.0005)
    if p.poll() is None:
        p.send_signal(sig)
else:
    try:
        p.wait(timeout=float(when))
    except subprocess.TimeoutExpired:
        p.send_signal(sig)
rc = p.wait()
sys.exit(128 - rc if rc < 0 else rc)' "$when" "$sig" "$tool" "$@" >out.txt 2>err.txt
  rc=$?
}
