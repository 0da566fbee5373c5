#!/usr/bin/env bash
# prism-render --window under Xvfb with lavapipe and the validation layer on (PRISM_VALIDATION=1: stderr must
# never mention validation; the layer also reports objects left alive at exit, e.g. leaked swapchains).
#   window_test.sh CASE PRISM_RENDER PRISM_IMAGE WORKDIR
# Cases:
#   scripted    orbit, zoom, pan, arcball, resize (also to 1x1 and back), a debug view, the projection toggle;
#               each screenshot must match the headless render of the scene file saved at the same frame, and
#               the window's presented pixels equal the screenshot with the panel hidden (H)
#   hot-reload  a copy of shaders/ is broken, then fixed with a visible change while the window runs: the broken
#               shader's error is reported (file:line), the last good pipelines keep rendering, the fix shows
#   reload-checks  shader edits that compile but that the renderer cannot feed, made while the window runs
#               with the wireframe on: a push-constant block larger than the pipeline's, a descriptor binding
#               the renderer does not bind (wireframe.frag), a vertex output moved off the location its fragment
#               stage reads (composite.vert); each is refused with a one-line error naming the file and the
#               last good pipelines keep rendering (the same pixels, no validation message), and the fixes
#               show; a broken shader of a pipeline not in use (another sample count's shade pass) is refused
#               too; at start, headless and in a window, such a shader fails the run with exit 1 and one line;
#               a debug view whose shader is broken says so once, on stderr and in the panel
#   scene-reload  breaking the scene file (reported; the last good scene stays), editing it (exposure,
#               background), then replacing its HDR while the window runs: each reload shows in the next
#               screenshot, which matches the headless render of the file as edited; breaking the HDR is
#               reported on stderr and in the panel's status (--json "status"), and the last good images stay
#   panel       clicks on the panel's widgets by label: the wireframe checkbox, the Lights section, the light's
#               shadows checkbox, drags on the light's azimuth and intensity fields, then the tone mapper combo and its
#               "agx" entry, the same combo again in the next frame, an MSAA pick saved in the next frame, a
#               debug view and back to "none", then events timed in the frames after a click (each in its
#               own frame: the script waits while a click runs); each screenshot equals the headless
#               render of the scene saved then (with --wireframe), the saved light has no shadows and has turned
#               about +Y at its elevation, the save has the picked MSAA; an unknown widget fails the run
#   cameras     C cycles through a model's glTF cameras (each screenshot equals the headless --camera N render, and
#               the headless render of its save, unmoved, then after P and F),
#               R after an orbit returns to the starting view; fly forward moves the eye along the view, mouse
#               look turns it about the eye, and the result equals the headless render of the saved scene
#   drop        a glTF model and an EXR environment dropped on the window replace the scene's models (the scene
#               file's lights stay) and environment; two models dropped
#               together are both the scene's; each screenshot matches the headless render of the saved scene;
#               the dropped EXR is watched (editing it re-bakes it), the scene's own is no longer
#   minimize    under a window manager (twm) the window is iconified and restored: nothing is drawn meanwhile,
#               and the frames after it are the frames before it
#   no-display  without DISPLAY/WAYLAND_DISPLAY --window fails with one clear line; headless still works; the
#               headless image's options (-o, --bench, --exr-layers, --exr-float, --stats) are refused with it
#   script-outputs  a script's writes that cannot be made (onto the scene's own inputs, into a missing folder,
#               a zoom whose cursor is off the window, a click on the hidden panel,
#               a widget outside the window) fail the run with exit 1 and leave the inputs as they were; file
#               names with control bytes are escaped; --frames ending a script early is reported; a two-frame
#               --json run has its passes timed
#   moving-edges  the moving frames as Xvfb shows them (its screen file): after the exposure drops mid-orbit
#               the window is black to its last column and row (no texel of an older frame scaled in)
#   dynamic-resolution  a moving view renders smaller than the window when its frames miss --frame-target
#               (--json scaledFrames, smallestScale) with coarser spheres (movingTriangles) and one sample per
#               pixel (movingMsaa); script screenshots and captures, F12 during the motion and the
#               still view after it are full size and equal the headless render of the scene saved then;
#               --no-dynamic-resolution renders every frame full size
#   reload-camera  editing the scene file (its exposure) keeps the view the user moved to, also after a Ctrl+S
#               saved the view before; the scene file and its HDR rewritten in the same poll reload both, and a broken HDR is reported; the command line's
#               overrides (--exposure, --tonemap, --msaa, --camera) apply to a reload too, and with --camera an
#               edit keeps the moved view
set -u
case_name=$1
tool=$2
image_tool=$3
work=$4
tool_name=prism-render
source "$(dirname "$0")/../support/cli_lib.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
src=$(cd "$(dirname "$0")/../.." && pwd)
scene=$src/renderer/scene/default/default.json
# xvfb COMMAND...: COMMAND with a display of its own, an Xvfb server started for it and stopped after it; its
# exit status is COMMAND's. Not xvfb-run: two of those started together (ctest -j2) failed now and then in
# their own clean-up (exit 5, "problem while cleaning up temporary directory") after a client that exited 1.
# -displayfd has the server pick a free display and say which once it accepts connections.
xvfb() {
  local numfile server display rc
  numfile=$(mktemp "$work/xvfb.XXXXXX")
  # XVFB_FBDIR: the server keeps its screen in that folder's Xvfb_screen0 (XWD), which a test can read.
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp ${XVFB_FBDIR:+-fbdir "$XVFB_FBDIR"} 3>"$numfile" 2>"$numfile.log" &
  server=$!
  for _ in $(seq 200); do
    [ -s "$numfile" ] && break
    sleep 0.05
  done
  display=$(head -n 1 "$numfile")
  if [ -z "$display" ]; then
    echo "Xvfb did not start: $(cat "$numfile.log")" >&2
    kill "$server" 2>/dev/null
    rm -f "$numfile" "$numfile.log"
    return 125
  fi
  DISPLAY=:$display "$@"
  rc=$?
  kill "$server" 2>/dev/null
  wait "$server" 2>/dev/null
  rm -f "$numfile" "$numfile.log"
  return $rc
}

# window_run WHAT ARGS...: prism-render ARGS under Xvfb (stdout in out.txt, stderr in err.txt); it must exit 0
# without validation messages.
window_run() {
  local what=$1
  shift
  xvfb "$tool" "$@" >out.txt 2>err.txt
  rc=$?
  [ "$rc" -eq 0 ] || fail "$what: exit $rc: $(tail -5 err.txt)"
  no_validation "$what"
}
# scene_status REGEX WHAT: the panel's scene status in the last --json run's out.txt matches REGEX whole (Python re).
scene_status() {
  python3 -c '
import json, re, sys
s = json.load(open(sys.argv[1]))["status"]["scene"]
assert re.fullmatch(sys.argv[2], s), s' out.txt "$1" || fail "$2: $(cat out.txt)"
}
# background_done WHAT: waits for the window run in the background ($pid), which must have exited 0 without
# validation messages.
background_done() {
  wait "$pid"
  rc=$?
  [ "$rc" -eq 0 ] || fail "$1: exit $rc: $(tail -5 err.txt)"
  no_validation "$1"
}
# wait_for FILE: until the window run in the background ($pid) has written FILE (at most 2 minutes); fails when
# the run ended without it.
wait_for() {
  for _ in $(seq 600); do
    [ -s "$1" ] && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.2
  done
  return 1
}
# same A B: A and B are the same pixels (the README: a screenshot is the headless render of the saved scene, bit for
# bit; a 40 dB tolerance had hidden a save that moved the sun by an ulp).
same() {
  "$image_tool" compare "$1" "$2" --min-psnr inf >cmp.txt 2>&1 || fail "$1 vs $2: $(cat cmp.txt)"
}
# headless SCENE OUT [ARGS...]: the headless render of a saved scene.
headless() {
  local s=$1 out=$2
  shift 2
  "$tool" "$s" -o "$out" -q "$@" 2>head-err.txt || fail "headless $s: $(cat head-err.txt)"
}
# The image's size as WxH, and its info as one line (prism-image info --json is indented).
info_line() { "$image_tool" info --json "$1" | tr -d ' \n'; }
size_of() { info_line "$1" | sed -E 's/.*"height":([0-9]+).*"width":([0-9]+).*/\2x\1/'; }

