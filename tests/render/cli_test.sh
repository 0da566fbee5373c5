#!/usr/bin/env bash
# prism-render's command-line contract: cli_test.sh usage|all PRISM_RENDER WORKDIR
#   usage: --help and usage errors (exit 2, one line); no device needed.
#   all:   real renders with the validation layer on (PRISM_VALIDATION=1: stderr must never mention validation):
#          PNG and EXR outputs, --json and --bench schema, CLI overrides, bad input (exit 1, ONE stderr line
#          "prism-render: ..." naming the file and the problem, no output file and no temporary left), no device.
set -u
mode=$1
tool=$(realpath "$2")
dir=$3
src=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
tool_name=prism-render
source "$src/tests/support/cli_lib.sh"
assimp=/usr/share/assimp/models/glTF2

png_size() { python3 -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); assert d[:8]==b'\x89PNG\r\n\x1a\n'; print('%dx%d'%struct.unpack('>II',d[16:24]))" "$1"; }

if [ "$mode" = usage ]; then
  run --help
  [ "$rc" -eq 0 ] || fail "--help: exit $rc"
  for opt in --size --msaa --exposure --tonemap --camera --bench --json --stats -o --window --frames --screenshot \
             --script --shader-dir --no-vsync --wireframe --debug; do
    grep -qF -- "$opt" out.txt || fail "--help does not document $opt"
  done
  # --version as prism-bake's (it had been a usage error, exit 2).
  run --version
  [ "$rc" -eq 0 ] && grep -qx 'prism-render [0-9][0-9.]*' out.txt && [ ! -s err.txt ] ||
    fail "--version: exit $rc: $(cat out.txt err.txt)"
  expect_error 2 "scene is required (see --help)" - --
  [ "$(grep -o "see --help" err.txt | wc -l)" -eq 1 ] || fail "the hint given twice: $(cat err.txt)"
  expect_error 2 "scene is required (see --help)" - -- --json
  expect_error 2 "--nope" - -- --nope x.json
  expect_error 2 "--output: given 2 times (once at most)" - -- x.json -o a.png -o b.png
  expect_error 2 "--bench" - -- x.json --bench 0
  # An empty value (an unset shell variable) is an error, not the option left out.
  expect_error 2 "scene: empty value" - -- ""
  for opt in -o --camera --tonemap --debug --exr-layers --screenshot --script --shader-dir --device; do
    expect_error 2 "$opt" - -- x.json "$opt" ""
  done
  # Sizes and numbers too (--size "" and --exposure "" had rendered the scene's; --msaa "" said "--msaa 0").
  for opt in --size --msaa --exposure --bench --frames --path; do
    expect_error 2 "$opt: empty value" - -- x.json "$opt" ""
    expect_error 2 "$opt: empty value" - -- x.json "$opt="
  done
  # An option's value is never the next option's name ("-o --size" had written a file named --size).
  expect_error 2 "--output: missing value (the next argument is the option --size)" - -- x.json -o --size 10x10
  expect_error 2 "--camera: missing value (the next argument is the option --json)" - -- x.json --camera --json
  echo "usage checks: $failures failures"
  exit $((failures > 0))
fi

scene=$src/renderer/scene/default/default.json

# --- outputs ---
expect_ok "$scene" -o a.png --size 160x90 --msaa 4 -q
[ "$(png_size a.png 2>/dev/null)" = 160x90 ] || fail "a.png: expected 160x90, got $(png_size a.png 2>&1)"
[ ! -s err.txt ] || fail "-q printed: $(cat err.txt)"
# -q hides warnings too (as prism-bake -q), not errors: an unknown key warns without it.
printf '{"models": [], "render": {"width": 16, "height": 16}, "colour": 1}\n' >warn.json
expect_ok warn.json -o w.png
# It starts with the tool's name, as errors do (it had started with "warning:").
grep -q "^prism-render: warning: .*colour" err.txt || fail "no warning for an unknown key: $(cat err.txt)"
expect_ok warn.json -o w.png -q
[ ! -s err.txt ] || fail "-q printed a warning: $(cat err.txt)"
# A render that draws nothing says so (it had been silent, exit 0), and still writes the picture.
printf '{"models": [{"shape": "sphere", "scale": [0, 0, 0]}], "render": {"width": 16, "height": 16}}\n' >zero.json
printf '{"models": [{"shape": "sphere"}], "camera": {"lookAt": {"eye": [0, 0, 3], "target": [0, 0, 6]}},
  "render": {"width": 16, "height": 16}}\n' >away.json
