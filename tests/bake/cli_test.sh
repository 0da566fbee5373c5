#!/usr/bin/env bash
# prism-bake's command-line contract: cli_test.sh usage|all PRISM_BAKE WORKDIR
#   usage: --help, --version and usage errors (exit 2); no device needed.
#   all:   real bakes on the device (run with PRISM_VALIDATION=1: stderr must never mention validation):
#          outputs and their schema, determinism, KTX2 cube input, --lut-only, bad input (exit 1, ONE stderr line
#          "prism-bake: ..." naming the problem, no output directory and no DIR.tmp-* left), no device, devices.
set -u
mode=$1
tool=$(realpath "$2")
dir=$3
lib=$(cd "$(dirname "$0")/../support" && pwd)/cli_lib.sh
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
tool_name=prism-bake
source "$lib"
studio=/usr/share/blender/datafiles/studiolights/world/studio.exr

# py CODE ARGS...: python3 with the arguments; a non-zero exit is a failure reported by the caller.
py() { python3 -c "$@"; }

# An uncompressed Radiance file of W x H pixels of (1, .5, .25), or of the RGBE bytes PIXEL (printf escapes).
write_hdr() {
  local w=$1 h=$2 file=$3 pixel=${4:-'\x80\x40\x20\x81'}
  {
    printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n' "$h" "$w"
    for ((i = 0; i < w * h; i++)); do printf "$pixel"; done
  } >"$file"
}

usage_checks() {
  run --help
  [ "$rc" -eq 0 ] || fail "--help: exit $rc"
  grep -q -- '--size N' out.txt || fail "--help does not list --size"
  grep -q 'width / 4 rounded to a power of two' out.txt || fail "--help does not give the --size default"
  grep -q -- '--irradiance-size N=32' out.txt || fail "--help does not give the --irradiance-size default"
  grep -q -- '--lut-size N=128' out.txt || fail "--help does not give the --lut-size default"
  grep -q 'rgba16f,rgba32f,rgb9e5,b10g11r11}=rgba16f' out.txt || fail "--help does not list the formats"
  grep -q 'ACCEPTED with a warning' out.txt || fail "--help does not say what happens to non-2:1 input"
  grep -q -- '--list-devices' out.txt || fail "--help does not list --list-devices"
  grep -q -- '--sheen' out.txt && grep -q 'sheen_lut.ktx2' out.txt || fail "--help does not document --sheen"
  run --version
  [ "$rc" -eq 0 ] && grep -q '^prism-bake [0-9]' out.txt || fail "--version: exit $rc: $(cat out.txt)"

  # Usage errors: exit 2, one line.
  expect_error 2 "--out DIR is required" - -- "$studio"
  # Neither given: both named (it had said only "--out DIR is required").
  expect_error 2 "ENV and --out DIR are required: prism-bake ENV --out DIR (or prism-bake --lut-only --out DIR)" - --
  expect_error 2 "--out DIR is required" - -- --lut-only
  expect_error 2 "ENV is required" - -- --out x
  expect_error 2 "--lut-only takes no ENV" - -- "$studio" --lut-only --out x
  for opt in "--size 64" "--irradiance-size 16" "--rotate 90" "--format rgba32f"; do
    # shellcheck disable=SC2086
    expect_error 2 "--lut-only makes no cube: ${opt% *} does not apply" x -- --lut-only --out x $opt
  done
  expect_error 2 "--frobnicate" - -- "$studio" --out x --frobnicate
  expect_error 2 "--format" - -- "$studio" --out x --format rgb8
  expect_error 2 "--size" - -- "$studio" --out x --size lots
  # -1 had been the "not given" value: it baked at the automatic size.
  expect_error 2 "--size -1: must be a power of two from 8 to 4096" - -- "$studio" --out x --size -1
  expect_error 2 "--size 0: must be a power of two from 8 to 4096" - -- "$studio" --out x --size 0
  expect_error 2 "--out: empty value" - -- "$studio" --out ""
  expect_error 2 "ENV: empty value" - -- "" --out x
  expect_error 2 "--preview: empty value" x -- --lut-only --out x --preview ""
  # Numbers too (CLI11 alone read an empty --rotate as 0), in both spellings; and an option name is no value.
  for opt in --size --irradiance-size --lut-size --lut-samples --rotate --format --device; do
    expect_error 2 "$opt: empty value" x -- "$studio" --out x "$opt" ""
    expect_error 2 "$opt: empty value" x -- "$studio" --out x "$opt="
  done
  expect_error 2 "--out: missing value (the next argument is the option --size)" - -- "$studio" --out --size 8
}