case $case_name in
scripted)
  cat >script.json <<'JSON'
[{"frame": 2, "orbit": [60, 15]},
 {"frame": 3, "zoom": 2, "cursor": [200, 80]},
 {"frame": 4, "pan": [10, -5]},
 {"frame": 6, "screenshot": "a.png"}, {"frame": 6, "save": "a.json"}, {"frame": 6, "capture": "win-a.png"},
 {"frame": 7, "key": "H"}, {"frame": 7, "screenshot": "a2.png"}, {"frame": 7, "capture": "win-a2.png"},
 {"frame": 8, "key": "H"},
 {"frame": 8, "resize": [256, 144]},
 {"frame": 8, "arcball": [[100, 70], [140, 60]]},
 {"frame": 9, "debug": "normal"},
 {"frame": 11, "screenshot": "b.png"}, {"frame": 11, "save": "b.json"},
 {"frame": 12, "debug": "none"},
 {"frame": 12, "resize": [1, 1]},
 {"frame": 14, "resize": [320, 180]},
 {"frame": 15, "key": "P"},
 {"frame": 17, "screenshot": "c.png"}, {"frame": 17, "save": "c.json"},
 {"frame": 18, "key": "Escape"}]
JSON
  window_run "scripted run" "$scene" --window --size 320x180 --script script.json --json
  for f in a b c; do [ -s $f.png ] && [ -s $f.json ] || fail "scripted run: $f.png / $f.json not written"; done
  grep -q '"frames":18' out.txt || fail "scripted run: --json does not report 18 frames (Escape closes before the 19th): $(cat out.txt)"
  python3 -c '
import json, sys
t = open(sys.argv[1]).read()
j = json.loads(t[t.index("{"):t.rindex("}") + 1])
f = j["frameMs"]
assert 0 < f["min"] <= f["median"] <= f["max"], f
p = j["passes"]
assert "blit + panel" in p and "composite" in p and all(v >= 0 for v in p.values()), p
assert abs(j["gpuMs"] - sum(p.values())) < 1e-6 * max(1.0, j["gpuMs"]), j
assert j["presentMode"] != "fifo (vsync)" or j["unscaledMs"] == 0, j' out.txt ||
    fail "scripted run: --json frameMs is not min <= median <= max, or passes lack the window's blit + panel, or gpuMs is not their sum, or unscaledMs is not 0 under vsync: $(cat out.txt)"
  # A frame whose inputs are those of the last rendered one shows that image again: 9 frames change the view
  # or the size (0, 2, 3, 4, 8, 9, 12, 14, 15), a resize may take one more; the rest (H, nothing) do not render.
  python3 -c '
import json, sys
t = open(sys.argv[1]).read()
j = json.loads(t[t.index("{"):t.rindex("}") + 1])
assert 9 <= j["renderedFrames"] <= 13, j["renderedFrames"]' out.txt ||
    fail "scripted run: renderedFrames is not 9..13 of 18: $(cat out.txt)"
  [ "$(size_of a.png)" = 320x180 ] || fail "a.png is $(size_of a.png), expected 320x180"
  [ "$(size_of b.png)" = 256x144 ] || fail "b.png is $(size_of b.png), expected 256x144 (after the resize)"
  [ "$(size_of c.png)" = 320x180 ] || fail "c.png is $(size_of c.png), expected 320x180 (after 1x1 and back)"
  grep -q '"orthographic"' c.json || fail "c.json: the P key did not switch to an orthographic camera"
  headless a.json ha.png && same a.png ha.png
  # What the window shows: the screenshot's pixels, exactly, once the panel is hidden (H); with the panel, more.
  "$image_tool" compare win-a2.png a2.png --min-psnr inf >cmp.txt 2>&1 || fail "the window does not show the rendered image: $(cat cmp.txt)"
  if "$image_tool" compare win-a.png a.png --min-psnr inf >/dev/null 2>&1; then fail "the panel is not drawn over the window"; fi
  headless b.json hb.png --debug normal && same b.png hb.png
  headless c.json hc.png && same c.png hc.png
  # A still view renders once; an orbit every frame renders every frame.
  window_run "a still view" "$scene" --window --size 160x90 --frames 12 --json
  grep -q '"renderedFrames":1,' out.txt || fail "a still view rendered more than once: $(cat out.txt)"
  python3 -c 'import json; print(json.dumps([{"frame": f, "orbit": [5, 0]} for f in range(1, 12)]))' >orbit.json
  window_run "an orbit every frame" "$scene" --window --size 160x90 --frames 12 --script orbit.json --json
  grep -q '"renderedFrames":12,' out.txt || fail "an orbit every frame skipped frames: $(cat out.txt)"
  # The input moved the camera: the first screenshot is not the scene file's own view.
  headless "$scene" h0.png --size 320x180
  if "$image_tool" compare a.png h0.png --min-psnr 40 >/dev/null 2>&1; then fail "orbit/zoom/pan left the view unchanged"; fi
  ;;
hot-reload)
  cp -r "$src/shaders" sh
  cat >script.json <<'JSON'
[{"frame": 3, "screenshot": "s0.png"},
 {"frame": 4, "waitReload": 120}, {"frame": 5, "screenshot": "s1.png"},
 {"frame": 6, "waitReload": 120}, {"frame": 7, "screenshot": "s2.png"},
 {"frame": 8, "quit": true}]
JSON
  xvfb "$tool" "$scene" --window --size 320x180 --script script.json --shader-dir sh --json >out.txt 2>err.txt &
  pid=$!
  wait_for s0.png || fail "hot reload: s0.png never written: $(tail -3 err.txt)"
  comp=sh/render/composite.glsl
  cp $comp orig.glsl
  # Edits replace the file in one rename, as editors do, so the watcher never sees half a file.
  { cat orig.glsl; echo "this is not GLSL"; } >edit.tmp && mv edit.tmp $comp
  wait_for s1.png || fail "hot reload: s1.png never written after the broken edit: $(tail -3 err.txt)"
  # The fix: the same shader with the red channel zeroed, a change the screenshot must show.
  sed 's/outLdr = vec4(toneMap(straight, toneMapper()), a);/outLdr = vec4(0.0, toneMap(straight, toneMapper()).gb, a);/' \
    orig.glsl >edit.tmp
  grep -q 'vec4(0.0, toneMap' edit.tmp || fail "hot reload: the test's edit no longer matches composite.glsl"
  mv edit.tmp $comp
  background_done "hot reload run"
  grep -q "composite.glsl:[0-9]*: error" err.txt || fail "hot reload: no file:line compile error reported: $(cat err.txt)"
  grep -q "shaders reloaded in" err.txt || fail "hot reload: no successful reload reported: $(cat err.txt)"
  grep -q '"hotReloadMs":\[[0-9.]*\]' out.txt || fail "hot reload: --json hotReloadMs: $(cat out.txt)"
  # The broken shader changed nothing on screen; the fixed one zeroes red everywhere.
  "$image_tool" compare s0.png s1.png --min-psnr 1000 >/dev/null 2>&1 || fail "hot reload: the broken shader changed the image"
  info_line s2.png >info.txt
  grep -qE '"stats":\[\{"max":0(\.0)?,' info.txt || fail "hot reload: red is not zero after the fix: $(cat info.txt)"
  if "$image_tool" compare s0.png s2.png --min-psnr 40 >/dev/null 2>&1; then fail "hot reload: the fix is not visible"; fi
  # --shader-dir is used from the first frame, not only for later edits: a new run starts red-free, and one
  # started with the broken shader fails as PRISM_SHADER_DIR would.
  window_run "start from --shader-dir" "$scene" --window --size 320x180 --frames 3 --screenshot s3.png --shader-dir sh
  info_line s3.png >info.txt
  grep -qE '"stats":\[\{"max":0(\.0)?,' info.txt || fail "--shader-dir: the first frames used other shaders: $(cat info.txt)"
  { cat orig.glsl; echo "this is not GLSL"; } >$comp
  xvfb "$tool" "$scene" --window --size 320x180 --frames 3 --shader-dir sh >out.txt 2>err.txt
  rc=$?
  [ "$rc" -eq 1 ] || fail "a broken shader in --shader-dir at start: exit $rc, expected 1"
  grep -q "composite.glsl:[0-9]*: error" err.txt || fail "a broken shader at start: no file:line error: $(cat err.txt)"
  ;;
