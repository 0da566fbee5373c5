#include "scene/scene_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>

#include "core/files.h"
#include "core/log.h"
#include "scene/camera.h"
#include "scene/scene_file.h"

namespace prism::scene {

namespace {

using Json = nlohmann::ordered_json;

// The shortest decimal that reads back as the same float: 0.1f is written 0.1, not 0.10000000149011612; as the
// double that the file then holds (and a loader reading doubles gets).
double written(float v) {
    if (!std::isfinite(v)) return double(v);  // null in the file: the loader names the key
    if (v == 0) v = 0;                        // -0 is written 0
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, v);
    double d = v;
    std::from_chars(buf, end.ptr, d);
    return d;
}
Json num(float v) { return written(v); }

Json vec3(glm::vec3 v) { return Json::array({num(v.x), num(v.y), num(v.z)}); }

// An angle for the loader, which reads degrees and takes glm::radians of the float: the shortest decimal that
// gives back `radians` exactly (30, not 29.999998 or 30.000002), else glm::degrees' (within an ulp or two).
Json degrees(float radians) {
    const float deg = glm::degrees(radians);
    for (int digits = 1; digits <= 9 && std::isfinite(deg); ++digits) {
        char buf[32];
        const auto written = std::to_chars(buf, buf + sizeof buf, deg, std::chars_format::general, digits);
        float d = deg;
        std::from_chars(buf, written.ptr, d);
        if (glm::radians(d) == radians) return num(d);
    }
    return num(deg);
}

// --- Paths ---

// Absolute and lexically normal, without a trailing separator ("" is the current directory).
fs::path absoluteNormal(const fs::path& p) {
    std::error_code ec;
    fs::path a = fs::absolute(p.empty() ? fs::path(".") : p, ec);
    if (ec) a = p;
    a = a.lexically_normal();
    if (!a.has_filename() && a.has_relative_path()) a = a.parent_path();
    return a;
}

fs::path firstComponent(const fs::path& p) {
    const fs::path rel = p.relative_path();
    return rel.empty() ? fs::path() : *rel.begin();
}

// `p` as a file in `dir` names it. The loader joins and normalises lexically (no symlinks resolved), which is
// what lexically_relative undoes. Relative only below a shared top directory: "../../../usr/share/sky.hdr"
// from /home/me/scenes breaks as soon as either moves.
std::string pathFrom(const fs::path& p, const fs::path& dir) {
    if (p.empty()) return "";
    const fs::path target = absoluteNormal(p), base = absoluteNormal(dir);
    const fs::path first = firstComponent(target);
    if (target.root_path() == base.root_path() && !first.empty() && first == firstComponent(base)) {
        const fs::path rel = target.lexically_relative(base);
        if (!rel.empty()) return rel.string();
    }
    return target.string();
}

// A relative path of the source document, read from `from`, rewritten for a file in `to`.
void rebase(Json& value, const fs::path& from, const fs::path& to) {
    if (!value.is_string()) return;
    const fs::path p(value.get<std::string>());
    if (p.empty() || p.is_absolute()) return;
    value = pathFrom(from / p, to);
}

// --- Sections ---

// A lookAt for a camera known only by its `world` (a glTF camera): eye = its translation, target on its -Z, up =
// its +Y; loading it gives `world` back within float rounding.
Json derivedLookAt(const Camera& c, const Bounds& bounds) {
    const glm::vec3 eye(c.world[3]);
    glm::vec3 back(c.world[2]);
    back = glm::length(back) > 1e-12f ? glm::normalize(back) : glm::vec3(0, 0, 1);  // as viewMatrix
    const glm::vec3 forward = -back;
    // The target: where the view ray passes the bounds' centre, for a readable file; unless that is behind the
    // eye or so close that target - eye loses float precision, then a point as far from the eye as the origin.
    const float scale = std::max(1.0f, glm::length(eye));
    float distance = bounds.empty() ? 0.0f : glm::dot(bounds.center() - eye, forward);
    if (!(distance >= 0.1f * scale)) distance = scale;
    glm::vec3 target = eye + distance * forward;
    if (!bounds.empty() && glm::length(bounds.center() - target) <= 2e-6f * distance)
        target = bounds.center();  // float noise off the centre it looks at: [0, 1, 0], not [0, 1.0000001, 2e-08]
    Json lookAt = Json::object();
    lookAt["eye"] = vec3(eye);
    lookAt["target"] = vec3(target);
    glm::vec3 up(c.world[1]);
    up -= glm::dot(up, back) * back;
    if (glm::length(up) > 1e-6f) lookAt["up"] = vec3(glm::normalize(up));  // else the loader's +Y, as viewMatrix
    return lookAt;
}

// The camera section around its placement `lookAt`: projection, field of view or half height, clip planes.
Json projectionJson(const Camera& c, float imageAspect, const fs::path& output, Json lookAt) {
    if (c.aspectRatio > 0 && std::abs(c.aspectRatio - imageAspect) > 1e-3f * imageAspect)
        PRISM_WARN("%s: the camera's aspect ratio %g is not saved (scene files have none); the image's %g is used",
                   output.c_str(), double(c.aspectRatio), double(imageAspect));

    // Only the projection's own parameter: the loader counts the other one as unknown.
    const bool ortho = c.projection == Projection::Orthographic;
    Json j = Json::object();
    j["type"] = ortho ? "orthographic" : "perspective";
    if (ortho) j["ymag"] = num(c.ymag > 0 ? c.ymag : 1.0f);  // as projectionMatrix
    else j["fovY"] = degrees(c.yfov);
    j["near"] = num(c.znear);
    // Without "far" the loader picks its own (orthographic: past the bounds), so write every finite one: an
    // orthographic far <= near is the near + kOrthoDefaultDepth that projectionMatrix uses for it.
    if (ortho) j["far"] = num(c.zfar > c.znear ? c.zfar : c.znear + kOrthoDefaultDepth);
    else if (c.zfar > c.znear) j["far"] = num(c.zfar);
    j["lookAt"] = std::move(lookAt);
    return j;
}

// What the loader makes of a written direction or "up": it normalises the file's doubles in double precision.
glm::vec3 directionAsLoaded(glm::vec3 v) {
    return glm::vec3(robustNormalize(glm::dvec3(written(v.x), written(v.y), written(v.z))));
}

// A direction the loader reads back as `d` exactly. The shortest decimals of a unit float vector need not be
// one: normalised again, a component may round to its neighbour, which moved the default scene's shadows by a
// pixel in 18 places between a window's screenshot and the headless render of its save. A direction the loader
// (or the panel, the same way) made is the rounding of a point on the unit sphere; that point, as doubles, comes
// back exactly (the file's numbers are doubles). A float vector further off the sphere than its rounding has no
// exact preimage and is written as it is.
Json directionJson(glm::vec3 d) {
    if (directionAsLoaded(d) == d) return vec3(d);
    // A point of the sphere inside d's rounding box (the floats within 0.45 of an ulp of each component): by
    // alternating projections onto the two, from d; the first iterate is d's own direction.
    glm::dvec3 lo, hi;
    for (int i = 0; i < 3; ++i) {
        lo[i] = d[i] - 0.45 * (double(d[i]) - std::nextafter(d[i], -INFINITY));
        hi[i] = d[i] + 0.45 * (std::nextafter(d[i], INFINITY) - double(d[i]));
    }
    glm::dvec3 p(d);
    for (int k = 0; k < 32; ++k) {
        p = robustNormalize(p);
        if (glm::vec3(robustNormalize(p)) == d) return Json::array({p.x, p.y, p.z});
        p = glm::clamp(p, lo, hi);
    }
    return vec3(d);
}

Json cameraJson(const Camera& c, const Bounds& bounds, float imageAspect, const fs::path& output) {
    Json lookAt = Json::object();
    if (c.lookAt && lookAtCamera((*c.lookAt)[0], (*c.lookAt)[1], directionAsLoaded((*c.lookAt)[2])).world == c.world) {
        // The numbers lookAtCamera made `world` of, which loading gives back exactly (checked: the loader's
        // normalised up may turn the frame by an ulp, and a camera whose matrix was changed after has no match).
        lookAt["eye"] = vec3((*c.lookAt)[0]);
        lookAt["target"] = vec3((*c.lookAt)[1]);
        lookAt["up"] = vec3((*c.lookAt)[2]);
    } else {
        lookAt = derivedLookAt(c, bounds);
    }
    return projectionJson(c, imageAspect, output, std::move(lookAt));
}

// One of the models' glTF cameras, unmoved, with an aspect ratio of its own that is not the image's: a lookAt
// cannot say that (scene files have no aspect ratio), the camera's index can ("gltf": N loads it as it is).
std::optional<Json> gltfCameraJson(const Camera& c, const Model& model, float imageAspect) {
    if (!(c.aspectRatio > 0) || std::abs(c.aspectRatio - imageAspect) <= 1e-3f * imageAspect) return std::nullopt;
    for (size_t k = 0; k < model.cameras.size(); ++k) {
        if (sameView(model.cameras[k], c)) return Json::object({{"gltf", k}});
    }
    return std::nullopt;
}

Json environmentJson(const Environment& e, const fs::path& dir) {
    Json j = Json::object();
    switch (e.source) {
        case EnvironmentSource::Hdr: j["hdr"] = pathFrom(e.file, dir); break;
        case EnvironmentSource::Ibl: j["ibl"] = pathFrom(e.file, dir); break;
        case EnvironmentSource::Uniform:
            j["uniform"] =
                e.uniform.x == e.uniform.y && e.uniform.y == e.uniform.z ? num(e.uniform.x) : vec3(e.uniform);
            break;
        case EnvironmentSource::Procedural: j["procedural"] = "studio"; break;
    }
    j["intensity"] = num(e.intensity);
    j["rotation"] = num(e.rotationDegrees);
    switch (e.background) {
        case BackgroundKind::Skybox: j["background"] = "skybox"; break;
        case BackgroundKind::Transparent: j["background"] = "transparent"; break;
        case BackgroundKind::Color: j["background"] = vec3(e.backgroundColor); break;
        case BackgroundKind::Blur: j["background"] = Json::object({{"blur", num(e.blurRoughness)}}); break;
    }
    if (e.irradiance == IrradianceSource::Sh9) j["irradiance"] = "sh9";  // absent: the cube
    return j;
}

Json lightJson(const Light& l) {
    Json j = Json::object();
    j["type"] = l.type == LightType::Directional ? "directional" : l.type == LightType::Point ? "point" : "spot";
    j["color"] = vec3(l.color);
    j["intensity"] = num(l.intensity);
    if (l.type != LightType::Directional) j["position"] = vec3(l.position);
    if (l.type != LightType::Point) j["direction"] = directionJson(l.direction);
    if (l.type != LightType::Directional && l.range > 0) j["range"] = num(l.range);  // absent: infinite
    if (l.type == LightType::Spot) {
        j["innerConeAngle"] = degrees(l.innerConeAngle);
        j["outerConeAngle"] = degrees(l.outerConeAngle);
    }
    j["shadows"] = l.castShadows;
    return j;
}

Json renderJson(const RenderSettings& r, const fs::path& dir) {
    Json j = Json::object();
    j["width"] = r.width;
    j["height"] = r.height;
    j["msaa"] = r.msaa;
    j["exposure"] = num(r.exposure);
    j["tonemap"] = toneMapperName(r.tonemap);
    if (!r.output.empty()) j["output"] = pathFrom(r.output, dir);
    return j;
}

// The keys of `source` (the section as the file had it) that the loader does not know, an editor's or a
// pipeline's own, appended to the section the writer made: saving keeps them, as it keeps the top level's. A key
// the loader knows is the writer's to write or to leave out ("range" absent: infinite), so it is never copied.
void keepUnknownKeys(Json& written, const Json* source, std::string_view object) {
    if (!source || !source->is_object()) return;
    const auto& all = knownKeys();
    const auto known = std::find_if(all.begin(), all.end(), [&](const KnownKeys& k) { return k.object == object; });
    if (known == all.end()) return;
    for (auto it = source->begin(); it != source->end(); ++it)
        if (std::find(known->keys.begin(), known->keys.end(), it.key()) == known->keys.end() &&
            !written.contains(it.key()))
            written[it.key()] = it.value();
}

const Json* member(const Json& doc, const char* key) {
    const auto it = doc.find(key);
    return it == doc.end() ? nullptr : &*it;
}

// --- Text ---

std::string oneLine(const Json& j) {
    if (!j.is_structured() || j.empty()) return j.dump();
    std::string s(1, j.is_object() ? '{' : '[');
    for (auto it = j.begin(); it != j.end(); ++it) {
        if (it != j.begin()) s += ", ";
        if (j.is_object()) s += Json(it.key()).dump() + ": ";
        s += oneLine(*it);
    }
    return s + (j.is_object() ? '}' : ']');
}

// Like the hand-written scene files: a value that fits on its line (`column` characters are taken) stays on
// it, arrays of scalars always do.
void format(const Json& j, size_t indent, size_t column, bool expand, std::string& out) {
    constexpr size_t kWidth = 100;
    const std::string line = oneLine(j);
    const bool scalars =
        j.is_array() && std::all_of(j.begin(), j.end(), [](const Json& e) { return e.is_primitive(); });
    if (!j.is_structured() || j.empty() || scalars || (!expand && column + line.size() <= kWidth)) {
        out += line;
        return;
    }
    out += j.is_object() ? "{\n" : "[\n";
    size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
        std::string prefix(indent + 2, ' ');
        if (j.is_object()) prefix += Json(it.key()).dump() + ": ";
        out += prefix;
        format(*it, indent + 2, prefix.size(), false, out);
        out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out.append(indent, ' ');
    out += j.is_object() ? '}' : ']';
}

}  // namespace

