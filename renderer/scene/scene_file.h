// Scene files: a JSON document that places glTF models and procedural shapes and picks the camera, the
// environment, extra lights and the render settings (the format: renderer/scene/scene.schema.json, which a
// test keeps in step with this reader). A .gltf/.glb given instead of a scene file becomes a scene of that
// model with the default camera, environment and settings.
//
// Every error is one line: "FILE: /json/pointer: problem" (FILE as given), or "FILE: line L column C: problem"
// for a syntax error. Keys this reader does not use give one warning per file listing their pointers, and are
// otherwise ignored (a key that belongs to another type, say a sphere's "radius" on a cube, counts as unknown).
//
// Units and conventions that differ from glTF's: angles in the file are DEGREES (camera fovY, orbit theta /
// phi, environment rotation, spot cone angles; Light and Camera hold radians). Relative paths resolve against
// the scene file's directory. Defaults:
//   camera      absent: frameBounds (scene/camera.h) of all models for the render aspect; fovY 45; perspective
//               far infinite; near from the distance to the bounds (defaultNear); orthographic ymag and far
//               fit the bounds. orbit: target = bounds centre, theta 0, phi 90, radius = the framing distance.
//               lookAt: target = bounds centre, up +Y. "gltf": a camera of the models by name or index; the
//               keys given beside it override its projection.
//   environment the procedural studio (scene/procedural.h), intensity 1, rotation 0, background skybox.
//   lights      appended after the models' own (KHR_lights_punctual) lights; color 1, intensity 1 (lux for
//               directional, candela otherwise), direction [0, 0, -1], position 0, range infinite, cones
//               inner 0 / outer 45 degrees, shadows false.
//   shapes      material defaultShapeMaterial() (grey dielectric, roughness 0.5) with the given fields over
//               it; sphere radius 0.5, segments automatic (levels of detail up to 64); cube size 1; plane size
//               10; sphereGrid 5 x 5, spacing 1.25, radius 0.5, baseColor white, segments automatic (up to 48)
//               (metallic over rows, roughness over columns).
//   render      RenderSettings' defaults (scene/scene.h).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/result.h"
#include "scene/model.h"
#include "scene/scene.h"

namespace prism::scene {

struct LoadOptions {
    // Reads one glTF file; empty: importGltf (scene/gltf.h) with its default options. A caller that wants
    // other GltfOptions passes a lambda; the tests pass a fake.
    std::function<Result<Model>(const fs::path&)> importModel;
    // No warnings (unknown keys, ...): a re-read of a file whose warnings were already said (the window reads
    // back the camera it saved).
    bool quiet = false;
    // The caller replaces the camera (prism-render --camera): the file's camera is not read, so that a glTF
    // camera it names need not exist and its warnings are not given.
    bool cameraReplaced = false;
};

// A .gltf or .glb path (case-insensitive): loadScene reads it as a model, not as a scene file.
bool isGltfPath(const fs::path& path);

// Loads a .json scene file, or a .gltf / .glb model as a default scene (case-insensitive extensions, or the
// binary glTF magic whatever the name); an image file (.hdr, .exr, .png, ...) is refused as one.
Result<Scene> loadScene(const fs::path& path, const LoadOptions& options = {});

// The same from a document in memory; `path` names it in messages and gives the directory relative paths
// resolve against.
Result<Scene> parseScene(const std::string& text, const fs::path& path, const LoadOptions& options = {});

// Every key the reader accepts, per object: `object` is a path through the document with "*" for an array's
// items ("" the root, "/models/*", "/models/*/material", "/camera/orbit", "/environment/background" for the
// {"blur": r} form, ...). The schema test checks each against scene.schema.json's properties.
struct KnownKeys {
    std::string object;
    std::vector<std::string> keys;
};
const std::vector<KnownKeys>& knownKeys();

// The bundled default scene, relative to the source tree's root.
inline constexpr const char* kDefaultSceneRelativePath = "renderer/scene/default/default.json";

}  // namespace prism::scene