for case in "$assimp/TestNoRootNode/SceneWithoutNodes.gltf:no meshes" warn.json:"no meshes" \
            "zero.json:its one model is scaled to zero" "away.json:no model is in the camera's view"; do
  rm -f nothing.png
  expect_ok "${case%%:*}" -o nothing.png --size 16x16
  grep -qF "prism-render: warning: ${case%%:*}: nothing to draw: ${case#*:}" err.txt ||
    fail "${case%%:*}: no 'nothing to draw' warning: $(cat err.txt)"
  [ "$(png_size nothing.png 2>/dev/null)" = 16x16 ] || fail "${case%%:*}: no 16x16 picture written"
done
expect_ok "$scene" -o w.png --size 16x16
! grep -q "nothing to draw" err.txt || fail "the default scene: 'nothing to draw': $(cat err.txt)"
expect_ok "$scene" -o b.exr --size 96x64 --msaa 1 -q
head -c 4 b.exr | od -An -tx1 | grep -q "76 2f 31 01" || fail "b.exr is not an OpenEXR file"
expect_ok "$scene" -o f.exr --size 96x64 --msaa 1 --exr-float -q
[ "$(stat -c %s f.exr)" -gt "$(stat -c %s b.exr)" ] || fail "--exr-float is not larger than half: $(stat -c %s f.exr) vs $(stat -c %s b.exr)"
expect_ok "$scene" -o layers.exr --size 64x36 --msaa 1 --exr-layers depth,normal,base-color -q
for ch in Z N.X N.Y N.Z albedo.R albedo.G albedo.B; do
  head -c 2000 layers.exr | grep -aq "$ch" || fail "layers.exr has no channel $ch"
done
expect_error 2 "--exr-layers" x.png -- "$scene" -o x.png --exr-layers depth
expect_error 2 "speed" x.exr -- "$scene" -o x.exr --exr-layers depth,speed
expect_ok "$scene" -o m2.png --size 32x32 --msaa 2 -q
# --list-devices needs no scene (it had said "scene is required"), as prism-bake's needs no ENV.
expect_ok --list-devices
grep -q '^0: .*llvmpipe.*\[CPU\]' out.txt || fail "--list-devices: $(cat out.txt)"
expect_ok --list-devices --json
python3 -c 'import json,sys; assert any("llvmpipe" in d["name"] for d in json.load(open(sys.argv[1])))' out.txt ||
  fail "--list-devices --json: $(cat out.txt)"
expect_ok "$assimp/BoxTextured-glTF/BoxTextured.gltf" -o box.png --size 64x64 --tonemap aces --exposure 1 -q
[ "$(png_size box.png 2>/dev/null)" = 64x64 ] || fail "box.png: expected 64x64"
expect_ok "$assimp/cameras/Cameras.gltf" -o cam.png --size 64x48 --camera 1 -q
# Two cameras of one name: --camera takes the first, with a warning (as a scene file's "gltf": NAME does).
python3 - "$assimp/cameras" <<'PY'
import json, os, shutil, sys
d = json.load(open(os.path.join(sys.argv[1], "Cameras.gltf")))
for c in d["cameras"]: c["name"] = "a"
json.dump(d, open("twins.gltf", "w"))
for b in d["buffers"]: shutil.copy(os.path.join(sys.argv[1], b["uri"]), b["uri"])
PY
expect_ok twins.gltf -o twins.png --size 32x32 --camera a
grep -q "warning: --camera a: 2 cameras have this name: using the first, index 0" err.txt ||
  fail "--camera with a name two cameras have: $(cat err.txt)"