Result<Json> sceneToJson(const Scene& scene, const fs::path& outputPath, const std::vector<fs::path>& modelFiles) {
    const fs::path dir = outputPath.parent_path();
    Json doc = Json::object();
    if (!scene.sourceText.empty()) {
        doc = Json::parse(scene.sourceText, nullptr, /*allow_exceptions=*/false);
        if (doc.is_discarded() || !doc.is_object())
            return fail("%s: the scene's source document is not a JSON object", scene.file.c_str());
        const fs::path sourceDir = scene.file.parent_path();
        if (absoluteNormal(sourceDir) != absoluteNormal(dir)) {
            if (auto models = doc.find("models"); models != doc.end() && models->is_array())
                for (Json& m : *models)
                    if (m.is_object())
                        if (auto g = m.find("gltf"); g != m.end()) rebase(*g, sourceDir, dir);
            // A URL ("https://...") stays; a file name is for editors, which resolve it as the loader would.
            if (auto s = doc.find("$schema"); s != doc.end() && s->is_string() &&
                                              s->get<std::string>().find(':') == std::string::npos)
                rebase(*s, sourceDir, dir);
        }
    } else {
        std::vector<fs::path> files = modelFiles;
        if (files.empty() && isGltfPath(scene.file)) files.push_back(scene.file);
        if (!files.empty()) {
            Json models = Json::array();
            for (const fs::path& f : files) models.push_back(Json::object({{"gltf", pathFrom(f, dir)}}));
            doc["models"] = std::move(models);
        }
    }
    const Json source = doc;  // the sections as the file had them, for their unknown keys
    const float aspect = float(scene.render.width) / float(std::max(1u, scene.render.height));
    const std::optional<Json> gltfCamera = gltfCameraJson(scene.camera, scene.model, aspect);
    doc["camera"] = gltfCamera ? *gltfCamera : cameraJson(scene.camera, scene.model.bounds(), aspect, outputPath);
    keepUnknownKeys(doc["camera"], member(source, "camera"), "/camera");
    doc["environment"] = environmentJson(scene.environment, dir);
    keepUnknownKeys(doc["environment"], member(source, "environment"), "/environment");
    Json lights = Json::array();
    const Json* sourceLights = member(source, "lights");
    for (size_t i = scene.fileLightsBegin; i < scene.model.lights.size(); ++i) {
        Json light = lightJson(scene.model.lights[i]);
        // The file's lights are the model's from fileLightsBegin on, in order (the window edits, never adds).
        const size_t k = i - scene.fileLightsBegin;
        if (sourceLights && sourceLights->is_array() && k < sourceLights->size())
            keepUnknownKeys(light, &(*sourceLights)[k], "/lights/*");
        lights.push_back(std::move(light));
    }
    if (lights.empty()) doc.erase("lights");
    else doc["lights"] = std::move(lights);
    doc["render"] = renderJson(scene.render, dir);
    keepUnknownKeys(doc["render"], member(source, "render"), "/render");
    return doc;
}

std::string formatSceneJson(const Json& doc) {
    std::string out;
    format(doc, 0, 0, true, out);
    return out + "\n";
}

Status saveScene(const Scene& scene, const fs::path& path, const std::vector<fs::path>& modelFiles) {
    auto doc = sceneToJson(scene, path, modelFiles);
    if (!doc) return std::move(doc).takeError();
    std::string text;
    try {
        text = formatSceneJson(*doc);
    } catch (const Json::exception& e) {  // a path that is not UTF-8
        return fail("%s: %s", path.c_str(), e.what());
    }
    return writeFileAtomic(path, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace prism::scene