all_checks() {
  [ -r "$studio" ] || { echo "missing $studio (Debian blender-data)"; exit 1; }
  # (f) devices
  expect_ok --list-devices
  grep -q 'llvmpipe' out.txt || fail "--list-devices does not list llvmpipe: $(cat out.txt)"
  grep -q '^0: .*\[CPU\] driver .*, Vulkan 1\.3' out.txt || fail "--list-devices line format: $(cat out.txt)"
  expect_ok --list-devices --json
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert any("llvmpipe" in x["name"] and x["type"]=="CPU" and x["suitable"] and x["apiVersion"].startswith("1.3") for x in d), d' out.txt ||
    fail "--list-devices --json: $(cat out.txt)"

  # (a) a full bake with every output
  # (b) below replaces an earlier bake (a LUT-only one with --sheen, and its preview), whole
  expect_ok --lut-only --sheen --out o2 --preview o2/old.png -q
  [ -f o2/sheen_lut.ktx2 ] && [ -f o2/old.png ] || fail "--lut-only --sheen: $(ls o2)"
  expect_ok "$studio" --out o1 --size 64 --preview p1.png --exr --json
  cp out.txt o1.json
  # Every warning line starts with the tool's name (the bad-pixel one had started with "warning:").
  ! grep 'warning' err.txt | grep -v '^prism-bake: warning: ' | grep -q . || fail "a warning without the tool's name: $(cat err.txt)"
  grep -q '^prism-bake: warning: .*studio.exr: [0-9]* bad pixels' err.txt || fail "no bad-pixel warning: $(cat err.txt)"
  for f in ibl.json specular.ktx2 irradiance.ktx2 brdf_lut.ktx2; do [ -s "o1/$f" ] || fail "o1/$f missing"; done
  [ "$(ls o1/exr | wc -l)" -eq $((4 * 6 + 6 + 1)) ] || fail "expected 31 EXR files, got: $(ls o1/exr | wc -l)"
  [ -s o1/exr/specular_m3_f5.exr ] && [ -s o1/exr/irradiance_f0.exr ] && [ -s o1/exr/brdf_lut.exr ] ||
    fail "EXR names: $(ls o1/exr | head)"
  grep -q 'equirect to cube' err.txt && grep -q 'ms wall' err.txt || fail "no human summary: $(cat err.txt)"
  py '
import json, sys
m = json.load(open("o1/ibl.json"))
assert m["version"] == 1, m["version"]
assert m["source"]["file"].endswith("studio.exr") and len(m["source"]["hash"]) == 16, m["source"]
assert (m["source"]["width"], m["source"]["height"]) == (1024, 512)
for k in ("coordinates", "equirect", "cubeFaces", "brdfLut", "sh9"): assert isinstance(m["conventions"][k], str), k
s = m["specular"]
assert s["file"] == "specular.ktx2" and s["format"] == "R16G16B16A16_SFLOAT" and s["size"] == 64, s
assert s["mipCount"] == 4 and len(s["roughness"]) == 4 and s["roughness"][0] == 0 and s["roughness"][-1] == 1
assert len(s["samplesPerMip"]) == 4
i = m["irradiance"]
assert i["file"] == "irradiance.ktx2" and i["size"] == 32 and len(i["sh9"]) == 9
assert all(len(c) == 3 and all(isinstance(x, float) for x in c) for c in i["sh9"])
assert i["sh9"][0][0] > 0
b = m["brdfLut"]
assert b["file"] == "brdf_lut.ktx2" and b["format"] == "R16G16_SFLOAT" and b["size"] == 128, b
assert m["settings"]["format"] == "rgba16f" and m["settings"]["specularSize"] == 64
assert m["timings"]["wallMs"] > 0 and "brdf lut" in m["timings"]["gpuMs"]
j = json.load(open("o1.json"))  # the --json summary on stdout
assert j["size"] == 64 and j["mips"] == 4 and j["out"] == "o1" and j["badPixels"] >= 0, j
# studio.exr has a few bad pixels: the warning is in the --json warnings too (it had been on stderr alone).
assert j["badPixels"] == 0 or any("bad pixels" in w for w in j["warnings"]), j["warnings"]
assert len(j["roughness"]) == 4 and len(j["sh9"]) == 9 and j["wallMs"] > 0 and j["peakRssMb"] > 1
assert j["gpuMs"] and all(v >= 0 for v in j["gpuMs"].values()), j["gpuMs"]
assert "o1/ibl.json" in j["files"] and "o1/specular.ktx2" in j["files"] and "p1.png" in j["files"], j["files"]
assert abs(j["sh9"][0][0] - i["sh9"][0][0]) < 1e-6
# The preview PNG: 6 cells of 64 + 7 gaps of 2 wide; 4 mips + irradiance + LUT rows.
png = open("p1.png", "rb").read()
assert png[:8] == b"\x89PNG\r\n\x1a\n"
w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
assert (w, h) == (6 * 64 + 7 * 2, 6 * 64 + 7 * 2), (w, h)
' || fail "(a) manifest / --json / preview checks"

  # (b) determinism: the same bake again, into an existing directory, gives the same bytes (bar timings).
  expect_ok "$studio" --out o2 --size 64 --preview p2.png --exr --json --quiet
  [ ! -e o2/sheen_lut.ktx2 ] && [ ! -e o2/old.png ] || fail "the old contents of o2 survived the replacement: $(ls o2)"
  [ ! -s err.txt ] || fail "--quiet printed: $(cat err.txt)"
  for f in specular.ktx2 irradiance.ktx2 brdf_lut.ktx2; do cmp -s "o1/$f" "o2/$f" || fail "$f differs between runs"; done
  diff -r o1/exr o2/exr >/dev/null || fail "EXR files differ between runs"
  cmp -s p1.png p2.png || fail "preview differs between runs"
  py '
import json
a, b = json.load(open("o1/ibl.json")), json.load(open("o2/ibl.json"))
a.pop("timings"); b.pop("timings")
assert a == b
' || fail "ibl.json differs between runs (apart from timings)"
  head -c "$(grep -b '"timings"' o1/ibl.json | cut -d: -f1)" o1/ibl.json >a.txt
  head -c "$(grep -b '"timings"' o2/ibl.json | cut -d: -f1)" o2/ibl.json >b.txt
  cmp -s a.txt b.txt || fail "ibl.json bytes before \"timings\" differ between runs"

  # A KTX2 cube as input (the bake's own specular cube), another format and a rotation.
  expect_ok o1/specular.ktx2 --out fromcube --size 32 --format rgb9e5 --rotate 90 --json
  py '
import json
j = json.load(open("out.txt")); m = json.load(open("fromcube/ibl.json"))
assert j["source"]["kind"] == "cube" and j["source"]["width"] == 64, j["source"]
assert m["specular"]["format"] == "E5B9G9R9_UFLOAT_PACK32" and m["specular"]["size"] == 32
assert m["settings"]["rotationDegrees"] == 90 and m["source"]["kind"] == "cube"
' || fail "KTX2 cube input"
  # The rotation is reduced modulo 360 before it becomes a float (the float of 360000090 is 360000096): the same
  # cube and manifest settings as 90.
  expect_ok o1/specular.ktx2 --out fromcube-turns --size 32 --format rgb9e5 --rotate 360000090 -q
  cmp -s fromcube/specular.ktx2 fromcube-turns/specular.ktx2 || fail "--rotate 360000090 baked another cube than 90"
  py 'import json; assert json.load(open("fromcube-turns/ibl.json"))["settings"]["rotationDegrees"] == 90' ||
    fail "--rotate 360000090: $(grep rotationDegrees fromcube-turns/ibl.json)"

  # A 2-D KTX2 texture is no environment: the LUT of a --lut-only bake had been baked as a stretched sky.
  expect_ok --lut-only --out lut2d --lut-size 16 --lut-samples 16 -q
  expect_error 1 "lut2d/brdf_lut.ktx2: is a 2-D KTX2 texture (16x16 R16G16_SFLOAT), not a cube map" bad -- \
    lut2d/brdf_lut.ktx2 --out bad --size 16

  # Non-2:1 input is accepted with one warning line.
  write_hdr 16 16 square.hdr
  expect_ok square.hdr --out square --size 32
  grep -q '^prism-bake: warning: square.hdr: 16x16 is not a 2:1 equirect' err.txt ||
    fail "no non-2:1 warning: $(cat err.txt)"
  [ -s square/ibl.json ] || fail "non-2:1 input: no output"

  # (d) --lut-only needs no ENV.
  expect_ok --lut-only --out lut --lut-size 32 --lut-samples 64 --json
  [ "$(ls lut | tr '\n' ' ')" = "brdf_lut.ktx2 ibl.json " ] || fail "--lut-only wrote: $(ls lut)"
  py '
import json
j = json.load(open("out.txt")); m = json.load(open("lut/ibl.json"))
assert j["lutSize"] == 32 and j["input"] is None and m["source"] is None and m["brdfLut"]["size"] == 32
assert j["format"] is None, j["format"]  # no cube (it had said "rgba16f", a --format it refuses)
assert "specular" not in m and m["settings"]["lutOnly"] is True
' || fail "--lut-only outputs"

  # --sheen: the sheen cube and LUT beside the rest, in the manifest, the --json summary and the GPU stages;
  # byte-identical twice; the files of a bake without --sheen unchanged by it.
  expect_ok "$studio" --out s1 --size 32 --sheen --exr --preview s1/p.png --json
  cp out.txt s1.json
  for f in sheen.ktx2 sheen_lut.ktx2 exr/sheen_m2_f5.exr exr/sheen_lut.exr p.png; do [ -s "s1/$f" ] || fail "--sheen: s1/$f missing"; done
  grep -q 'sheen prefilter' err.txt && grep -q 'sheen lut' err.txt || fail "--sheen: no sheen stages in the summary: $(cat err.txt)"
  py '
import json
m = json.load(open("s1/ibl.json")); j = json.load(open("s1.json"))
s = m["sheen"]
assert m["version"] == 1 and m["settings"]["sheen"] is True
assert s["file"] == "sheen.ktx2" and s["format"] == "R16G16B16A16_SFLOAT" and s["size"] == 32 and s["mipCount"] == 3, s
assert s["roughness"] == m["specular"]["roughness"] and s["alpha"][0] == 0.07 and s["alpha"][-1] == 1, s
l = m["sheenLut"]
assert l["file"] == "sheen_lut.ktx2" and l["format"] == "R16G16_SFLOAT" and l["size"] == 128, l
assert "sheen" in m["conventions"] and "sheenLut" in m["conventions"] and m["exr"]["sheenLut"] == "exr/sheen_lut.exr"
assert "sheen prefilter" in m["timings"]["gpuMs"] and "sheen lut" in j["gpuMs"], j["gpuMs"]
assert j["sheen"]["size"] == 32 and j["sheen"]["mips"] == 3 and j["sheen"]["lutSize"] == 128, j["sheen"]
assert "s1/sheen.ktx2" in j["files"] and "s1/sheen_lut.ktx2" in j["files"], j["files"]
png = open("s1/p.png", "rb").read()
w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
assert (w, h) == (6 * 32 + 7 * 2, 8 * 32 + 9 * 2), (w, h)  # 3 specular + irradiance + 3 sheen + LUT rows
' || fail "--sheen manifest / --json checks"
  expect_ok "$studio" --out s2 --size 32 --sheen --exr --preview s2/p.png --quiet
  for f in sheen.ktx2 sheen_lut.ktx2 specular.ktx2 p.png; do cmp -s "s1/$f" "s2/$f" || fail "--sheen: $f differs between runs"; done
  diff -r s1/exr s2/exr >/dev/null || fail "--sheen: EXR files differ between runs"
  head -c "$(grep -b '"timings"' s1/ibl.json | cut -d: -f1)" s1/ibl.json >a.txt
  head -c "$(grep -b '"timings"' s2/ibl.json | cut -d: -f1)" s2/ibl.json >b.txt
  cmp -s a.txt b.txt || fail "--sheen: ibl.json bytes before \"timings\" differ between runs"
  expect_ok "$studio" --out s0 --size 32 --quiet
  for f in specular.ktx2 irradiance.ktx2 brdf_lut.ktx2; do cmp -s "s0/$f" "s1/$f" || fail "--sheen changed $f"; done
  ! grep -q sheen s0/ibl.json || fail "a bake without --sheen mentions sheen in ibl.json"
  expect_ok --lut-only --sheen --out sl --lut-size 16
  [ "$(ls sl | tr '\n' ' ')" = "brdf_lut.ktx2 ibl.json sheen_lut.ktx2 " ] || fail "--lut-only --sheen wrote: $(ls sl)"

  # (c) bad input: exit 1 (2 for an option value out of range, a usage error as in prism-render), one line
  # naming the problem, nothing left behind.
  : >empty.exr
  head -c 3000 "$studio" >truncated.exr
  echo "this is not an image" >text.hdr
  write_hdr 1 1 tiny.hdr
  # (an 8x4 input: studio.exr's bad-pixel warning would be a second line)
  write_hdr 8 4 small.hdr
  echo x >file.txt
  # A name with an escape sequence and a newline is printed as text (it had reached the terminal raw, in the
  # summary and the warnings).
  odd=$(printf 'w\033[31mred\nx.hdr')
  cp small.hdr "$odd"
  expect_ok "$odd" --out odd --size 8
  ! grep -q $'\033' err.txt || fail "an escape byte reached stderr: $(od -c err.txt | head -3)"
  grep -qF 'w\x1b[31mred x.hdr (8x4' err.txt || fail "the summary does not name the input as text: $(cat err.txt)"
  expect_error 1 "missing.exr" bad -- missing.exr --out bad --size 32
  expect_error 1 "empty.exr: empty file" bad -- empty.exr --out bad --size 32
  expect_error 1 "truncated.exr" bad -- truncated.exr --out bad --size 32
  expect_error 1 "text.hdr" bad -- text.hdr --out bad --size 32
  expect_error 2 "--size 0: must be a power of two" bad -- "$studio" --out bad --size 0
  expect_error 2 "--size 100: must be a power of two" bad -- "$studio" --out bad --size 100
  expect_error 2 "--size 8192: must be a power of two from 8 to 4096" bad -- "$studio" --out bad --size 8192
  expect_error 2 "--irradiance-size 0" bad -- "$studio" --out bad --irradiance-size 0
  expect_error 2 "--lut-size 1:" bad -- --lut-only --out bad --lut-size 1
  expect_error 2 "--lut-samples 0:" bad -- --lut-only --out bad --lut-samples 0
  expect_error 2 "--rotate: not a number of degrees" bad -- "$studio" --out bad --size 32 --rotate nan
  expect_error 2 "--rotate: out of range (a float holds up to 3.4e38 degrees)" bad -- "$studio" --out bad --size 32 \
    --rotate 1e300
  expect_error 1 "tiny.hdr: 1x1 is too small for an environment" bad -- tiny.hdr --out bad --size 32
  expect_error 1 "file.txt is not a directory" "file.txt/sub" -- "$studio" --out file.txt/sub --size 32
  expect_error 1 "parent directory nodir does not exist" nodir/out -- "$studio" --out nodir/out --size 32
  expect_error 1 "file.txt: exists and is not a directory" - -- "$studio" --out file.txt --size 32
  # Any name the file system takes is baked into, and replaced, however long (the temporaries DIR.tmp-PID and
  # DIR.old-PID get a hashed name that fits); a longer one fails before the bake.
  long=$(printf 'b%.0s' $(seq 255))
  expect_ok "$studio" --out "$long" --size 8 -q
  [ -f "$long/ibl.json" ] || fail "--out with a 255-character name: no ibl.json"
  expect_ok "$studio" --out "$long" --size 8 -q
  [ -f "$long/ibl.json" ] || fail "--out with a 255-character name, replaced: no ibl.json"
  rm -rf "$long"
  expect_error 1 "cannot create the output directory in .: File name too long" - -- "$studio" --out "${long}b" --size 8
  [ "$(cat file.txt)" = x ] || fail "a failed bake changed file.txt"
  # DIR is replaced whole, so it must be new, empty or an earlier bake, and must not hold the input: a folder of
  # the user's (or `--out .` beside the HDR) had been wiped, the input with it.
  mkdir -p userdir/sub && echo keep >userdir/sub/notes.txt && cp small.hdr userdir/my.hdr
  expect_error 1 "userdir: exists and is not a bake directory (no ibl.json" - -- userdir/my.hdr --out userdir --size 8
  expect_error 1 "userdir: exists and is not a bake directory" - -- small.hdr --out userdir --size 8
  [ "$(cat userdir/sub/notes.txt)" = keep ] && [ -f userdir/my.hdr ] || fail "a refused bake changed userdir: $(ls -R userdir)"
  mkdir -p emptydir && expect_ok small.hdr --out emptydir --size 8 -q
  # Only a bake directory of this project's, holding only what bakes write, is replaced whole: any ibl.json
  # (even "{}") had let a folder of the user's be wiped, and a note put in an earlier bake went with it.
  mkdir -p fake && echo '{}' >fake/ibl.json && echo precious >fake/data.bin
  expect_error 1 "fake: exists and is not a bake directory (its ibl.json is not a prism manifest" - -- \
    small.hdr --out fake --size 8
  cp -r emptydir noted && echo keep >noted/notes.txt
  expect_error 1 "noted: holds notes.txt, which no bake writes and replacing the directory would delete" - -- \
    small.hdr --out noted --size 8
  rm noted/notes.txt && mkdir -p noted/exr && echo keep >noted/exr/notes.txt
  expect_error 1 "noted: holds exr/notes.txt, which no bake writes" - -- small.hdr --out noted --size 8
  [ "$(cat fake/data.bin)" = precious ] && [ "$(cat noted/exr/notes.txt)" = keep ] ||
    fail "a refused bake changed fake/ or noted/: $(ls -R fake noted)"
  # An 8x8 cube has one mip, roughness 0 only: said, on stderr and in --json's warnings.
  expect_ok small.hdr --out onemip --size 8 --json
  grep -q "^prism-bake: warning: the 8x8 specular cube has one mip (roughness 0): rough materials reflect it as a mirror" err.txt ||
    fail "--size 8: no one-mip warning: $(cat err.txt)"
  py 'import json,sys; assert any("one mip" in w for w in json.load(open("out.txt"))["warnings"])' || fail "--size 8: --json has no one-mip warning"
  # Radiance past the format's largest value saturates in the files: said, with the way out; rgba32f keeps it.
  write_hdr 16 8 bright.hdr '\x80\x80\x80\x95'  # 2^20 in every channel
  expect_ok bright.hdr --out bright --size 16 --json
  grep -q "^prism-bake: warning: texels up to 1\.0[0-9]*e+06 saturate at 65504 in rgba16f: --format rgba32f keeps them" err.txt ||
    fail "a sky of 2^20 in rgba16f: no saturation warning: $(cat err.txt)"
  py 'import json,sys; assert any("saturate at 65504" in w for w in json.load(open("out.txt"))["warnings"])' ||
    fail "a sky of 2^20: --json has no saturation warning"
  expect_ok bright.hdr --out bright --size 16 --format rgba32f -q
  [ ! -s err.txt ] || fail "a sky of 2^20 in rgba32f: $(cat err.txt)"
  cp small.hdr emptydir/inside.hdr
  expect_error 1 "emptydir: holds the input emptydir/inside.hdr" - -- emptydir/inside.hdr --out emptydir --size 8
  expect_error 1 "emptydir/: holds the input" - -- "$dir/emptydir/sub/../inside.hdr" --out emptydir/ --size 8
  [ -f emptydir/inside.hdr ] || fail "a refused bake removed its input"
  # A cube lavapipe cannot hold (its heap is 2 GiB): one line naming the image, no abort, no validation message.
  PRISM_DEVICE=llvmpipe expect_error 1 "small.hdr: out of device memory for 'ibl radiance pyramid' (2.15 GB): try a smaller --size" \
    o4k -- small.hdr --out o4k --size 4096
  ln -s emptydir linkdir
  expect_error 1 "linkdir: is a symbolic link" - -- small.hdr --out linkdir --size 8
  # An old bake that cannot be removed (read-only inside, as another user's): the new one is in place and the
  # leftover is said, not left unmentioned. (Root ignores permissions, so only as another user.)
  if [ "$(id -u)" = 0 ] && command -v setpriv >/dev/null; then
    mkdir -p ro && chmod 777 ro && cp small.hdr ro/
    as_nobody() { setpriv --reuid=65534 --regid=65534 --clear-groups "$tool" "$@"; }
    as_nobody ro/small.hdr --out ro/b --size 8 --exr -q 2>err.txt || fail "bake as nobody: $(cat err.txt)"
    # A DIR the user may not write is refused before the work, as a read-only file is.
    chmod a-w ro/b
    as_nobody ro/small.hdr --out ro/b --size 8 -q 2>err.txt >/dev/null &&
      fail "a read-only bake directory was replaced"
    grep -q "ro/b: cannot replace the existing directory: Permission denied" err.txt ||
      fail "a read-only bake directory: $(cat err.txt)"
    # Its own, writable, with a read-only folder inside: replaced, and the leftover said.
    chmod u+w ro/b
    chmod a-w ro/b/exr
    as_nobody ro/small.hdr --out ro/b --size 8 2>err.txt >/dev/null || fail "rebake as nobody: $(cat err.txt)"
    grep -q "ro/b: the previous bake, moved to ro/b.tmp-[0-9]*, could not be removed" err.txt ||
      fail "an old bake left behind was not reported: $(cat err.txt)"
    [ -f ro/b/ibl.json ] || fail "the rebake as nobody is not in place"
    chmod -R u+w ro && rm -rf ro
  fi
  expect_error 2 "p.jpg: the preview is a PNG" bad -- "$studio" --out bad --size 32 --preview p.jpg
  # A preview in a sub-folder of DIR (replaced with DIR): refused before the bake. It had been written into the
  # old DIR, removed with it, and listed as written.
  expect_error 2 "bad/exr/p.png: a preview inside bad goes directly into it (bad/NAME.png)" bad -- \
    "$studio" --out bad --size 32 --exr --preview bad/exr/p.png
  expect_ok --lut-only --out sub -q --exr
  expect_error 2 "sub/exr/p.png: a preview inside sub goes directly into it" - -- --lut-only --out sub --exr --preview sub/exr/p.png
  [ -f sub/ibl.json ] && [ ! -e sub/exr/p.png ] || fail "a refused sub-folder preview changed the bake: $(ls -R sub)"
  expect_error 1 "PNG is not a high-dynamic-range environment" bad -- p1.png --out bad --size 32

  # (g) interrupted (Ctrl+C, kill, a closed terminal) at any point of a bake that replaces a directory: it is
  # done (exit 0) or killed by the signal (128 + N), never leaves swap.tmp-* or swap.old-* behind, and swap is
  # the old bake or the new one, whole.
  expect_ok "$studio" --out swap -q
  local d sig left killed=0
  # The first delays land in the bake; when:swap.tmp-* sends the signal once the output is being written.
  for d in 0.05 0.2 0.35 0.5 'when:swap.tmp-*' 'when:swap.tmp-*/specular.ktx2' 'when:swap.tmp-*/ibl.json'; do
    for sig in INT TERM HUP; do
      interrupt "$d" "$sig" "$studio" --out swap -q
      case "$rc" in 0) ;; 129|130|143) killed=$((killed + 1)) ;; *) fail "bake, SIG$sig at $d: exit $rc: $(cat err.txt)" ;; esac
      left=$(leftovers 'swap.tmp-*' 'swap.old-*')
      [ -z "$left" ] || fail "bake, SIG$sig at $d: left $left"
      py 'import json, os