# --camera replaces the scene file's camera, which is then not read: a glTF camera it names need not exist.
printf '{"models": [{"gltf": "twins.gltf"}], "camera": {"gltf": "nope"}}' >cam-replaced.json
expect_ok cam-replaced.json -o cam-replaced.png --size 32x32 --camera 1
! grep -q "warning\|nope" err.txt || fail "--camera over a scene camera: $(cat err.txt)"
# A glTF camera's node scale is dropped: mirrored ([-1, 1, 1] had turned the view round to the sky) or uniform, the
# camera renders as the unscaled one.
python3 - "$assimp/cameras" <<'PY'
import json, os, shutil, sys
d = json.load(open(os.path.join(sys.argv[1], "Cameras.gltf")))
for b in d["buffers"]: shutil.copy(os.path.join(sys.argv[1], b["uri"]), b["uri"])
d["nodes"][1]["scale"] = [-1, 1, 1]
d["nodes"][2]["scale"] = [5, 5, 5]
json.dump(d, open("scaled-cams.gltf", "w"))
PY
for c in 0 1; do
  expect_ok "$assimp/cameras/Cameras.gltf" -o cam$c.png --size 32x32 --camera $c -q
  expect_ok scaled-cams.gltf -o scaled-cam$c.png --size 32x32 --camera $c -q
  cmp -s cam$c.png scaled-cam$c.png || fail "glTF camera $c with a scaled node does not render as the unscaled one"
done
# Default output name: SCENE-NAME.png in the current directory.
expect_ok "$assimp/BoxTextured-glTF/BoxTextured.gltf" --size 32x32 -q
# A binary glTF is one by its magic, whatever its name (without .glb it had been read as a scene file's JSON).
cp "$assimp/BoxTextured-glTF-Binary/BoxTextured.glb" boxmodel
expect_ok boxmodel -o boxmodel.png --size 32x32 -q
[ "$(png_size boxmodel.png 2>/dev/null)" = 32x32 ] || fail "boxmodel (a .glb without its extension) did not render"
[ -f BoxTextured.png ] || fail "default output BoxTextured.png not written"

# --- machine-readable output ---
expect_ok "$scene" -o j.png --size 64x36 --json
python3 - out.txt <<'PY' || fail "--json: $(cat out.txt)"
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("output", "width", "height", "frameMs", "passes", "triangles", "drawCalls", "wallMs", "peakRssMb"):
    assert k in j, k
assert j["width"] == 64 and j["height"] == 36, j
assert j["triangles"] > 1000 and j["drawCalls"] >= 26, j
# The default scene at 64x36 is fine for its size on screen: the visibility path (see README, Passes).
assert j["path"] == "visibility", j
assert {"visibility", "shade", "composite", "shadow"} <= set(j["passes"]) and "forward" not in j["passes"], j
PY
for path in forward visibility; do
  expect_ok "$scene" -o j.png --size 64x36 --json --path $path
  python3 - out.txt $path <<'PY' || fail "--path $path: $(cat out.txt)"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["path"] == sys.argv[2], j
assert ("forward" in j["passes"]) == (sys.argv[2] == "forward") and ("shade" in j["passes"]) == (sys.argv[2] != "forward"), j
PY
done
expect_error 2 "--path" sideways.png -- "$scene" -o sideways.png --path sideways
# A --path visibility the frame cannot take (a debug view) says so and renders with the forward pass.
expect_ok "$scene" -o dv.png --size 32x32 --debug normal --path visibility
grep -q "^prism-render: warning: .*--path visibility: .*forward pass" err.txt || fail "no warning for --path visibility with a debug view: $(cat err.txt)"
expect_ok "$scene" -o dv.png --size 32x32 --path visibility
! grep -q -- "--path visibility" err.txt || fail "--path visibility warned where the path was taken: $(cat err.txt)"
expect_ok "$scene" -o k.png --size 64x36 --bench 3 --json
python3 - out.txt <<'PY' || fail "--bench --json: $(cat out.txt)"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["frames"] == 3, j
assert 0 < j["frameMs"]["min"] <= j["frameMs"]["median"], j
# The view and lights do not change: the shadow maps of the warm-up frame are kept (no shadow pass timed).
assert set(j["passes"]) >= {"shade", "composite"} and "shadow" not in j["passes"], j
assert j["shadowFrames"] == 0, j
assert j["wallMs"] > 0 and j["peakRssMb"] > 0, j
PY
# The median of an even count is the mean of the middle two (of 2 frames it had been the larger).
expect_ok "$scene" -o k.png --size 64x36 --bench 2 --json
python3 - out.txt <<'PY' || fail "--bench 2 --json median: $(cat out.txt)"
import json, sys
f = json.load(open(sys.argv[1]))["frameMs"]
assert abs(f["median"] - 0.5 * (f["min"] + f["max"])) < 1e-9, f
PY
# The summary line writes a file name's control bytes as \x1b, as the errors and warnings do.
expect_ok "$scene" -o "esc$(printf '\033')x.png" --size 16x16 --msaa 1
grep -qF 'wrote esc\x1bx.png (16x16)' err.txt && ! grep -q "$(printf '\033')" err.txt ||
  fail "the summary line printed a raw escape byte: $(od -c err.txt | head -3)"