reload-checks)
  cp -r "$src/shaders" sh
  wire=sh/render/wireframe.frag
  compv=sh/render/composite.vert
  cp $wire wire.orig
  cp $compv compv.orig
  cat >script.json <<'JSON'
[{"frame": 1, "key": "L"}, {"frame": 3, "screenshot": "s0.png"},
 {"frame": 4, "waitReload": 120}, {"frame": 5, "screenshot": "s1.png"},
 {"frame": 6, "waitReload": 120}, {"frame": 7, "screenshot": "s2.png"},
 {"frame": 8, "waitReload": 120}, {"frame": 9, "screenshot": "s3.png"},
 {"frame": 10, "waitReload": 120}, {"frame": 11, "screenshot": "s4.png"},
 {"frame": 12, "waitReload": 120}, {"frame": 13, "screenshot": "s5.png"},
 {"frame": 14, "waitReload": 120}, {"frame": 15, "screenshot": "s6.png"},
 {"frame": 16, "waitReload": 120}, {"frame": 17, "screenshot": "s7.png"},
 {"frame": 18, "quit": true}]
JSON
  xvfb "$tool" "$scene" --window --size 320x180 --script script.json --shader-dir sh >out.txt 2>err.txt &
  pid=$!
  wait_for s0.png || fail "reload checks: s0.png never written: $(tail -3 err.txt)"
  # edit FILE NEXT: an edit that waits for the screenshot NEXT (the frame after the reload it causes).
  edit() { mv edit.tmp "$1" && { wait_for "$2" || fail "reload checks: $2 never written: $(tail -3 err.txt)"; }; }
  cat >edit.tmp <<'GLSL'
#version 460
layout(push_constant) uniform P { vec4 a[64]; } pc;
layout(location = 0) out vec4 outColor;
void main() { outColor = pc.a[63]; }
GLSL
  edit $wire s1.png
  cat >edit.tmp <<'GLSL'
#version 460
layout(set = 0, binding = 13) uniform sampler2D extra;
layout(location = 0) out vec4 outColor;
void main() { outColor = vec4(1.0, 0.55, 0.1, 0.7) * texture(extra, vec2(0.5)); }
GLSL
  edit $wire s2.png
  # The fix, with a visible change: a green wireframe.
  sed 's/vec4(1.0, 0.55, 0.1, 0.7)/vec4(0.0, 1.0, 0.0, 1.0)/' wire.orig >edit.tmp
  grep -q 'vec4(0.0, 1.0, 0.0, 1.0)' edit.tmp || fail "reload checks: the test's edit no longer matches wireframe.frag"
  edit $wire s3.png
  sed 's/layout(location = 0) out vec3 outSky;/layout(location = 3) out vec3 outSky;/' compv.orig >edit.tmp
  grep -q 'location = 3) out vec3 outSky' edit.tmp || fail "reload checks: the test's edit no longer matches composite.vert"
  edit $compv s4.png
  cp compv.orig edit.tmp
  edit $compv s5.png
  # A shader of a pipeline not in use (the shade pass of one sample, a 4x MSAA window's other count, which an
  # MSAA pick would use) is compiled by a reload too: its error is the reload's (it had been "reloaded").
  shade1=sh/render/shade_1.comp
  cp $shade1 shade1.orig
  { cat shade1.orig; echo "this is not GLSL"; } >edit.tmp
  edit $shade1 s6.png
  cp shade1.orig edit.tmp
  edit $shade1 s7.png
  background_done "reload checks run"
  expect_refused() {  # WHAT PATTERN: one reload refused with an error matching PATTERN
    grep -qE "shader reload failed, keeping the last good pipelines: [^ ]*$2" err.txt ||
      fail "reload checks: $1 not refused with a clear error: $(cat err.txt)"
  }
  expect_refused "the push-constant block" \
    "sh/render/wireframe\.frag: the push-constant block ends at byte 1024; the wireframe pipeline pushes 128 bytes$"
  expect_refused "the binding" \
    "sh/render/wireframe\.frag: 'extra' \(combined image sampler\) at set 0 binding 13 is not bound by the wireframe pipeline"
  expect_refused "the stage interface" \
    "sh/render/composite[a-z_]*\.frag: input location 0 vec3 'inSky' is not an output of [^ ]*sh/render/composite\.vert \(its outputs: location 3 vec3 'outSky'\)$"
  expect_refused "the shader of a pipeline not in use" "sh/render/shade_1\.comp:[0-9]+: error"
  [ "$(grep -c "shaders reloaded in" err.txt)" -eq 3 ] || fail "reload checks: expected 3 successful reloads: $(cat err.txt)"
  "$image_tool" compare s5.png s6.png --min-psnr inf >/dev/null 2>&1 || fail "reload checks: the shade_1.comp edit changed the image"
  # Refused edits changed nothing on screen; the fixes show.
  "$image_tool" compare s0.png s1.png --min-psnr inf >/dev/null 2>&1 || fail "reload checks: the push-constant edit changed the image"
  "$image_tool" compare s0.png s2.png --min-psnr inf >/dev/null 2>&1 || fail "reload checks: the binding edit changed the image"
  if "$image_tool" compare s0.png s3.png --min-psnr 40 >/dev/null 2>&1; then fail "reload checks: the green wireframe does not show"; fi
  "$image_tool" compare s3.png s4.png --min-psnr inf >/dev/null 2>&1 || fail "reload checks: the composite.vert edit changed the image"
  "$image_tool" compare s3.png s5.png --min-psnr inf >/dev/null 2>&1 || fail "reload checks: composite.vert restored is not the image before"
  # At start such a shader fails the run: headless (PRISM_SHADER_DIR) and in a window (--shader-dir).
  cat >$wire <<'GLSL'
