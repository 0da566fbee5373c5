// Writes a Scene back as a scene file (the format of scene/scene_file.h), so that an interactive session's
// framing, environment, lights and settings become a reproducible headless render.
//
// The writer owns "camera", "environment", "lights" and "render": it writes them whole, every value explicit
// (a later change of a default does not change the saved render), and replaces what the source document had
// there. Every other key of the source document (scene.sourceText) stays as it was: "models" with their
// shapes and materials, "$schema", even unknown keys. Only relative paths move: when the output lies in
// another directory than the source, the models' "gltf" paths and a relative "$schema" are rebased onto it.
//
// What loading the written file gives:
//   camera      the same view and projection: "lookAt" with the eye, target and up the camera was made of
//               (Camera::lookAt: a scene file's lookAt or orbit, the window's view), which load back as the
//               same camera.world bit for bit, else derived from camera.world (eye = its translation, target
//               on its -Z, up = its +Y; within float rounding); "fovY" or "ymag", "near" and "far" (an infinite
//               perspective far plane stays absent; an orthographic far of 0, which means near +
//               kOrthoDefaultDepth, is written out).
//               Not representable, so dropped: a glTF camera's fixed aspectRatio (the image's is used, with a
//               warning when they differ), the other projection's fovY / ymag, scale in camera.world.
//   environment source, intensity, rotation, background.
//   lights      model.lights[fileLightsBegin..] (the models' own lights come with the models).
//   render      width, height, msaa, exposure, tonemap, output when set.
// Paths are written relative to the output file's directory when the two share a directory below the root
// (the scene then moves together with its assets), absolute otherwise. Numbers are the shortest decimals that
// read back as the same floats.
//
// nlohmann_json is not a public dependency of prism_scene: a caller of sceneToJson links it itself.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result.h"
#include "scene/scene.h"

namespace prism::scene {

// The document for `scene` saved at `outputPath` (which need not exist; only its directory is used). Without
// a source document (scene.sourceText empty): a fresh one whose "models" are `modelFiles`, or scene.file when
// `modelFiles` is empty and scene.file is a .gltf/.glb. Fails only on a sourceText that is not a JSON object.
Result<nlohmann::ordered_json> sceneToJson(const Scene& scene, const fs::path& outputPath,
                                           const std::vector<fs::path>& modelFiles = {});

// sceneToJson written to `path` atomically (a temporary file beside it, renamed over it): on failure the
// error names the file, a file already at `path` is left as it was and no temporary remains.
Status saveScene(const Scene& scene, const fs::path& path, const std::vector<fs::path>& modelFiles = {});

// The text saveScene writes: 2-space indented, arrays of numbers and strings on one line.
std::string formatSceneJson(const nlohmann::ordered_json& doc);

}  // namespace prism::scene