# -1 had been the "not given" value: the scene's samples were used.
expect_error 2 "--msaa -1: expected 1, 2, 4 or 8 (see --help)" m.png -- "$scene" -o m.png --msaa -1
expect_ok "$scene" -o k.png --size 64x36 --bench 3 --json --no-shadow-cache
python3 - out.txt <<'PY' || fail "--bench --json --no-shadow-cache: $(cat out.txt)"
import json, sys
j = json.load(open(sys.argv[1]))
assert set(j["passes"]) >= {"shadow", "shade", "composite"}, j
assert j["shadowFrames"] == 3, j
PY
expect_ok "$scene" -o s.png --size 64x36 --stats
grep -q "shade" err.txt || fail "--stats does not list the shade pass: $(cat err.txt)"
grep -q "visibility path" err.txt || fail "--stats does not name the path: $(cat err.txt)"

# A light direction of any length lights as its direction does ([1e20, -1e20, 0] had overflowed: no light).
printf '{"models": [{"shape": "sphere"}], "environment": {"uniform": 0}, "render": {"width": 32, "height": 32, "msaa": 1},
  "lights": [{"type": "directional", "direction": [1, -1, 0], "intensity": 3}, {"type": "spot", "position": [0, 0, 2],
  "direction": [0, 0, -1], "intensity": 5}]}' > unit-dir.json
sed 's/\[1, -1, 0\]/[1e20, -1e20, 0]/; s/\[0, 0, -1\]/[0, 0, -1e20]/' unit-dir.json > huge-dir.json
expect_ok unit-dir.json -o unit-dir.png -q
expect_ok huge-dir.json -o huge-dir.png -q
cmp -s unit-dir.png huge-dir.png || fail "light directions [1e20, -1e20, 0] and [0, 0, -1e20] do not light as unit ones"

# --- bad input: one line naming the file and the problem, exit 1, no output ---
# render.output of another type is the scene file's error (it had been a usage error, exit 2); -o's stays one.
printf '{"models": [{"shape": "sphere"}], "render": {"width": 32, "height": 32, "output": "x.txt"}}' > ext.json
expect_error 1 "ext.json: /render/output: 'x.txt' must be a .png or .exr file" x.txt -- ext.json
expect_error 2 "x.txt: output must be .png or .exr" x.txt -- "$scene" -o x.txt
printf '{"models": [' > broken.json
expect_error 1 "broken.json" out.png -- broken.json -o out.png
printf '{"lights": [{"type": "directional", "intensity": "bright"}]}' > badtype.json
expect_error 1 "/lights/0/intensity" out.png -- badtype.json -o out.png
expect_error 1 "missing.json" out.png -- missing.json -o out.png
# An image in the scene's place is named as one (it had failed as JSON: "syntax error ... last read: '#'").
world=/usr/share/blender/datafiles/studiolights/world
expect_error 1 "$world/studio.exr: is an EXR image, not a scene file (.json) or a glTF model (.gltf/.glb)" out.png -- \
  "$world/studio.exr" -o out.png
printf '#?RADIANCE\n' >sky.hdr
expect_error 1 "sky.hdr: is an HDR image, not a scene file" out.png -- sky.hdr -o out.png
expect_error 1 "IndexOutOfRange" out.png -- "$assimp/IndexOutOfRange/IndexOutOfRange.gltf" -o out.png
expect_error 1 "BoxTextured.gltf" out.png -- "$assimp/MissingBin/BoxTextured.gltf" -o out.png
# A schema-valid scene whose shapes would fill 23 GB is refused at load, before anything is generated.
printf '{"models": [{"shape": "sphereGrid", "rows": 64, "columns": 64, "segments": 256}]}' > huge-grid.json
expect_error 1 "huge-grid.json: /models/0: this sphereGrid makes 266338304 triangles" out.png -- huge-grid.json -o out.png
# An image as the "ibl" environment is named as one (it had failed as JSON: "invalid JSON: line 1 column 1").
printf '{"environment": {"ibl": "b.exr"}, "render": {"width": 16, "height": 16}}' > iblexr.json
expect_error 1 "b.exr: is an EXR image, not an ibl.json manifest" out.png -- iblexr.json -o out.png
# A cache directory that is a file: the warning names it (it had said that DIR/ibl "does not exist").
: >cachefile
printf '{"environment": {"uniform": 1}, "render": {"width": 16, "height": 16}}' > uniform.json
PRISM_CACHE_DIR=$dir/cachefile expect_ok uniform.json -o out.png
grep -q "cannot write the BRDF LUT cache: .*: $dir/cachefile is a file, not a directory" err.txt ||
  fail "PRISM_CACHE_DIR naming a file: $(cat err.txt)"