#version 460
layout(push_constant) uniform P { vec4 a[64]; } pc;
layout(location = 0) out vec4 outColor;
void main() { outColor = pc.a[63]; }
GLSL
  PRISM_SHADER_DIR=sh "$tool" "$scene" -o x.png --size 320x180 --wireframe -q >out.txt 2>err.txt
  rc=$?
  [ "$rc" -eq 1 ] || fail "headless start with the push-constant edit: exit $rc, expected 1: $(cat err.txt)"
  [ "$(wc -l <err.txt)" -eq 1 ] && grep -q "^prism-render: [^ ]*sh/render/wireframe\.frag: the push-constant block" err.txt ||
    fail "headless start with the push-constant edit: not one line naming the file: $(cat err.txt)"
  no_validation "headless start with the push-constant edit"
  cp wire.orig $wire
  sed 's/layout(location = 0) out vec3 outSky;/layout(location = 3) out vec3 outSky;/' compv.orig >$compv
  xvfb "$tool" "$scene" --window --size 320x180 --frames 3 --shader-dir sh >out.txt 2>err.txt
  rc=$?
  [ "$rc" -eq 1 ] || fail "window start with the composite.vert edit: exit $rc, expected 1: $(cat err.txt)"
  [ "$(wc -l <err.txt)" -eq 1 ] && grep -q "^prism-render: .*sh/render/composite\.vert" err.txt ||
    fail "window start with the composite.vert edit: not one line naming the file: $(cat err.txt)"
  no_validation "window start with the composite.vert edit"
  # A view switched on whose shader in --shader-dir is broken (made on first use, so the start succeeds):
  # the frame goes without it, and the panel and stderr say so once (the plain image had shown, unexplained,
  # and the shader had been compiled again every frame).
  cp compv.orig $compv
  debugfs=sh/render/forward_debug.frag
  cp $debugfs debugfs.orig
  { cat debugfs.orig; echo "this is not GLSL"; } >$debugfs
  printf '[{"frame": 1, "debug": "normal"}, {"frame": 6, "quit": true}]' >debug.json
  window_run "a broken debug view" "$scene" --window --size 160x90 --shader-dir sh --script debug.json --json
  [ "$(grep -c "debug views and wireframe unavailable: [^ ]*sh/render/forward_debug\.frag:[0-9]*: error" err.txt)" -eq 1 ] ||
    fail "a broken debug view: not reported once on stderr: $(cat err.txt)"
  python3 -c '
import json, re, sys
s = json.load(open(sys.argv[1]))["status"]
assert s["shaderError"] and re.match(r"debug views and wireframe unavailable: \S*sh/render/forward_debug\.frag:\d+: error", s["shaders"]), s' out.txt ||
    fail "a broken debug view: the panel does not say so: $(cat out.txt)"
  cp debugfs.orig $debugfs
  ;;
scene-reload)
  world=/usr/share/blender/datafiles/studiolights/world
  cp $world/studio.exr env.exr
  write_scene() {  # EV BACKGROUND: the scene file, replaced in one rename
    cat >scene.tmp <<JSON
{"models": [{"shape": "sphereGrid", "rows": 2, "columns": 3}],
 "environment": {"hdr": "env.exr", "background": $2},
 "render": {"width": 320, "height": 180, "exposure": $1}}
JSON
    mv scene.tmp scene.json
  }
  write_scene 0 '"skybox"'
  cat >script.json <<'JSON'
[{"frame": 3, "screenshot": "r0.png"},
 {"frame": 4, "waitReload": 120}, {"frame": 5, "screenshot": "rb.png"},
 {"frame": 6, "waitReload": 120}, {"frame": 8, "screenshot": "r1.png"},
 {"frame": 9, "waitReload": 120}, {"frame": 11, "screenshot": "r2.png"},
 {"frame": 11, "waitReload": 120}, {"frame": 12, "screenshot": "r3.png"},
 {"frame": 13, "quit": true}]
JSON
  xvfb "$tool" scene.json --window --script script.json --json >out.txt 2>err.txt &
  pid=$!
  wait_for r0.png || fail "scene reload: r0.png never written: $(tail -3 err.txt)"
  headless scene.json h0.png
  # A broken edit: reported, and the last good scene stays on screen.
  printf '{"models": [' >scene.tmp && mv scene.tmp scene.json
  wait_for rb.png || fail "scene reload: rb.png never written after the broken edit: $(tail -3 err.txt)"
  write_scene 1.5 '[0.2, 0.3, 0.5]'
  wait_for r1.png || fail "scene reload: r1.png never written after the scene edit: $(tail -3 err.txt)"
  headless scene.json h1.png
  cp $world/forest.exr env.tmp && mv env.tmp env.exr
  wait_for r2.png || fail "scene reload: r2.png never written after the new HDR: $(tail -3 err.txt)"
  headless scene.json h2.png
  # The HDR broken alone: reported on stderr and in the panel's status, the last good images stay.
  echo "not an exr" >env.tmp && mv env.tmp env.exr
  background_done "scene reload run"
  same r3.png r2.png
  grep -q "environment reload failed, keeping the last one: .*env.exr" err.txt ||
    fail "scene reload: the broken HDR was not reported: $(cat err.txt)"
  scene_status 'environment reload failed, keeping the last one: .*env\.exr.*' \
    "scene reload: the panel does not show the broken HDR"
  same r0.png h0.png
  "$image_tool" compare rb.png r0.png --min-psnr inf >/dev/null 2>&1 || fail "a broken scene file changed the image"
  grep -q "scene reload failed, keeping the last good scene: .*scene.json" err.txt ||
    fail "scene reload: the broken edit was not reported: $(cat err.txt)"
  same r1.png h1.png
  same r2.png h2.png
  if "$image_tool" compare r0.png r1.png --min-psnr 40 >/dev/null 2>&1; then fail "the scene edit did not show"; fi
  if "$image_tool" compare r1.png r2.png --min-psnr 40 >/dev/null 2>&1; then fail "the new HDR did not show"; fi
  grep -q "reloaded .*scene.json" err.txt || fail "scene reload: not reported: $(cat err.txt)"
  grep -q "reloaded .*env.exr" err.txt || fail "environment reload: not reported: $(cat err.txt)"
  ;;
panel)
  cat >script.json <<'JSON'
[{"frame": 3, "click": "wireframe overlay (L)"}, {"frame": 4, "screenshot": "p1.png"}, {"frame": 4, "save": "p1.json"},
 {"frame": 5, "click": "Lights"}, {"frame": 6, "click": "light 0/shadows"},
 {"frame": 7, "screenshot": "p2.png"}, {"frame": 7, "save": "p2.json"},
 {"frame": 8, "drag": {"widget": "light 0/azimuth, elevation", "at": [0.15, 0.5], "delta": [40, 0]}},
 {"frame": 9, "screenshot": "p3.png"}, {"frame": 9, "save": "p3.json"},
 {"frame": 9, "drag": {"widget": "light 0/intensity", "at": [0.05, 0.5], "delta": [150, 0]}},
 {"frame": 10, "click": "tone mapper"}, {"frame": 11, "click": "tone mapper/agx"},
 {"frame": 12, "screenshot": "p4.png"}, {"frame": 12, "save": "p4.json"},
 {"frame": 13, "click": "tone mapper"}, {"frame": 14, "click": "tone mapper/reinhard"},
 {"frame": 15, "click": "MSAA"}, {"frame": 16, "click": "MSAA/1"},
 {"frame": 17, "save": "p5.json"}, {"frame": 17, "screenshot": "p5.png"},
 {"frame": 18, "click": "debug view"}, {"frame": 19, "click": "debug view/normal"}, {"frame": 20, "screenshot": "p6.png"},
 {"frame": 21, "click": "debug view"}, {"frame": 22, "click": "debug view/none"}, {"frame": 23, "screenshot": "p7.png"},
 {"frame": 24, "click": "Camera"},
 {"frame": 25, "exposure": 1}, {"frame": 25, "screenshot": "q1.png"}, {"frame": 25, "save": "q1.json"},
 {"frame": 26, "exposure": 2}, {"frame": 26, "screenshot": "q2.png"},
 {"frame": 27, "quit": true}]
