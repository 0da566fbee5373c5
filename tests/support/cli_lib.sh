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
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

run() {
  "$tool" "$@" >out.txt 2>err.txt
  rc=$?
}

no_validation() {
  if grep -qi validation err.txt; then fail "$*: validation messages: $(grep -i validation err.txt | head -3)"; fi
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
  local lines
  lines=$(wc -l <err.txt)
  [ "$rc" -eq "$code" ] || fail "$*: exit $rc, expected $code: $(cat err.txt)"
  [ "$lines" -eq 1 ] || fail "$*: $lines stderr lines, expected 1: $(cat err.txt)"
  grep -q "^$tool_name: " err.txt || fail "$*: stderr does not start with '$tool_name: ': $(cat err.txt)"
  grep -qF -- "$needle" err.txt || fail "$*: stderr does not name '$needle': $(cat err.txt)"
  [ ! -s out.txt ] || fail "$*: wrote to stdout: $(head -c 200 out.txt)"
  if [ "$output" != - ]; then
    [ ! -e "$output" ] || fail "$*: $output was left behind"
    ! ls -d "$output".tmp* >/dev/null 2>&1 || fail "$*: temporaries left behind: $(ls -d "$output".tmp*)"
  fi
  ! ls -d ./*.tmp* ./*.old-* >/dev/null 2>&1 || fail "$*: temporaries left behind: $(ls -d ./*.tmp* ./*.old-*)"
}
