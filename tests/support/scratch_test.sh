#!/bin/bash
# The scratch root of a test process (tests/support/scratch.h): removed at exit when its tests passed, kept when
# PRISM_KEEP_SCRATCH=1 says so, kept and named on stderr when a test failed, unless PRISM_KEEP_SCRATCH=0.
# usage: scratch_test.sh PASSING_TEST_BINARY FAILING_TEST_BINARY WORK_DIR
passing=$1 failing=$2 work=$3
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
fresh() { rm -rf "$work/$1" && mkdir -p "$work/$1" && echo "$work/$1"; }

tmp=$(fresh passed)
TMPDIR=$tmp "$passing" --gtest_filter=Files.AtomicWriteThenRead >/dev/null || fail "the passing test failed"
[ -z "$(ls -A "$tmp")" ] || fail "a passing run left $(ls -A "$tmp")"

tmp=$(fresh kept)
TMPDIR=$tmp PRISM_KEEP_SCRATCH=1 "$passing" --gtest_filter=Files.AtomicWriteThenRead >/dev/null 2>"$work/kept.err" ||
  fail "the passing test failed"
ls "$tmp"/prism-test-*/a.bin >/dev/null 2>&1 || fail "PRISM_KEEP_SCRATCH=1 did not keep the test's file"

tmp=$(fresh failed)
TMPDIR=$tmp "$failing" --gtest_also_run_disabled_tests --gtest_filter=ValidationNet.DISABLED_InvalidCallFailsTheTest \
  >/dev/null 2>"$work/failed.err" && fail "the failing test passed"
root=$(ls -d "$tmp"/prism-test-* 2>/dev/null)
[ -n "$root" ] || fail "a failing run removed its scratch root"
grep -qF "test files kept in $root" "$work/failed.err" || fail "a failing run did not name its kept root"
tmp=$(fresh failed-unkept)
TMPDIR=$tmp PRISM_KEEP_SCRATCH=0 "$failing" --gtest_also_run_disabled_tests \
  --gtest_filter=ValidationNet.DISABLED_InvalidCallFailsTheTest >/dev/null 2>&1 && fail "the failing test passed"
[ -z "$(ls -A "$tmp")" ] || fail "PRISM_KEEP_SCRATCH=0 kept $(ls -A "$tmp") after a failing run"
exit $status
