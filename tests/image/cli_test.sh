#!/usr/bin/env bash
# prism-image's command-line contract: cli_test.sh PRISM_IMAGE WORKDIR
#   errors -> exit 1, exactly one stderr line "prism-image: ..." naming the file, no output file left behind;
#   usage errors -> exit 2; good conversions -> exit 0 and a readable output.
set -u
tool=$1
dir=$2
lib=$(cd "$(dirname "$0")/../support" && pwd)/cli_lib.sh
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
tool_name=prism-image
source "$lib"

# --- Inputs, made here (nothing binary is committed) ---
: >empty.png
echo "this is not an image" >text.exr
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n' >huge.hdr
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 2\n\x80\x40\x20\x81' >truncated.hdr
printf '\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0' >truncated.png
# KTX2 header claiming 1073741824 x 4.
printf '\xabKTX 20\xbb\r\n\x1a\n\x61\0\0\0\x02\0\0\0\0\0\0\x40\x04\0\0\0' >huge.ktx2
head -c 200 /dev/zero >>huge.ktx2
# A good 2x2 flat RGBE image: (1, .5, .25) (2, 2, 2) / (0, 0, 0) (255, 0, 0).
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n\x80\x40\x20\x81\x80\x80\x80\x82\0\0\0\0\xff\0\0\x88' >good.hdr

# --- Errors ---
expect_error 1 missing.exr out.png -- convert missing.exr out.png
expect_error 1 empty.png out.exr -- convert empty.png out.exr
expect_error 1 text.exr out.png -- convert text.exr out.png
expect_error 1 "huge.hdr: absurd image size 100000x100000" out.png -- convert huge.hdr out.png
expect_error 1 truncated.hdr out.exr -- convert truncated.hdr out.exr
expect_error 1 "truncated.png: truncated PNG header" out.exr -- convert truncated.png out.exr
expect_error 1 "huge.ktx2: absurd image size 1073741824x4" - -- info huge.ktx2
expect_error 1 empty.png - -- info empty.png --json
expect_error 1 out.bmp out.bmp -- convert good.hdr out.bmp
expect_error 1 "no_such_dir/out.png" no_such_dir/out.png -- convert good.hdr no_such_dir/out.png
expect_error 1 "R8_UNORM" out.ktx2 -- convert good.hdr out.ktx2 --format R8_UNORM
# An existing output is not damaged by a failed conversion.
echo keep >kept.png
expect_error 1 missing.hdr - -- convert missing.hdr kept.png
[ "$(cat kept.png)" = keep ] || fail "a failed conversion changed an existing output"

# --- Usage errors ---
expect_error 2 "prism-image" - --
expect_error 2 "prism-image" - -- frobnicate x
expect_error 2 "prism-image" - -- convert only_one_arg
expect_error 2 "prism-image" - -- convert good.hdr out.png --bits 12
"$tool" --help >out.txt 2>err.txt || fail "--help: exit $?"
grep -q convert out.txt || fail "--help does not mention convert"

# --- Good runs ---
expect_ok info good.hdr
grep -q "2x2" out.txt || fail "info good.hdr: no size in: $(cat out.txt)"
expect_ok info good.hdr --json
grep -q '"width": 2' out.txt || fail "info --json: no width in: $(cat out.txt)"
grep -q '"badPixels": 0' out.txt || fail "info --json: no badPixels in: $(cat out.txt)"
grep -q '"max": 255' out.txt || fail "info --json: max of R should be 255: $(cat out.txt)"
expect_ok convert good.hdr good.exr --float
expect_ok convert good.exr good16.png --bits 16
expect_ok convert good.hdr good.ktx2 --format E5B9G9R9_UFLOAT_PACK32 --mips
expect_ok info good.ktx2 --json
grep -q '"levels": 2' out.txt || fail "info good.ktx2: expected 2 levels: $(cat out.txt)"
grep -q '"vkFormat": "E5B9G9R9_UFLOAT_PACK32"' out.txt || fail "info good.ktx2: format missing: $(cat out.txt)"
expect_ok convert good.ktx2 back.hdr
expect_ok info back.hdr --json
grep -q '"max": 255' out.txt || fail "hdr -> ktx2 -> hdr lost the 255: $(cat out.txt)"
expect_ok convert good16.png good.png --srgb
expect_ok info good.png
! ls ./*.tmp.* >/dev/null 2>&1 || fail "temporary files left behind"

if [ "$failures" -ne 0 ]; then
  echo "$failures CLI check(s) failed"
  exit 1
fi
echo "all CLI checks passed"