json.load(open("swap/ibl.json"))
for f in ("specular.ktx2", "irradiance.ktx2", "brdf_lut.ktx2"):
    assert os.path.getsize("swap/" + f) > 0, f' || fail "bake, SIG$sig at $d: swap is not a whole bake: $(ls swap)"
    done
  done
  [ "$killed" -gt 0 ] || fail "no bake was interrupted (the delays are too long for this machine)"
  echo "interrupted bakes: $killed of 21 killed by the signal, the rest done"
  # A bake killed beyond cleaning up (SIGKILL) leaves DIR.tmp-PID, or DIR.old-PID between its two renames: the
  # next bake of DIR removes those of dead processes once they are a minute old; a fresh one, one of a live
  # process and another DIR's stay.
  local dead
  dead=$(sh -c 'echo $$')
  mkdir -p "swap.tmp-$dead/exr" "swap.old-$dead" "swap.tmp-1" "other.tmp-$dead"
  touch "swap.tmp-$dead/exr/specular.exr"
  touch -d '2 minutes ago' "swap.tmp-$dead" "swap.old-$dead" "swap.tmp-1" "other.tmp-$dead"
  expect_ok --lut-only --out swap -q
  [ ! -e "swap.tmp-$dead" ] && [ ! -e "swap.old-$dead" ] || fail "a killed bake's temporaries stayed: $(ls -d swap.*)"
  [ -d swap.tmp-1 ] && [ -d "other.tmp-$dead" ] || fail "a live process's or another DIR's temporary was removed"
  mkdir "swap.tmp-$dead"
  expect_ok --lut-only --out swap -q
  [ -d "swap.tmp-$dead" ] || fail "a temporary changed within the last minute was removed"
  rm -rf "swap.tmp-$dead" swap.tmp-1 "other.tmp-$dead"

  # (h) outputs through links: a preview that is the input (through a link) is refused before the bake; one
  # that a link (or a linked path) puts inside DIR goes into the new DIR with the rest, not into the old one.
  cp small.hdr envc.hdr
  ln -sf envc.hdr penv.png
  expect_error 1 "penv.png: is the input envc.hdr, which writing the preview would replace" lk -- \
    envc.hdr --out lk --size 8 --preview penv.png
  cmp -s small.hdr envc.hdr || fail "the input was changed by a preview through a link"
  expect_ok --lut-only --out lk -q
  ln -sf lk/prev.png pin.png
  ln -sfn lk lkl
  expect_ok --lut-only --out lk -q --preview pin.png
  [ -s lk/prev.png ] || fail "a preview linked into DIR was lost: $(ls lk)"
  expect_ok --lut-only --out lk -q --preview lkl/prev2.png
  [ -s lk/prev2.png ] || fail "a preview in DIR through a linked path was lost: $(ls lk)"
  # A private bake directory stays private when it is baked again.
  chmod 700 lk
  expect_ok --lut-only --out lk -q
  [ "$(stat -c %a lk)" = 700 ] || fail "a rebake changed DIR's mode 700 to $(stat -c %a lk)"
  # Root re-baking another user's DIR leaves it, and what it holds, that user's (it had become root's).
  if [ "$(id -u)" -eq 0 ]; then
    chown -R 65534:65534 lk
    expect_ok --lut-only --out lk -q
    owners=$(stat -c %u:%g lk lk/* | sort -u)
    [ "$owners" = 65534:65534 ] || fail "a rebake by root changed DIR's owner: $(stat -c '%n %u:%g' lk lk/*)"
  fi
  # An earlier bake this user may not replace is refused before the work, not after it (run as nobody).
  if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null; then
    mkdir -p shared && chmod 1777 shared
    expect_ok --lut-only --out shared/rootbake -q
    setpriv --reuid=65534 --regid=65534 --clear-groups "$tool" --lut-only --out shared/rootbake -q >out.txt 2>err.txt
    rc=$?
    [ "$rc" -eq 1 ] || fail "nobody replacing root's bake in a sticky directory: exit $rc: $(cat err.txt)"
    grep -q "shared/rootbake: cannot replace the existing directory: Permission denied" err.txt ||
      fail "nobody replacing root's bake: $(cat err.txt)"
    [ -z "$(leftovers 'shared/rootbake.tmp-*')" ] || fail "nobody's refused bake left a temporary"
  fi

  # A preview outside DIR is renamed into place after DIR is: a SIGTERM the moment it is replaced finds the new
  # bake in DIR (the preview had gone in first, and such a signal left the old bake beside the new one's preview).
  expect_ok small.hdr --out pvref --size 8 --preview pvref.png -q
  expect_ok --lut-only --out pv --preview pv.png -q
  python3 - "$tool" small.hdr --out pv --size 8 --preview pv.png -q <<'PY' || fail "the preview watcher failed"
import os, signal, subprocess, sys, time
inode = os.stat("pv.png").st_ino
p = subprocess.Popen(sys.argv[1:], preexec_fn=lambda: signal.signal(signal.SIGTERM, signal.SIG_DFL))
while p.poll() is None:
    if os.stat("pv.png").st_ino != inode:
        p.send_signal(signal.SIGTERM)
        break
    time.sleep(0.0002)
p.wait()
PY
  grep -q '"file": *"[^"]*small.hdr"' pv/ibl.json && cmp -s pv.png pvref.png ||
    fail "a bake stopped as its preview was replaced left DIR and the preview apart: $(grep '"file"' pv/ibl.json)"

  # (e) no Vulkan driver: one line that says so, no output.
  VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json \
    expect_error 1 "Vulkan" nodev -- small.hdr --out nodev --size 8
  VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json expect_error 1 "Vulkan" - -- --list-devices
  expect_error 1 "no Vulkan device matches 'no-such-gpu'" nodev -- --lut-only --out nodev --device no-such-gpu
}

case "$mode" in
  usage) usage_checks ;;
  all) all_checks ;;
  *) echo "usage: cli_test.sh usage|all PRISM_BAKE WORKDIR"; exit 2 ;;
esac

if [ "$failures" -ne 0 ]; then
  echo "$failures CLI check(s) failed"
  exit 1
fi
echo "all prism-bake $mode checks passed"
