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
# Its first row alone (2x1), for size mismatches.
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n\x80\x40\x20\x81\x80\x80\x80\x82' >row.hdr

# --- Errors ---
expect_error 1 missing.exr out.png -- convert missing.exr out.png
expect_error 1 empty.png out.exr -- convert empty.png out.exr
expect_error 1 text.exr out.png -- convert text.exr out.png
expect_error 1 "huge.hdr: absurd image size 100000x100000" out.png -- convert huge.hdr out.png
expect_error 1 truncated.hdr out.exr -- convert truncated.hdr out.exr
expect_error 1 "truncated.png: truncated PNG header" out.exr -- convert truncated.png out.exr
expect_error 1 "huge.ktx2: absurd image size 1073741824x4" - -- info huge.ktx2
expect_error 1 empty.png - -- info empty.png --json
expect_error 2 out.bmp out.bmp -- convert good.hdr out.bmp
expect_error 1 "no_such_dir/out.png" no_such_dir/out.png -- convert good.hdr no_such_dir/out.png
expect_error 2 "R8_UNORM" out.ktx2 -- convert good.hdr out.ktx2 --format R8_UNORM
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
grep -q compare out.txt || fail "--help does not mention compare"
grep -q "^Usage: prism-image \[OPTIONS\] SUBCOMMAND" out.txt || fail "--help names the tool by the path it was run as: $(cat out.txt)"
"$tool" compare --help >out.txt 2>err.txt || fail "compare --help: exit $?"
grep -q "default 40" out.txt || fail "compare --help does not document the default --min-psnr: $(cat out.txt)"
expect_error 2 "prism-image" - -- compare good.hdr
expect_error 2 "OUT: empty value" - -- convert good.hdr ""
expect_error 2 "FILE: empty value" - -- info ""
expect_error 2 "--diff: empty value" - -- compare good.hdr good.hdr --diff ""
# Every value option of every command (an empty --bits had been read as 0, an empty --format as none given).
expect_error 2 "--bits: empty value" - -- convert good.hdr e.png --bits ""
# An option of another output type is an error, not dropped.
expect_error 2 "--bits is for .png outputs, not e.exr" e.exr -- convert good.hdr e.exr --bits 16
expect_error 2 "--format is for .ktx2 outputs, not e.png" e.png -- convert good.hdr e.png --format R8G8B8A8_UNORM
expect_error 2 "--mips is for .ktx2 outputs" e.png -- convert good.hdr e.png --mips
expect_error 2 "--float is for .exr outputs" e.hdr -- convert good.hdr e.hdr --float
expect_error 2 "--format: empty value" - -- convert good.hdr e.ktx2 --format ""
expect_error 2 "--min-psnr: empty value" - -- compare good.hdr good.hdr --min-psnr=
expect_error 2 "--bits: missing value (the next argument is the option --format)" - -- convert good.hdr e.png --bits --format x
expect_error 2 "abc" - -- compare good.hdr good.hdr --min-psnr abc
expect_error 2 "nan" - -- compare good.hdr good.hdr --min-psnr nan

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
grep -q "^prism-image: warning: good.ktx2 holds 2 level(s), 1 layer(s) and 1 face(s): converting level 0" err.txt ||
  fail "convert of a mip chain did not say which level it wrote: $(cat err.txt)"
# --level / --layer / --face pick an image of a KTX2 input; level 1 of the 2x2 is its 1x1 box average.
expect_ok convert good.ktx2 level1.exr --level 1
[ ! -s err.txt ] || fail "convert --level 1 warned: $(cat err.txt)"
expect_ok info level1.exr --json
grep -q '"width": 1' out.txt && grep -q '"height": 1' out.txt || fail "--level 1 is not 1x1: $(cat out.txt)"
expect_error 1 "good.ktx2: level 2 is out of range (the texture has 2 levels)" l.exr -- convert good.ktx2 l.exr --level 2
expect_error 1 "good.ktx2: face 1 is out of range (the texture has 1 face)" l.exr -- convert good.ktx2 l.exr --face 1
expect_error 1 "good.ktx2: layer 1 is out of range (the texture has 1 layer)" l.exr -- convert good.ktx2 l.exr --layer 1
expect_error 2 "--face is for KTX2 inputs, not good.hdr" l.exr -- convert good.hdr l.exr --face 0
expect_ok info back.hdr --json
grep -q '"max": 255' out.txt || fail "hdr -> ktx2 -> hdr lost the 255: $(cat out.txt)"
expect_ok convert good16.png good.png --srgb
expect_ok info good.png