JSON
  # The whole panel fits a 1280x720 window (the widgets clicked must be on screen).
  window_run "panel run" "$scene" --window --size 1280x720 --script script.json
  headless p1.json hp1.png --wireframe && same p1.png hp1.png
  headless p1.json hp1-plain.png
  if "$image_tool" compare p1.png hp1-plain.png --min-psnr 40 >/dev/null 2>&1; then fail "the wireframe checkbox did nothing"; fi
  grep -q '"shadows": true' p1.json || fail "p1.json: the light should still cast shadows"
  grep -q '"shadows": false' p2.json || fail "p2.json: the shadows checkbox did not turn the light's shadows off"
  headless p2.json hp2.png --wireframe && same p2.png hp2.png
  # Dragging the azimuth field to the right turns the light about +Y and keeps its elevation.
  python3 - p2.json p3.json <<'PY' || fail "the light direction drag: $(cat p3.json)"
import json, math, sys
def angles(f):
    d = json.load(open(f))["lights"][0]["direction"]
    n = math.sqrt(sum(c * c for c in d))
    return math.degrees(math.atan2(d[0], d[2])), math.degrees(math.asin(d[1] / n))
(a0, e0), (a1, e1) = angles(sys.argv[1]), angles(sys.argv[2])
turn = (a1 - a0 + 180) % 360 - 180
assert 5 < turn < 25, (a0, a1)  # 40 px at 0.5 degree per pixel, less ImGui's drag threshold
assert abs(e1 - e0) < 0.6, (e0, e1)
PY
  headless p3.json hp3.png --wireframe && same p3.png hp3.png
  # The tone mapper combo: one click opens it, one picks the entry.
  grep -q '"tonemap": "agx"' p4.json || fail "p4.json: the tone mapper combo did not select agx: $(grep tonemap p4.json)"
  # The intensity field is logarithmic: 150 pixels to the right about double the light's 2 lux (a drag had not
  # moved it at all).
  python3 -c 'import json, sys; i = json.load(open(sys.argv[1]))["lights"][0]["intensity"]; assert 3 < i < 5, i' p4.json ||
    fail "p4.json: dragging the intensity did not double it: $(grep -A3 '"lights"' p4.json)"
  headless p4.json hp4.png --wireframe && same p4.png hp4.png
  # The same combo again in the frame after a pick (it had been missing from the last frame's widgets while its
  # list was open), an MSAA pick saved in the next frame (the save had recorded the old count), and a debug view's
  # first entry picked while another view shows (its list had opened scrolled, the entry out of sight).
  grep -q '"tonemap": "reinhard"' p5.json || fail "p5.json: the tone mapper combo, clicked again: $(grep tonemap p5.json)"
  grep -q '"msaa": 1' p5.json || fail "p5.json: the MSAA pick is not what was saved: $(grep msaa p5.json)"
  headless p5.json hp5.png --wireframe && same p5.png hp5.png
  headless p5.json hp6.png --wireframe --debug normal && same p6.png hp6.png
  same p7.png hp5.png
  # The script waits while a click runs (its clock had gone on counting, and the events of the next frames all
  # ran in the frame after the click): each frame's events in a frame of their own.
  headless q1.json hq1.png --wireframe && same q1.png hq1.png
  if "$image_tool" compare q1.png q2.png --min-psnr 40 >/dev/null 2>&1; then
    fail "the screenshots of two frames after a click are the same frame"
  fi
  printf '[{"frame": 2, "click": "no such widget"}]' >bad.json
  xvfb "$tool" "$scene" --window --size 320x180 --script bad.json >out.txt 2>err.txt
  rc=$?
  [ "$rc" -eq 1 ] || fail "an unknown widget: exit $rc, expected 1"
  grep -q "no widget 'no such widget'" err.txt || fail "an unknown widget: not reported: $(cat err.txt)"
  ;;
cameras)
  model=/usr/share/assimp/models/glTF2/cameras/Cameras.gltf
  cat >script.json <<'JSON'
[{"frame": 2, "orbit": [80, 20]}, {"frame": 3, "key": "R"}, {"frame": 4, "screenshot": "start.png"},
 {"frame": 5, "key": "C"}, {"frame": 6, "screenshot": "c0.png"},
 {"frame": 7, "key": "C"}, {"frame": 8, "screenshot": "c1.png"},
 {"frame": 9, "orbit": [10, 0]}, {"frame": 10, "save": "f0.json"},
 {"frame": 10, "fly": {"move": [0, 0, 1], "look": [0, 0], "seconds": 0.5}}, {"frame": 11, "save": "f1.json"},
 {"frame": 11, "fly": {"move": [0, 0, 0], "look": [100, 0], "seconds": 0.1}},
 {"frame": 12, "screenshot": "f2.png"}, {"frame": 12, "save": "f2.json"},
 {"frame": 13, "key": "C"}, {"frame": 14, "screenshot": "g0.png"}, {"frame": 14, "save": "g0.json"},
 {"frame": 15, "key": "P"}, {"frame": 16, "screenshot": "g1.png"}, {"frame": 16, "save": "g1.json"},
 {"frame": 17, "key": "F"}, {"frame": 18, "screenshot": "g2.png"}, {"frame": 18, "save": "g2.json"},
 {"frame": 19, "quit": true}]
JSON
  window_run "cameras run" "$model" --window --size 320x180 --script script.json
  # Camera 0 has an aspect ratio of its own (1): saved unmoved it is named ("gltf": 0), which a lookAt could not
  # say; moved (P, then F) the view is the user's, in the window's aspect. Each save renders as its screenshot
  # (the moved views had kept the aspect ratio, and their saves a warning that it was lost).
  for g in g0 g1 g2; do headless $g.json h$g.png && same $g.png h$g.png; done
  same g0.png c0.png
  grep -q '"gltf": 0' g0.json || fail "g0.json: camera 0, unmoved, is not saved as itself: $(grep -A3 camera g0.json)"
  if grep -q "aspect ratio" err.txt; then fail "a save lost an aspect ratio: $(grep "aspect ratio" err.txt)"; fi
  headless "$model" h.png --size 320x180 && same start.png h.png
  headless "$model" h0.png --size 320x180 --camera 0 && same c0.png h0.png
  headless "$model" h1.png --size 320x180 --camera 1 && same c1.png h1.png
  # Fly: forward moves the eye along the view; mouse look turns the view about the eye (yaw, 0.003 rad/px). From
  # a moved view (saved as a lookAt): camera 1, orthographic with an aspect ratio of its own, saves unmoved as
  # {"gltf": 1}.
  python3 - f0.json f1.json f2.json <<'PY' || fail "fly mode: $(cat f1.json f2.json)"
import json, math, sys
def cam(f):
    c = json.load(open(f))["camera"]["lookAt"]
    e, t = c["eye"], c["target"]
    d = [t[i] - e[i] for i in range(3)]
    n = math.sqrt(sum(x * x for x in d))
    return e, [x / n for x in d]
(e0, d0), (e1, d1), (e2, d2) = (cam(f) for f in sys.argv[1:])
move = [e1[i] - e0[i] for i in range(3)]
dist = math.sqrt(sum(x * x for x in move))
assert dist > 1e-3 and sum(move[i] * d0[i] for i in range(3)) / dist > 0.999, (move, d0)
assert max(abs(e2[i] - e1[i]) for i in range(3)) < 1e-3 * max(1.0, dist), (e1, e2)
yaw = math.degrees(math.atan2(d1[0] * d2[2] - d1[2] * d2[0], d1[0] * d2[0] + d1[2] * d2[2]))
assert abs(abs(yaw) - math.degrees(0.3)) < 1.0, yaw
PY
  headless f2.json hf2.png && same f2.png hf2.png
  ;;
drop)
  model=/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf
  env=/usr/share/blender/datafiles/studiolights/world/studio.exr
  # The scene's own HDR (old.exr) and the one dropped (drop.exr), both copies of $env to edit.
  cp "$env" old.exr && cp "$env" drop.exr
  sed 's|"environment": {[^}]*}|"environment": {"hdr": "old.exr"}|; /\$schema/d' "$scene" >scene.json
  grep -q '"hdr": "old.exr"' scene.json || fail "drop: the test's edit no longer matches $scene"
  # The dropped HDR is the one watched: editing the old one does nothing (it had re-baked the dropped one),
  # editing the dropped one re-bakes it (it had been ignored).
  cat >script.json <<JSON
