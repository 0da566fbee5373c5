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
# --version as the other two tools' (it had been a usage error).
expect_ok --version
grep -qx "prism-image [0-9.]*" out.txt || fail "--version: $(cat out.txt err.txt)"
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
# Not an array (layerCount 0): one layer, as convert --layer counts them (info had said 0 layers).
grep -q '"layers": 1' out.txt && grep -q '"array": false' out.txt || fail "info good.ktx2: expected 1 layer, no array: $(cat out.txt)"
expect_ok info good.ktx2
grep -q "^  KTX2 E5B9G9R9_UFLOAT_PACK32: 2 levels, 1 face, 1 layer (statistics" out.txt || fail "info good.ktx2: $(cat out.txt)"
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

# --- info reports the file as it is: every EXR channel, finite values beyond 1e20 ---
# write_exr FILE W H NAME=v,v,... ...: an uncompressed scanline EXR of 32-bit float channels (given in any order;
# stored sorted, as OpenEXR requires), "nan" and "inf" allowed.
write_exr() {
  python3 - "$@" <<'PY'
import struct, sys
path, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
chans = sorted((a.split("=")[0], [float(v) for v in a.split("=")[1].split(",")]) for a in sys.argv[4:])
def attr(name, kind, data): return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data
chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for n, _ in chans) + b"\0"
box = struct.pack("<iiii", 0, 0, w - 1, h - 1)
head = struct.pack("<ii", 20000630, 2) + attr("channels", "chlist", chlist) + attr("compression", "compression", b"\0") \
    + attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box) + attr("lineOrder", "lineOrder", b"\0") \
    + attr("pixelAspectRatio", "float", struct.pack("<f", 1)) + attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) \
    + attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0"
lines = [b"".join(struct.pack("<%df" % w, *v[y * w:(y + 1) * w]) for _, v in chans) for y in range(h)]
offset, table = len(head) + 8 * h, b""
for line in lines: table += struct.pack("<Q", offset); offset += 8 + len(line)
open(path, "wb").write(head + table + b"".join(struct.pack("<ii", y, len(l)) + l for y, l in enumerate(lines)))
PY
}
write_exr bgr.exr 2 1 B=0.25,0.5 G=2,3 R=4,5
expect_ok info bgr.exr
grep -q "^bgr.exr: EXR, 2x1, 3 channels, 32-bit float" out.txt || fail "info bgr.exr: not 3 channels: $(cat out.txt)"
grep -q "^  B: min 0.25 max 0.5 mean 0.375" out.txt || fail "info bgr.exr: B: $(cat out.txt)"
! grep -q "^  A:" out.txt || fail "info bgr.exr: an alpha the file does not hold: $(cat out.txt)"
# A render's EXR with --exr-layers: the layers' channels are there too, with their statistics.
write_exr layers.exr 2 1 R=1,-1 G=1,1 B=1,1 A=1,0.5 Z=3,7 N.X=-1,1 albedo.R=0.5,0.5
expect_ok info layers.exr --json
python3 - out.txt <<'PY' || fail "info --json of a layered EXR: $(cat out.txt)"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["channels"] == 7 and j["channelNames"] == ["R", "G", "B", "A", "N.X", "Z", "albedo.R"], j["channelNames"]
z = j["stats"][5]
assert z["name"] == "Z" and z["min"] == 3 and z["max"] == 7 and z["mean"] == 5, z
# R = -1 (the second pixel) is a bad pixel to a bake, which clamps it, though not a NaN or Inf; N.X = -1 (the
# first) is a normal, which a bake does not read (it had counted).
assert j["stats"][4]["min"] == -1 and j["badPixels"] == 1 and j["nonFinitePixels"] == 0 and j["negativePixels"] == 1, j
PY
expect_ok info layers.exr
grep -q "^  Z: min 3 max 7 mean 5" out.txt || fail "info layers.exr: no Z: $(cat out.txt)"
grep -q "^  albedo.R: min 0.5 max 0.5" out.txt || fail "info layers.exr: no albedo.R: $(cat out.txt)"
# Finite values beyond 1e20 are the file's (an --exr-float render at --exposure 64 holds them): info shows them
# as they are, without a warning, and counts them, as the NaN, the Inf and the negative sample, among the pixels a
# bake would clamp (badPixels, the count of the bake's warning), the NaN and Inf ones apart.
write_exr big.exr 3 1 R=2.7e20,1,nan G=1,inf,1 B=1,1,-2
expect_ok info big.exr --json
[ ! -s err.txt ] || fail "info big.exr warned: $(cat err.txt)"
python3 - out.txt <<'PY' || fail "info --json of values beyond 1e20: $(cat out.txt)"
import json, sys
j = json.load(open(sys.argv[1]))
r, g, b = j["stats"][:3]
assert abs(r["max"] - 2.7e20) < 1e14 and r["nonFinite"] == 1 and r["mean"] > 1e20, r
assert g["max"] == 1 and g["nonFinite"] == 1 and b["min"] == -2, (g, b)
assert j["badPixels"] == 3 and j["nonFinitePixels"] == 2 and j["negativePixels"] == 1, j
PY
expect_ok info big.exr
grep -q "^  bad pixels (NaN/Inf/negative clamped to 0, above 1e20 to 1e20 when a bake or a render reads it): 3" out.txt &&
  grep -q "^  pixels with a NaN or Inf sample: 2" out.txt && grep -q "^  R: min 1 max 2.7e+20" out.txt ||
  fail "info big.exr: $(cat out.txt)"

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