rm -f out.png
printf '{"environment": {"hdr": "nope.hdr"}}' > nohdr.json
expect_error 1 "nope.hdr" out.png -- nohdr.json -o out.png
head -c 100 /usr/share/blender/datafiles/studiolights/world/studio.exr > trunc.exr
printf '{"environment": {"hdr": "trunc.exr"}}' > trunc.json
expect_error 1 "trunc.exr" out.png -- trunc.json -o out.png
# A non-2:1 equirect warns, as prism-bake does (a flat 64x8 grey map), baked or from the cache.
python3 -c "import sys; sys.stdout.buffer.write(b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 64\n' + bytes([128, 128, 128, 129]) * 512)" >wide.hdr
printf '{"environment": {"hdr": "wide.hdr"}, "render": {"width": 16, "height": 16}}' > wide.json
for run in --no-cache --cache --cache; do  # baked; then baked or cached; then from the environment cache
  expect_ok wide.json -o wide.png ${run#--cache}
  grep -q "warning: wide.hdr: 64x8 is not a 2:1 equirect; baking it stretched to 2:1" err.txt ||
    fail "no warning for a 64x8 equirect ($run): $(cat err.txt)"
done
# A cache entry without its ibl.json, or a file in its place, is replaced as a broken one: it had been left,
# every later render baking again and warning in prism-bake's words ("exists and is not a bake directory").
for damage in manifest file; do
  rm -rf entry-cache
  PRISM_CACHE_DIR=$dir/entry-cache expect_ok wide.json -o wide.png -q
  entry=$(ls -d entry-cache/ibl/*)
  if [ $damage = manifest ]; then rm "$entry/ibl.json"; else rm -r "$entry" && : >"$entry"; fi
  PRISM_CACHE_DIR=$dir/entry-cache expect_ok wide.json -o wide.png
  grep -q "warning: wide.hdr: broken IBL cache entry ($dir/$entry: .*): baking again" err.txt ||
    fail "a cache entry without its manifest ($damage): $(cat err.txt)"
  PRISM_CACHE_DIR=$dir/entry-cache expect_ok wide.json -o wide.png --stats
  grep -q "environment [0-9]* ms (cached)" err.txt && ! grep -q "broken\|bake directory" err.txt ||
    fail "the cache entry without its manifest ($damage) was not replaced: $(cat out.txt err.txt)"
done
rm -rf entry-cache
# A cache directory this user may not write (root's, run as nobody): the warnings give the permission as the cause
# (they had said that DIR/ibl "does not exist" and "cannot write: No such file or directory").
if [ "$(id -u)" = 0 ] && command -v setpriv >/dev/null; then
  rm -rf rocache nobody && mkdir -p rocache nobody && chmod 755 rocache && chmod 777 nobody
  chmod 755 "$dir" && chmod 644 wide.hdr wide.json
  HOME=$dir/nobody PRISM_CACHE_DIR=$dir/rocache setpriv --reuid=65534 --regid=65534 --clear-groups "$tool" \
    wide.json -o nobody/x.png >out.txt 2>err.txt || fail "render as nobody: $(cat err.txt)"
  grep -q "wide.hdr: cannot write the IBL cache: $dir/rocache/ibl: cannot create the directory: Permission denied" \
    err.txt || fail "an IBL cache nobody may write: $(cat err.txt)"
  grep -q "$dir/rocache/pipelines-.*: cannot write: the directory $dir/rocache is not writable .*: Permission denied" \
    err.txt || fail "a pipeline cache nobody may write: $(cat err.txt)"
  # An entry nobody may read (mode 000): one warning that says so, then a bake without the cache (it had said the
  # entry had no ibl.json, and then that it was no bake directory, on every run).
  rm -rf rocache && mkdir -p rocache && chmod 777 rocache
  PRISM_CACHE_DIR=$dir/rocache expect_ok wide.json -o wide.png -q
  entry=$(ls -d rocache/ibl/*) && chmod 000 "$entry" && chmod 777 rocache/ibl
  HOME=$dir/nobody PRISM_CACHE_DIR=$dir/rocache setpriv --reuid=65534 --regid=65534 --clear-groups "$tool" \
    wide.json -o nobody/y.png >out.txt 2>err.txt || fail "render as nobody with an unreadable entry: $(cat err.txt)"
  grep -q "wide.hdr: cannot read the IBL cache entry $dir/$entry: Permission denied; baking without the cache" err.txt &&
    ! grep -q "ibl.json\|bake directory" err.txt || fail "an IBL cache entry nobody may read: $(cat err.txt)"
  chmod 755 "$entry"
  rm -rf rocache nobody
fi
expect_error 2 "--size" out.png -- "$scene" -o out.png --size 0x10
expect_error 2 "--size" out.png -- "$scene" -o out.png --size 99999x10
# 2^32 + 320: sscanf's %u had wrapped it round to 320.
expect_error 2 "--size 4294967616x240" out.png -- "$scene" -o out.png --size 4294967616x240
expect_error 2 "--size" out.png -- "$scene" -o out.png --size 00000016x16
expect_error 2 "--size" out.png -- "$scene" -o out.png --size 16x
expect_error 2 "--msaa" out.png -- "$scene" -o out.png --msaa 3
expect_error 2 "--output: empty value" default.png -- "$scene" -o ""  # and no default.png written
expect_error 2 "--exposure 1000: expected -64..64 EV" out.png -- "$scene" -o out.png --exposure 1000
expect_error 2 "--tonemap" out.png -- "$scene" -o out.png --tonemap filmic
expect_error 2 "--camera" out.png -- "$scene" -o out.png --camera 7
expect_error 2 "--camera" out.png -- "$scene" -o out.png --camera 99999999999999999999999
expect_error 2 "out.jpg" out.jpg -- "$scene" -o out.jpg
expect_error 1 "no/such/dir" - -- "$scene" -o no/such/dir/x.png
# An output that cannot be made fails before the work: here before the truncated environment is read.
long=$(printf 'a%.0s' $(seq 300))
expect_error 1 "$long.png: cannot write: File name too long" - -- trunc.json -o "$long.png"
# An output that is an input of the render (the model, one of its images, the environment, through a link
# too) is refused before the work, and left as it was; so is a directory, before the render rather than after.
cp -r "$assimp/BoxTextured-glTF" inputs && cp "$assimp/BoxTextured-glTF-Binary/BoxTextured.glb" inputs/box.png
ln -sf BoxTextured0.bin inputs/bin.exr
printf '{"models": [{"gltf": "box.png"}], "environment": {"hdr": "env.exr"}}' > inputs/env.json
cp /usr/share/blender/datafiles/studiolights/world/studio.exr inputs/env.exr
sums=$(md5sum inputs/* 2>/dev/null)
expect_error 1 "inputs/CesiumLogoFlat.png: is the input" - -- inputs/BoxTextured.gltf -o inputs/CesiumLogoFlat.png
expect_error 1 "inputs/box.png: is the input inputs/box.png, which writing the render would replace" - -- \
  inputs/box.png -o inputs/box.png
expect_error 1 "inputs/bin.exr: is the input" - -- inputs/BoxTextured.gltf -o inputs/bin.exr
expect_error 1 "inputs/env.exr: is the input" - -- inputs/env.json -o inputs/env.exr
expect_error 2 "inputs/env.json: output must be .png or .exr" - -- inputs/env.json -o inputs/env.json
expect_error 1 "--screenshot inputs/box.png: is the input" - -- inputs/box.png --window --screenshot inputs/box.png
[ "$(md5sum inputs/* 2>/dev/null)" = "$sums" ] || fail "a refused render changed its inputs"
mkdir -p dir.png
expect_error 1 "dir.png: cannot write: Is a directory" - -- trunc.json -o dir.png
# Images lavapipe cannot hold (its heap is 2 GiB): one line naming the image, no abort, no validation message.
PRISM_DEVICE=llvmpipe expect_error 1 "out of device memory for 'msaa colour' (8.59 GB): try a smaller --size or --msaa" \
  big.png -- "$scene" -o big.png --size 16384x16384 --msaa 4
PRISM_DEVICE=llvmpipe expect_error 1 "out of device memory for 'visibility work lists'" \
  big.png -- "$scene" -o big.png --size 16384x16384 --msaa 1 --path visibility
expect_error 2 "need --window" out.png -- "$scene" -o out.png --frames 3
expect_error 2 "need --window" out.png -- "$scene" -o out.png --screenshot s.png
expect_error 2 "need --window" out.png -- "$scene" -o out.png --no-dynamic-resolution
expect_error 2 "need --window" out.png -- "$scene" -o out.png --frame-target 20
# Checked before a window opens: NaN had passed CLI11's range check and let frames shrink to one pixel.
expect_error 2 "--frame-target: not a finite number: nan" out.png -- "$scene" --window --frame-target nan
expect_error 2 "--frame-target: 0.05: expected 0.1 to 10000" out.png -- "$scene" --window --frame-target 0.05
expect_error 2 "--no-dynamic-resolution excludes --frame-target" out.png -- "$scene" --window --frame-target 5 \
  --no-dynamic-resolution
# Screenshots are PNGs: another extension had been written as PNG bytes under that name (no display needed).
expect_error 2 "--screenshot shot.exr: must be .png" shot.exr -- "$scene" --window --screenshot shot.exr
expect_error 1 "--screenshot $long.png: cannot write: File name too long" - -- "$scene" --window --screenshot "$long.png"
expect_error 1 "--screenshot no/such/dir/s.png: cannot write: No such file or directory" - -- "$scene" --window \
  --screenshot no/such/dir/s.png
expect_error 2 "--exr-float needs an .exr output" out.png -- "$scene" -o out.png --exr-float
# The overlay is drawn over the PNG: with an EXR it had been accepted and changed nothing.
expect_error 2 "--wireframe needs a .png output" out.exr -- "$scene" -o out.exr --wireframe
expect_error 2 "--debug" out.png -- "$scene" -o out.png --debug sepia
# The window's own input errors come before any window opens (no display needed).
printf '[{"frame": 1, "orbt": [1, 2]}]' > bad-script.json
expect_error 1 "bad-script.json: /0/orbt" - -- "$scene" --window --script bad-script.json
expect_error 2 "--shader-dir" - -- "$scene" --window --shader-dir no/such/dir

# --- interrupted (Ctrl+C, kill, a closed terminal): at a time, or once the environment's cache entry or the
# image is being written; killed by the signal (128 + N) or done, never a temporary left (the cache's
# HASH.tmp-*, out.png.tmp.*), out.png absent or whole, and the next run renders from what the cache holds ---
printf '{"environment": {"hdr": "/usr/share/blender/datafiles/studiolights/world/studio.exr"}}' > studio.json
killed=0
for when in 0.2 when:'int-cache/ibl/*.tmp-*' when:'int-cache/ibl/*.tmp-*/specular.ktx2' when:'out.png.tmp.*'; do
  for sig in INT TERM; do
    rm -rf int-cache out.png
    PRISM_CACHE_DIR=$dir/int-cache interrupt "$when" "$sig" studio.json -o out.png --size 64x36 --msaa 1 -q
    # Killed after the rename, the image is there, whole.
    case "$rc" in 0) [ "$(png_size out.png)" = 64x36 ] || fail "SIG$sig at $when: exit 0 without out.png" ;;
                  130|143) killed=$((killed + 1))
                           [ ! -e out.png ] || { [ "$(png_size out.png)" = 64x36 ] && tail -c 8 out.png | od -An -tx1 | grep -q '49 45 4e 44 ae 42 60 82'; } ||
                             fail "SIG$sig at $when: killed, and out.png is not whole" ;;
                  *) fail "SIG$sig at $when: exit $rc: $(cat err.txt)" ;; esac
    left=$(leftovers 'out.png.tmp*' 'int-cache/ibl/*.tmp-*' 'int-cache/*.tmp*')
    [ -z "$left" ] || fail "SIG$sig at $when: left $left"
    PRISM_CACHE_DIR=$dir/int-cache expect_ok studio.json -o out.png --size 64x36 --msaa 1 -q
  done
done
[ "$killed" -gt 0 ] || fail "no render was interrupted"
echo "interrupted renders: $killed of 8 killed by the signal, the rest done"
rm -rf int-cache out.png

# --- no Vulkan driver ---
VK_ICD_FILENAMES=$dir/none.json VK_DRIVER_FILES=$dir/none.json expect_error 1 "Vulkan" out.png -- "$scene" -o out.png

echo "all checks: $failures failures"
exit $((failures > 0))