[{"frame": 2, "drop": ["$model", "drop.exr"]},
 {"frame": 4, "orbit": [30, 10]},
 {"frame": 6, "screenshot": "d.png"}, {"frame": 6, "save": "d.json"},
 {"frame": 6, "waitReload": 60}, {"frame": 8, "screenshot": "d2.png"}, {"frame": 8, "save": "d2.json"},
 {"frame": 9, "quit": true}]
JSON
  xvfb "$tool" scene.json --window --size 320x180 --script script.json >out.txt 2>err.txt &
  pid=$!
  wait_for d.json || fail "drop: d.json never written: $(tail -3 err.txt)"
  headless d.json hd.png  # before drop.exr changes
  cp /usr/share/blender/datafiles/studiolights/world/forest.exr env.tmp && mv env.tmp old.exr
  sleep 1  # past the watcher's polls, which must not see it
  cp /usr/share/blender/datafiles/studiolights/world/forest.exr env.tmp && mv env.tmp drop.exr
  background_done "drop run"
  grep -q "BoxTextured.gltf" d.json || fail "d.json does not name the dropped model: $(head -c 300 d.json)"
  grep -q '"hdr": "drop.exr"' d.json || fail "d.json does not name the dropped environment"
  # The scene file's lights are no model: they stay (the drop had removed them), and a save keeps them.
  python3 -c 'import json, sys; l = json.load(open(sys.argv[1]))["lights"]; assert len(l) == 1 and l[0]["intensity"] == 2, l' d.json ||
    fail "d.json does not keep the scene file's light: $(grep -A8 lights d.json)"
  same d.png hd.png
  headless d2.json hd2.png && same d2.png hd2.png
  if "$image_tool" compare d.png d2.png --min-psnr 40 >/dev/null 2>&1; then fail "drop: the edited HDR does not show"; fi
  # Two models dropped together are both the scene's (only the last had been kept), and a save names both.
  second=/usr/share/assimp/models/glTF2/cameras/Cameras.gltf
  cat >two.json <<JSON
[{"frame": 2, "drop": ["$model", "$second"]}, {"frame": 4, "screenshot": "t.png"}, {"frame": 4, "save": "t.json"},
 {"frame": 5, "quit": true}]
JSON
  window_run "two-model drop" "$scene" --window --size 320x180 --script two.json
  python3 -c 'import json, sys; m = [x["gltf"] for x in json.load(open(sys.argv[1]))["models"]]; assert len(m) == 2 and m[0].endswith("BoxTextured.gltf"), m' t.json ||
    fail "t.json does not name both dropped models: $(grep -A3 models t.json)"
  headless t.json ht.png && same t.png ht.png
  ;;
moving-edges)
  # The moving frames as shown, read from Xvfb's screen: after the exposure drops to -20 EV mid-orbit the
  # picture is black, its last column and row included (a linear blit of the smaller frame had read a texel
  # past it, an older frame's, and left a grey line along the window's right and bottom edges).
  python3 -c '
import json
ev = [{"frame": 1, "key": "H"}] + [{"frame": f, "orbit": [1, 0]} for f in range(2, 2000)]
ev += [{"frame": 30, "exposure": -20}, {"frame": 40, "save": "dark.json"}]
print(json.dumps(sorted(ev, key=lambda e: e["frame"])))' >script.json
  mkdir -p fb
  XVFB_FBDIR=$work/fb xvfb "$tool" "$scene" --window --size 320x180 --frames 2000 --frame-target 0.1 --no-vsync \
    --script script.json >out.txt 2>err.txt &
  pid=$!
  wait_for dark.json || fail "the moving run did not save dark.json: $(tail -3 err.txt)"
  sleep 1  # moving frames after the save
  cp fb/Xvfb_screen0 screen.xwd || fail "no Xvfb screen file"
  # Ends the run: its server and prism-render are the background shell's children (killing that shell alone
  # had left both running).
  pkill -TERM -P "$pid"
  wait "$pid" 2>/dev/null
  no_validation "moving edges"
  # The window's 320x180 pixels at the screen's top-left corner (no window manager): every one black.
  python3 -c '
import struct, sys
d = open(sys.argv[1], "rb").read()
h = struct.unpack(">25I", d[:100])
header, width, height, order, bpp, line, colours = h[0], h[4], h[5], h[7], h[11], h[12], h[19]
assert bpp == 32, bpp
pixels = header + colours * 12
def rgb(x, y):
    p = d[pixels + y * line + x * 4: pixels + y * line + x * 4 + 4]
    v = int.from_bytes(p, "little" if order == 0 else "big")
    return (v >> 16) & 255, (v >> 8) & 255, v & 255
bad = [(x, y, rgb(x, y)) for y in range(180) for x in range(320) if max(rgb(x, y)) > 2]
assert not bad, "%d pixels not black, e.g. %s (last column: %s, last row: %s)" % (
    len(bad), bad[:3], rgb(319, 90), rgb(160, 179))' screen.xwd || fail "moving frames after the exposure drop: $(cat out.txt)"
  ;;
dynamic-resolution)
  # With a frame target no frame meets (0.1 ms), a moving view renders at half the window's size per axis; what
  # is kept is full size: a script's screenshot and capture (frame 6), F12 during the motion (frame 8), and the
  # still view after it (rendered once more), which the last capture and --screenshot show.
  python3 -c '
import json
ev = [{"frame": 1, "key": "H"}] + [{"frame": f, "orbit": [4, 0]} for f in range(1, 11)]
ev += [{"frame": 6, "save": "a.json"}, {"frame": 6, "screenshot": "a.png"}, {"frame": 6, "capture": "win-a.png"}]
ev += [{"frame": 8, "key": "F12"}, {"frame": 8, "save": "f12.json"}]
ev += [{"frame": 14, "save": "b.json"}, {"frame": 14, "capture": "win-b.png"}]
print(json.dumps(sorted(ev, key=lambda e: e["frame"])))' >script.json
  window_run "a moving view" "$scene" --window --size 320x180 --frames 15 --frame-target 0.1 --script script.json \
    --json --screenshot end.png --no-vsync
  # Frames 0-10 render (the inputs change), 11 renders the still view at full size, 12-14 show it again. Without
  # vsync the controller measured the frame time that the scene's GPU time leaves (the present), each frame's
  # counted up to the target.
  python3 -c '