# compare sees the values as stored: a NaN and a negative sample had been clamped to 0 first, and the files were
# "identical"; a NaN against a NaN is equal.
write_exr zero.exr 2 1 R=0,0 G=0,0 B=0,0
write_exr bad.exr 2 1 R=0,nan G=0,0 B=-3,0
expect_error 1 "zero.exr vs bad.exr: PSNR -inf dB < inf dB (max diff inf, 2 of 2 pixels differ)" - -- \
  compare zero.exr bad.exr --min-psnr inf
expect_ok compare bad.exr bad.exr --min-psnr inf
[ "$(cat out.txt)" = "bad.exr vs bad.exr: identical" ] || fail "compare bad.exr bad.exr: $(cat out.txt err.txt)"
# convert keeps them where the output holds them (they had become 0), and clamps them with a warning elsewhere.
for out in kept.exr kept.ktx2; do
  if [ $out = kept.exr ]; then expect_ok convert bad.exr $out --float
  else expect_ok convert bad.exr $out --format R32G32B32A32_SFLOAT; fi
  [ ! -s err.txt ] || fail "convert bad.exr $out warned: $(cat err.txt)"
  expect_ok info $out --json
  python3 -c 'import json, sys; j = json.load(open("out.txt")); assert j["badPixels"] == 2 and j["nonFinitePixels"] == 1 and j["negativePixels"] == 1, j' ||
    fail "convert bad.exr $out did not keep the NaN and the negative sample: $(cat out.txt)"
done
expect_ok convert bad.exr clamped.ktx2 --format B10G11R11_UFLOAT_PACK32
grep -q "bad.exr: 2 bad pixels" err.txt || fail "convert to an unsigned format: no bad-pixel warning: $(cat err.txt)"

# Two KTX2 textures: every level and face is compared (level 0, face 0 alone had been, and cubes differing
# elsewhere were "identical"): two converted mip chains whose last texel differs, so every level differs, level 0
# most.
write_exr m1.exr 4 4 R=$(printf '0.5,%.0s' $(seq 15))0.5 G=$(printf '0,%.0s' $(seq 15))0 B=$(printf '0,%.0s' $(seq 15))0
write_exr m2.exr 4 4 R=$(printf '0.5,%.0s' $(seq 15))0.5 G=$(printf '0,%.0s' $(seq 15))0 B=$(printf '0,%.0s' $(seq 15))0.1
expect_ok convert m1.exr m1.ktx2 --mips
expect_ok convert m2.exr m2.ktx2 --mips
expect_ok compare m1.ktx2 m1.ktx2 --min-psnr inf --json
python3 -c 'import json; j = json.load(open("out.txt")); assert j["images"] == 3 and j["identical"] and j["worst"] is None, j' ||
  fail "compare of a mip chain with itself: $(cat out.txt)"
run compare m1.ktx2 m2.ktx2 --min-psnr inf --json
[ "$rc" -eq 1 ] || fail "compare m1.ktx2 m2.ktx2: exit $rc"
python3 -c 'import json; j = json.load(open("out.txt")); assert j["images"] == 3 and j["pixels"] == 21 and j["differingPixels"] == 3 and j["worst"] == "level 0", j' ||
  fail "compare of two mip chains: $(cat out.txt)"
expect_error 1 "m1.ktx2 vs m1.exr: 3 level(s), 1 layer(s), 1 face(s) vs 1 level(s), 1 layer(s), 1 face(s)" - -- \
  compare m1.ktx2 m1.exr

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