# --- compare ---
# a.png: good.hdr clamped to [0,1] as 8-bit codes, (255 128 64) (255 255 255) / (0 0 0) (255 0 0); b.png the same
# sRGB-encoded, which changes only the first pixel's G and B: 128 -> 188, 64 -> 137. Over the 12 samples:
# MSE = (60^2 + 73^2) / 12 = 744.08, PSNR = 10 log10(255^2 / 744.08) = 19.4 dB, max diff 73/255 = 0.2863.
expect_ok convert good.hdr a.png
expect_ok convert good.hdr b.png --srgb
expect_ok compare a.png a.png
[ "$(cat out.txt)" = "a.png vs a.png: identical" ] || fail "compare a.png a.png: $(cat out.txt)"
[ ! -s err.txt ] || fail "compare a.png a.png: wrote to stderr: $(cat err.txt)"
# RGB .hdr against RGBA .exr of the same pixels: compared as RGBA, identical.
expect_ok compare good.hdr good.exr --min-psnr inf
grep -q identical out.txt || fail "compare good.hdr good.exr: $(cat out.txt)"
expect_error 1 "a.png vs b.png: PSNR 19.4 dB < 40.0 dB" - -- compare a.png b.png
expect_error 1 "PSNR 19.4 dB < 30.0 dB" - -- compare a.png b.png --min-psnr 30
expect_ok compare a.png b.png --min-psnr 19
[ "$(cat out.txt)" = "a.png vs b.png: PSNR 19.4 dB, max diff 0.2863, 1 of 4 pixels differ" ] ||
  fail "compare a.png b.png --min-psnr 19: $(cat out.txt)"
expect_ok compare a.png b.png --json --min-psnr 19
for field in '"psnr": 19.41' '"maxAbs": 0.286' '"meanAbs": 0.043' '"differingPixels": 1' '"pixels": 4' \
  '"identical": false' '"pass": true'; do
  grep -qF "$field" out.txt || fail "compare --json: no $field in: $(cat out.txt)"
done
expect_ok compare a.png a.png --json
for field in '"psnr": null' '"maxAbs": 0.0' '"differingPixels": 0' '"identical": true'; do
  grep -qF "$field" out.txt || fail "compare --json (identical): no $field in: $(cat out.txt)"
done
# A failed check with --json: the JSON on stdout, still one stderr line and exit 1.
run compare a.png b.png --json
[ "$rc" -eq 1 ] || fail "compare a.png b.png --json: exit $rc, expected 1"
grep -qF '"pass": false' out.txt || fail "compare a.png b.png --json: no \"pass\": false in: $(cat out.txt)"
[ "$(wc -l <err.txt)" -eq 1 ] || fail "compare a.png b.png --json: expected one stderr line: $(cat err.txt)"
# --diff: written whether or not the check passes; |difference| x 8, so the first pixel's G and B saturate.
expect_ok compare a.png b.png --min-psnr 19 --diff d.png
expect_ok info d.png --json
grep -q '"width": 2' out.txt || fail "compare --diff: d.png is not 2x2: $(cat out.txt)"
grep -q '"channels": 4' out.txt || fail "compare --diff: d.png is not RGBA: $(cat out.txt)"
grep -q '"mean": 0.25' out.txt || fail "compare --diff: d.png's G/B means should be 0.25: $(cat out.txt)"
rm -f d.png
run compare a.png b.png --diff d.png
[ "$rc" -eq 1 ] && [ -s d.png ] || fail "a failed compare did not write its --diff (exit $rc)"
expect_error 2 d.bmp d.bmp -- compare a.png b.png --diff d.bmp
expect_error 1 no_such_dir/d.png no_such_dir/d.png -- compare a.png a.png --diff no_such_dir/d.png
# Mismatched and unreadable inputs: nothing written.
expect_error 1 "a.png vs row.hdr: size 2x2 vs 2x1" size.png -- compare a.png row.hdr --diff size.png
expect_error 1 missing.png size.png -- compare missing.png a.png --diff size.png
expect_error 1 missing.png - -- compare a.png missing.png
expect_error 1 text.exr - -- compare a.png text.exr

# An output that is an input (itself, through a link or a hard link) is refused and the input kept.
cp a.png keep.png
ln -sf keep.png keep-link.exr
ln -f keep.png keep-hard.exr
for out in keep.png keep-link.exr keep-hard.exr; do
  expect_error 1 "$out: is the input keep.png, which writing it would replace" - -- convert keep.png "$out"
done
ln -sf keep.png keep-link.png
expect_error 1 "keep-link.png: is the input keep.png, which writing it would replace" - -- \
  compare a.png keep.png --diff keep-link.png
cmp -s a.png keep.png || fail "an input was replaced by its own conversion or diff"
# A FIFO (or a device) named as the output is refused, not replaced by a regular file.
mkfifo fifo.png
expect_error 1 "fifo.png: cannot write: not a regular file (a device, FIFO or socket)" - -- convert a.png fifo.png
[ -p fifo.png ] || fail "the FIFO was replaced"

! ls ./*.tmp.* >/dev/null 2>&1 || fail "temporary files left behind"

if [ "$failures" -ne 0 ]; then
  echo "$failures CLI check(s) failed"
  exit 1
fi
echo "all CLI checks passed"