import json, sys
t = open(sys.argv[1]).read()
j = json.loads(t[t.index("{"):t.rindex("}") + 1])
assert j["renderedFrames"] == 12, j["renderedFrames"]
assert 6 <= j["scaledFrames"] <= 9, j["scaledFrames"]
assert abs(j["smallestScale"] - 0.5) < 0.01, j["smallestScale"]
assert 0 < j["unscaledMs"] <= 0.1 + 1e-6, j["unscaledMs"]
# The moving frames drew the spheres coarser than the still one (config::kMovingLodPixelError), with one sample
# per pixel where the scene asks for 4 (config::kMovingMsaa).
assert 0 < j["movingTriangles"] < j["triangles"], (j["movingTriangles"], j["triangles"])
assert j["msaa"] == 4 and j["movingMsaa"] == 1, (j["msaa"], j["movingMsaa"])' out.txt ||
    fail "a moving view: renderedFrames is not 12, scaledFrames not 6..9, smallestScale not 0.5, unscaledMs not in (0, 0.1], movingTriangles not under triangles or movingMsaa not 1: $(cat out.txt)"
  for f in a.png default-8.png end.png win-a.png win-b.png; do
    [ "$(size_of $f)" = 320x180 ] || fail "$f is $(size_of $f), expected 320x180"
  done
  headless a.json ha.png && same a.png ha.png
  same win-a.png a.png
  headless f12.json hf.png && same default-8.png hf.png
  headless b.json hb.png && same end.png hb.png
  same win-b.png end.png
  # The same run without dynamic resolution renders no frame smaller.
  window_run "a moving view, fixed size" "$scene" --window --size 320x180 --frames 15 --no-dynamic-resolution \
    --script script.json --json --no-vsync
  grep -q '"scaledFrames":0,' out.txt || fail "--no-dynamic-resolution rendered smaller frames: $(cat out.txt)"
  grep -q '"unscaledMs":0.0,' out.txt || fail "--no-dynamic-resolution measured an unscaled time: $(cat out.txt)"
  grep -q '"movingTriangles":0,"movingMsaa":0,' out.txt || fail "--no-dynamic-resolution drew moving frames: $(cat out.txt)"
  same a.png ha.png
  # F12 after a full-size frame (here every frame is) is the view as moved in its own frame too, as the save made
  # with it: it had written the frame before's picture.
  same default-8.png hf.png
  ;;
minimize)
  cat >script.json <<'JSON'
[{"frame": 3, "screenshot": "m0.png"},
 {"frame": 4, "minimize": 1.0},
 {"frame": 6, "screenshot": "m1.png"},
 {"frame": 7, "quit": true}]
JSON
  # twm iconifies for real (plain Xvfb has no window manager to ask); its config places windows unasked.
  xvfb sh -c 'twm -f "$1" >/dev/null 2>&1 & sleep 1; shift; exec "$@"' sh "$src/tests/window/twmrc" \
    "$tool" "$scene" --window --size 320x180 --script script.json >out.txt 2>err.txt
  rc=$?
  [ "$rc" -eq 0 ] || fail "minimize run: exit $rc: $(tail -5 err.txt)"
  no_validation minimize run
  grep -q "window minimised: not drawing" err.txt || fail "the window was never iconified: $(cat err.txt)"
  [ -s m1.png ] || fail "no frame after the restore"
  same m0.png m1.png
  ;;
no-display)
  unset DISPLAY WAYLAND_DISPLAY
  expect_error 1 "cannot open a display" - -- "$scene" --window --frames 1
  for opt in "-o/--output:-o x.png" "--bench:--bench 3" "--exr-layers:--exr-layers depth" "--exr-float:--exr-float" \
             "--stats:--stats"; do
    # shellcheck disable=SC2086
    expect_error 2 "${opt%%:*} is for headless rendering, not --window" - -- "$scene" --window --frames 1 ${opt#*:}
  done
  [ ! -e x.png ] || fail "--window -o wrote x.png"
  expect_ok "$scene" -o h.png --size 64x36 -q
  [ -s h.png ] || fail "headless without a display wrote no image"
  ;;
script-outputs)
  cp -r /usr/share/assimp/models/glTF2/BoxTextured-glTF box
  model=box/BoxTextured.gltf
  md5sum box/* >inputs.md5
  # script_fails NAME SCRIPT-JSON EXPECTED-STDERR: the run exits 1 with that line, the inputs unchanged.
  script_fails() {
    printf '%s' "$2" >"$1.json"
    xvfb "$tool" "$model" --window --size 320x180 --script "$1.json" >out.txt 2>err.txt
    rc=$?
    [ "$rc" -eq 1 ] || fail "$1: exit $rc, expected 1: $(cat err.txt)"
    no_validation "$1"
    grep -qF -- "$3" err.txt || fail "$1: expected '$3' in: $(cat err.txt)"
    md5sum -c --quiet inputs.md5 >/dev/null 2>&1 || fail "$1: the model's files were changed"
  }
  # A save must name a .json file (the script's own check), so the model is reached through a link.
  ln -s BoxTextured.gltf box/link.json
  md5sum box/BoxTextured.gltf box/BoxTextured0.bin box/CesiumLogoFlat.png >inputs.md5
  script_fails save-input '[{"frame": 1, "save": "box/link.json"}, {"frame": 2, "quit": true}]' \
    "save: box/link.json: is the input box/BoxTextured.gltf, which writing it would replace"
  ln -s CesiumLogoFlat.png box/tex-link.png
  script_fails shot-input '[{"frame": 2, "screenshot": "box/tex-link.png"}, {"frame": 3, "quit": true}]' \
    "screenshot: box/tex-link.png: is the input"
  script_fails capture-input '[{"frame": 2, "capture": "box/tex-link.png"}, {"frame": 3, "quit": true}]' \
    "capture: box/tex-link.png: is the input"
  script_fails shot-nodir '[{"frame": 2, "screenshot": "nodir/a.png"}, {"frame": 3, "quit": true}]' \
    "screenshot: nodir/a.png: cannot write: No such file or directory"
  script_fails save-nodir '[{"frame": 2, "save": "nodir/a.json"}, {"frame": 3, "quit": true}]' \
    "save: nodir/a.json: cannot write: No such file or directory"
  # The panel is taller than a 320x180 window: its lower buttons are outside it.
  script_fails click-outside '[{"frame": 1, "click": "screenshot (F12)"}, {"frame": 20, "quit": true}]' \
    "click: the widget 'screenshot (F12)' is at"
  # A zoom whose cursor is off the window (which put the eye at 1e28, where a save cannot be loaded) is refused.
  script_fails zoom-outside '[{"frame": 1, "zoom": 1, "cursor": [1e30, 5]}, {"frame": 2, "quit": true}]' \
    "zoom-outside.json: /0/cursor: (1e+30, 5) is outside the 320x180 window"
  # A click with the panel hidden says so.
  script_fails click-hidden '[{"frame": 1, "key": "H"}, {"frame": 3, "click": "Lights"}, {"frame": 5, "quit": true}]' \
    "no widget 'Lights' in the panel (the panel is hidden: the key H shows it)"
  # A click in the second frame is not lost (it waits for the panel's layout).
  printf '[{"frame": 1, "click": "screenshot (F12)"}, {"frame": 20, "quit": true}]' >click1.json
  window_run "click at frame 1" "$model" --window --size 1280x720 --script click1.json
  ls BoxTextured-*.png >/dev/null 2>&1 || fail "a click at frame 1 was lost: $(cat err.txt)"
  # Control bytes of a dropped file's name are escaped in the message, not written raw.
  printf '[{"frame": 1, "drop": ["no\\u001bfile.glb"]}, {"frame": 2, "quit": true}]' >esc.json
  window_run "escaped drop" "$model" --window --size 320x180 --script esc.json
  grep -qF 'no\x1bfile.glb' err.txt || fail "the dropped name is not escaped: $(cat -v err.txt)"
  if grep -q $'\x1b' err.txt; then fail "a raw ESC reached stderr: $(cat -v err.txt)"; fi
  # --frames ending the script early is said; two frames have timed passes in --json.
  printf '[{"frame": 1, "orbit": [5, 0]}, {"frame": 8, "screenshot": "late.png"}, {"frame": 9, "quit": true}]' >long.json
  window_run "short --frames" "$model" --window --size 320x180 --script long.json --frames 2 --json
  grep -q "warning: .*long.json: the run ended before the script did: 2 of its 3 events not played" err.txt ||
    fail "--frames cutting the script short is not reported: $(cat err.txt)"
  python3 -c '
import json, sys
j = json.loads(open(sys.argv[1]).read())
assert j["frames"] == 2 and "blit + panel" in j["passes"] and j["gpuMs"] > 0, j' out.txt ||
    fail "a two-frame --json run has no timed passes: $(cat out.txt)"
  # A model that draws nothing is said, as headless prism-render says it: on stderr and in the panel's status.
  printf '{"asset": {"version": "2.0"}}' >empty.gltf
  window_run "nothing to draw" empty.gltf --window --size 64x64 --frames 2 --json
  grep -q "warning: empty.gltf: nothing to draw: no meshes" err.txt || fail "an empty model is not said: $(cat err.txt)"
  scene_status 'nothing to draw: no meshes' "the panel's status does not say there is nothing to draw"
  ;;
reload-camera)
  world=/usr/share/blender/datafiles/studiolights/world
  cp $world/studio.exr env.exr
  write_scene() {  # EV: the scene file, replaced in one rename
    cat >scene.tmp <<JSON
{"models": [{"shape": "sphereGrid", "rows": 2, "columns": 3}],
 "camera": {"orbit": {"target": [0, 0, 0], "theta": 0, "phi": 80, "radius": 12}},
 "environment": {"hdr": "env.exr"},
 "render": {"width": 320, "height": 180, "exposure": $1}}
JSON
    mv scene.tmp scene.json
  }
  # set_key SECTION KEY VALUE...: scene.tmp, the scene file with values changed (each VALUE as JSON), the
  # rest kept
  set_key() {
    python3 -c '
import json, sys
d = json.load(open("scene.json"))
a = sys.argv[1:]
for i in range(0, len(a), 3): d[a[i]][a[i + 1]] = json.loads(a[i + 2])
json.dump(d, open("scene.tmp", "w"))' "$@"
  }
  write_scene 0
  echo "not an exr" >env2.exr
  # After Ctrl+S the saved camera is the file's: the view moved to after it stays through the next edit (it
  # had snapped back to the saved camera). Then the file names another HDR, which does not load: its
  # intensity and rotation apply to the last good images (n1), and fixing it reloads it (n2).
  cat >script.json <<'JSON'
[{"frame": 2, "orbit": [120, 30]}, {"frame": 3, "save": "moved.json"},
 {"frame": 4, "waitReload": 120}, {"frame": 5, "save": "edited.json"},
 {"frame": 5, "key": "Ctrl+S"}, {"frame": 6, "orbit": [-60, 0]}, {"frame": 6, "save": "resaved.json"},
 {"frame": 6, "waitReload": 120}, {"frame": 7, "save": "kept.json"},
 {"frame": 8, "waitReload": 120}, {"frame": 9, "save": "n1.json"}, {"frame": 9, "screenshot": "n1.png"},
 {"frame": 10, "waitReload": 60}, {"frame": 11, "save": "n2.json"}, {"frame": 11, "screenshot": "n2.png"},
 {"frame": 12, "waitReload": 120}, {"frame": 13, "save": "both.json"},
 {"frame": 14, "quit": true}]
JSON
  xvfb "$tool" scene.json --window --script script.json --json >out.txt 2>err.txt &
  pid=$!
  wait_for moved.json || fail "reload-camera: moved.json never written: $(tail -3 err.txt)"
  write_scene 1
  wait_for resaved.json || fail "reload-camera: resaved.json never written: $(tail -3 err.txt)"
  grep -q lookAt scene.json || fail "reload-camera: Ctrl+S did not save the scene file: $(cat scene.json)"
  set_key render exposure 1.5 && mv scene.tmp scene.json
  wait_for kept.json || fail "reload-camera: kept.json never written: $(tail -3 err.txt)"
  set_key environment hdr '"env2.exr"' environment intensity 2 environment rotation 90 && mv scene.tmp scene.json
  wait_for n1.png || fail "reload-camera: n1.png never written: $(tail -3 err.txt)"
  cp $world/forest.exr env2.tmp && mv env2.tmp env2.exr
  wait_for n2.png || fail "reload-camera: n2.png never written (the fixed HDR was not reloaded): $(tail -3 err.txt)"
  headless n2.json hn2.png  # before the HDR breaks again
  # The HDR broken and the scene edited in one go: both are reloaded, the HDR's failure reported.
  set_key render exposure 2 && echo "not an hdr" >env.tmp && mv env.tmp env2.exr && mv scene.tmp scene.json
  background_done "reload-camera run"
  python3 - moved.json edited.json resaved.json kept.json n1.json n2.json both.json <<'PY' ||
import json, sys
m, e, r, k, n1, n2, b = (json.load(open(f))["camera"]["lookAt"] for f in sys.argv[1:])
assert m == e, "the moved view was reset"
assert r != m, "the orbit after Ctrl+S did not move the view"
assert r == k == n1 == n2 == b, "an edit after Ctrl+S reset the view to the saved camera"
PY
    fail "the view after a reload: $(cat moved.json edited.json resaved.json kept.json n1.json n2.json both.json)"
  # The HDR that did not load: the file's settings of it apply, to the last good images (env.exr's).
  python3 -c 'import json, sys; e = json.load(open(sys.argv[1]))["environment"]; assert (e["hdr"], e["intensity"], e["rotation"]) == ("env2.exr", 2, 90), e' n1.json ||
    fail "the environment settings of a file whose HDR did not load were lost: $(grep -A5 environment n1.json)"
  sed 's/env2\.exr/env.exr/' n1.json >n1-last.json
  headless n1-last.json hn1.png && same n1.png hn1.png
  same n2.png hn2.png
  python3 - edited.json kept.json both.json <<'PY' || fail "the edits were not loaded"
import json, sys
assert [json.load(open(f))["render"]["exposure"] for f in sys.argv[1:]] == [1, 1.5, 2]
PY
  grep -q "environment reload failed, keeping the last one: .*env2.exr" err.txt ||
    fail "the broken HDR rewritten with the scene file was not reported: $(cat err.txt)"
  # The panel says so too (its status had said "reloaded scene.json" alone).
  scene_status 'reloaded scene\.json; environment reload failed, keeping the last one: .*env2\.exr.*' \
    "the panel does not show the environment's failure"
  # The command line's overrides win over the file on a reload too, and --camera's camera is the file's camera:
  # an edit of the file keeps the view moved to (the reload had dropped the flags and reset the view).
  cams() {  # INTENSITY: a scene of a model with glTF cameras, replaced in one rename
    cat >cams.tmp <<JSON
{"models": [{"gltf": "/usr/share/assimp/models/glTF2/cameras/Cameras.gltf"}],
 "environment": {"procedural": "studio", "intensity": $1},
 "render": {"width": 160, "height": 90, "msaa": 4, "exposure": 0, "tonemap": "aces"}}
JSON
    mv cams.tmp cams.json
  }
  cams 1
  cat >cams-script.json <<'JSON'
[{"frame": 2, "orbit": [60, 15]}, {"frame": 3, "save": "o1.json"},
 {"frame": 3, "waitReload": 120}, {"frame": 5, "save": "o2.json"}, {"frame": 6, "quit": true}]
JSON
  xvfb "$tool" cams.json --window --script cams-script.json --camera 1 --exposure 1.5 --tonemap agx --msaa 1 \
    >out.txt 2>err.txt &
  pid=$!
  wait_for o1.json || fail "reload-camera: o1.json never written: $(tail -3 err.txt)"
  cams 2
  background_done "reload with overrides"
  python3 - o1.json o2.json <<'PY' || fail "a reload with overrides: $(cat o1.json o2.json)"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert a["camera"] == b["camera"], "the view moved to was reset"
assert b["environment"]["intensity"] == 2, "the edit was not loaded"
r = b["render"]
assert (r["exposure"], r["tonemap"], r["msaa"]) == (1.5, "agx", 1), ("the flags were dropped", r)
PY
  ;;
*)
  echo "unknown case $case_name"
  exit 2
  ;;
esac
[ "$failures" -eq 0 ] || exit 1
echo "window $case_name: ok"
