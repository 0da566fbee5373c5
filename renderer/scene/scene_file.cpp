#include "scene/scene_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "config.h"
#include "core/files.h"
#include "core/json_duplicate_keys.h"
#include "core/json_errors.h"
#include "core/log.h"
#include "image/image.h"
#include "scene/camera.h"
#include "scene/gltf.h"
#include "scene/procedural.h"

namespace prism::scene {

namespace {

using Json = nlohmann::ordered_json;  // document order: the unknown-key warning lists keys as the file has them
using Keys = std::vector<std::string_view>;

// --- The keys of each object (the parser and knownKeys() share these lists) ---

const Keys kRootKeys = {"$schema", "models", "camera", "environment", "lights", "render"};
const Keys kModelKeys = {"gltf", "shape", "translation", "rotation", "scale", "matrix"};
const Keys kSphereKeys = {"material", "radius", "segments"};
const Keys kCubeKeys = {"material", "size"};
const Keys kPlaneKeys = {"material", "size"};
const Keys kGridKeys = {"rows", "columns", "spacing", "radius", "baseColor", "segments"};
const Keys kMaterialKeys = {"name",       "baseColor", "metallic",    "roughness",   "emissive",   "emissiveStrength",
                            "ior",        "alphaMode", "alphaCutoff", "doubleSided", "unlit"};
const Keys kCameraKeys = {"type", "fovY", "ymag", "near", "far", "lookAt", "orbit", "gltf"};
const Keys kLookAtKeys = {"eye", "target", "up"};
const Keys kOrbitKeys = {"target", "theta", "phi", "radius"};
const Keys kEnvironmentKeys = {"hdr", "ibl", "uniform", "procedural", "intensity", "rotation", "background",
                               "irradiance"};
const Keys kBackgroundKeys = {"blur"};
const Keys kLightCommonKeys = {"type", "color", "intensity", "shadows"};
const Keys kDirectionalKeys = {"direction"};
const Keys kPointKeys = {"position", "range"};
const Keys kSpotKeys = {"position", "direction", "range", "innerConeAngle", "outerConeAngle"};
const Keys kRenderKeys = {"width", "height", "msaa", "exposure", "tonemap", "output"};

Keys joined(std::initializer_list<const Keys*> lists) {
    Keys out;
    for (const Keys* l : lists)
        for (std::string_view k : *l)
            if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    return out;
}

// Every shape's own keys, and every light's: a key of another kind is said not to apply (Reader::checkKeys).
const Keys kShapeKeys = joined({&kSphereKeys, &kCubeKeys, &kPlaneKeys, &kGridKeys});
const Keys kLightKeys = joined({&kDirectionalKeys, &kPointKeys, &kSpotKeys});

// --- Reading with one-line errors ---

// Thrown by the field readers and caught in parseScene only: a scene file has dozens of fields, each with a
// type and a range, and one line per field reads far better than a Result check per field. Nothing escapes.
struct FieldError {
    std::string pointer, what;
};

[[noreturn]] void bad(const std::string& pointer, std::string what) { throw FieldError{pointer, std::move(what)}; }

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string list(const Keys& names, const char* sep = ", ") {
    std::string s;
    for (std::string_view n : names) s += (s.empty() ? "" : sep) + std::string(n);
    return s;
}


struct Range {
    double lo = -INFINITY, hi = INFINITY;
    bool loOpen = false, hiOpen = false;
};
constexpr Range kAny{};
constexpr Range kPositive{0, INFINITY, true, false};
constexpr Range kNonNegative{0, INFINITY, false, false};
constexpr Range kUnit{0, 1, false, false};
constexpr Range kWorldReach{-kMaxWorldCoordinate, kMaxWorldCoordinate};  // a position (model.h)

// The number as the file writes it (nlohmann prints the double it read, shortest round trip), and the float it
// became where that reads differently: "1e-300 (0 in single precision)" (messages had said "got 0").
std::string written(const Json& j, float v) {
    std::string s = j.dump();
    if (j.is_number_float() && number(double(v)) != number(j.get<double>())) s += " (" + number(v) + " in single precision)";
    return s;
}

// `v` is the float the scene uses; `j` is what the file wrote, for the message.
void checkRange(const std::string& pointer, const Json& j, float v, const Range& r) {
    const bool lowOk = r.loOpen ? v > r.lo : v >= r.lo;
    const bool highOk = r.hiOpen ? v < r.hi : v <= r.hi;
    if (lowOk && highOk) return;
    std::string rule;
    if (std::isinf(r.hi)) rule = std::string(r.loOpen ? "> " : ">= ") + number(r.lo);
    else if (std::isinf(r.lo)) rule = std::string(r.hiOpen ? "< " : "<= ") + number(r.hi);
    else rule = std::string("in ") + (r.loOpen ? "(" : "[") + number(r.lo) + ", " + number(r.hi) + (r.hiOpen ? ")" : "]");
    bad(pointer, "must be " + rule + ", got " + written(j, v));
}

class Reader {
public:
    Reader(fs::path dir, LoadOptions options) : dir_(std::move(dir)), options_(std::move(options)) {}

    const std::vector<std::string>& unknownKeys() const { return unknown_; }
    // Warnings about a value that loads ("POINTER: message"), printed with the file's name after the parse.
    void warn(const std::string& pointer, const std::string& message) { warnings_.push_back(pointer + ": " + message); }
    const std::vector<std::string>& warnings() const { return warnings_; }

    // Records the keys of `object` that are not in `allowed`; those in `known`, keys of another kind of the
    // object (an orthographic camera's "fovY", a sphereGrid's "baseColor" on a sphere), are said not to apply
    // to `kind` rather than called unknown, which had sent users looking for a typo.
    void checkKeys(const Json& object, const std::string& pointer, const Keys& allowed, const Keys& known = {},
                   const std::string& kind = {}) {
        auto has = [](const Keys& keys, const std::string& k) { return std::find(keys.begin(), keys.end(), k) != keys.end(); };
        for (auto it = object.begin(); it != object.end(); ++it) {
            if (has(allowed, it.key())) continue;
            const std::string p = pointer + "/" + jsonPointerKey(it.key());
            if (has(known, it.key())) warn(p, "does not apply to " + kind + "; ignored");
            else unknown_.push_back(p);
        }
    }

    static const Json* find(const Json& object, const char* key) {
        auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }
    static const Json& require(const Json& object, const std::string& pointer, const char* key) {
        const Json* j = find(object, key);
        if (!j) bad(pointer + "/" + key, "missing");
        return *j;
    }

    static void expectObject(const Json& j, const std::string& pointer) {
        if (!j.is_object()) bad(pointer, "expected object");
    }
    static float toFloat(const Json& j, const std::string& pointer) {
        if (!j.is_number()) bad(pointer, "expected number");
        const double d = j.get<double>();
        if (!std::isfinite(float(d))) bad(pointer, floatRangeMessage(j.dump()));
        return float(d);
    }
    static float number(const Json& j, const std::string& pointer, const Range& r = kAny) {
        const float v = toFloat(j, pointer);
        checkRange(pointer, j, v, r);
        return v;
    }
    static float number(const Json& object, const std::string& pointer, const char* key, float def,
                        const Range& r = kAny) {
        const Json* j = find(object, key);
        return j ? number(*j, pointer + "/" + key, r) : def;
    }
    // JSON Schema's "integer": a number with no fractional part, 160.0 and 16e1 included.
    static bool isInteger(const Json& j) {
        if (j.is_number_integer()) return true;
        if (!j.is_number_float()) return false;
        const double d = j.get<double>();
        return std::isfinite(d) && d == std::floor(d);
    }
    static int64_t asInteger(const Json& j) {  // saturated at int64's ends
        if (j.is_number_unsigned()) return j.get<uint64_t>() > uint64_t(INT64_MAX) ? INT64_MAX : j.get<int64_t>();
        if (j.is_number_integer()) return j.get<int64_t>();
        const double d = j.get<double>();
        return d >= 9.2e18 ? INT64_MAX : d <= -9.2e18 ? INT64_MIN : int64_t(d);
    }
    static int64_t integer(const Json& j, const std::string& pointer, int64_t lo, int64_t hi) {
        if (!isInteger(j)) bad(pointer, "expected integer");
        const int64_t v = asInteger(j);
        if (v < lo || v > hi)
            // As written: v saturates at int64's ends (1e300 had been printed as 9223372036854775807).
            bad(pointer, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + j.dump());
        return v;
    }
    static uint32_t count(const Json& object, const std::string& pointer, const char* key, uint32_t def, uint32_t lo,
                          uint32_t hi) {
        const Json* j = find(object, key);
        return j ? uint32_t(integer(*j, pointer + "/" + key, lo, hi)) : def;
    }
    static bool boolean(const Json& object, const std::string& pointer, const char* key, bool def) {
        const Json* j = find(object, key);
        if (!j) return def;
        if (!j->is_boolean()) bad(pointer + "/" + key, "expected boolean");
        return j->get<bool>();
    }
    static std::string string(const Json& j, const std::string& pointer) {
        if (!j.is_string()) bad(pointer, "expected string");
        return j.get<std::string>();
    }
    // One of `allowed`, or an error listing them.
    static std::string choice(const Json& j, const std::string& pointer, const Keys& allowed) {
        const std::string s = string(j, pointer);
        if (std::find(allowed.begin(), allowed.end(), s) == allowed.end())
            bad(pointer, "unknown value '" + s + "' (allowed: " + list(allowed) + ")");
        return s;
    }
    // An array of n numbers (or of any count in [n, m]), each in r.
    static std::vector<float> numbers(const Json& j, const std::string& pointer, size_t n, size_t m,
                                      const Range& r = kAny) {
        const std::string what = n == m ? std::to_string(n) : std::to_string(n) + " or " + std::to_string(m);
        if (!j.is_array() || j.size() < n || j.size() > m ||
            !std::all_of(j.begin(), j.end(), [](const Json& e) { return e.is_number(); }))
            bad(pointer, "expected array of " + what + " numbers");
        std::vector<float> v;
        for (size_t i = 0; i < j.size(); ++i) v.push_back(number(j[i], pointer + "/" + std::to_string(i), r));
        return v;
    }
    static glm::vec3 vec3(const Json& j, const std::string& pointer, const Range& r = kAny) {
        const auto v = numbers(j, pointer, 3, 3, r);
        return {v[0], v[1], v[2]};
    }
    static glm::vec3 vec3(const Json& object, const std::string& pointer, const char* key, glm::vec3 def,
                          const Range& r = kAny) {
        const Json* j = find(object, key);
        return j ? vec3(*j, pointer + "/" + key, r) : def;
    }
    // An array of n numbers as doubles, for values whose size does not matter (directions, quaternions).
    static std::vector<double> doubles(const Json& j, const std::string& pointer, size_t n) {
        if (!j.is_array() || j.size() != n ||
            !std::all_of(j.begin(), j.end(), [](const Json& e) { return e.is_number(); }))
            bad(pointer, "expected array of " + std::to_string(n) + " numbers");
        std::vector<double> v;
        for (const Json& e : j) v.push_back(e.get<double>());
        return v;
    }
    // Any non-zero vector, as its direction. Normalised in double after scaling by the largest component
    // (robustNormalize), so [1e20, -1e20, 0] and [1e-30, -1e-30, 0] are the direction of [1, -1, 0]: the first
    // had overflowed in float (a light that lit nothing), the second been refused as the zero vector.
    static glm::vec3 direction(const Json& object, const std::string& pointer, const char* key, glm::vec3 def) {
        const Json* j = find(object, key);
        if (!j) return def;
        const auto v = doubles(*j, pointer + "/" + key, 3);
        const glm::dvec3 d = robustNormalize(glm::dvec3(v[0], v[1], v[2]));
        if (d == glm::dvec3(0)) bad(pointer + "/" + key, "must not be the zero vector");
        return glm::vec3(d);
    }

    // A path relative to the scene file's directory (absolute paths stay), which must name an existing file.
    fs::path existingFile(const Json& j, const std::string& pointer) const {
        const fs::path p = resolve(j, pointer);
        std::error_code ec;
        if (fs::is_directory(p, ec)) bad(pointer, "is a directory, expected a file: " + p.string());
        if (!fs::is_regular_file(p, ec)) bad(pointer, "file not found: " + p.string());
        return p;
    }
    fs::path resolve(const Json& j, const std::string& pointer) const {
        const std::string s = string(j, pointer);
        if (s.empty()) bad(pointer, "empty path");
        // A path ends at its first NUL for the system: "a.glb\u0000.gltf" had loaded a.glb, and an output
        // "x.png\u0000.exr" had written EXR bytes into x.png.
        if (s.find('\0') != std::string::npos) bad(pointer, "a path must not hold a NUL character (\\u0000)");
        const fs::path p(s);
        return (p.is_absolute() || dir_.empty() ? p : dir_ / p).lexically_normal();
    }

    Result<Model> importModel(const fs::path& path) const {
        return options_.importModel ? options_.importModel(path) : importGltf(path);
    }

private:
    fs::path dir_;
    LoadOptions options_;
    std::vector<std::string> unknown_;
    std::vector<std::string> warnings_;
};

// --- Sections ---

void parseRender(Reader& r, const Json& j, const std::string& ptr, RenderSettings& out) {
    Reader::expectObject(j, ptr);
    r.checkKeys(j, ptr, kRenderKeys);
    const uint32_t maxSide = config::kMaxImageSide;
    out.width = Reader::count(j, ptr, "width", out.width, 1, maxSide);
    out.height = Reader::count(j, ptr, "height", out.height, 1, maxSide);
    if (const Json* m = Reader::find(j, "msaa")) {
        if (!Reader::isInteger(*m)) bad(ptr + "/msaa", "expected integer");
        const int64_t v = Reader::asInteger(*m);
        if (v != 1 && v != 2 && v != 4 && v != 8) bad(ptr + "/msaa", "must be 1, 2, 4 or 8, got " + m->dump());
        out.msaa = uint32_t(v);
    }
    out.exposure = Reader::number(j, ptr, "exposure", out.exposure,
                                  Range{-config::kMaxExposureEv, config::kMaxExposureEv});
    if (const Json* t = Reader::find(j, "tonemap")) {
        const std::string name = Reader::choice(*t, ptr + "/tonemap", {"aces", "khronos-neutral", "agx", "reinhard", "none"});
        parseToneMapper(name, out.tonemap);
    }
    if (const Json* o = Reader::find(j, "output")) {
        out.output = r.resolve(*o, ptr + "/output");
        // The scene file's error (exit 1), not the command line's: -o gives the output there.
        const image::FileFormat f = image::formatFromExtension(out.output);
        if (f != image::FileFormat::Png && f != image::FileFormat::Exr)
            bad(ptr + "/output", "'" + o->get<std::string>() + "' must be a .png or .exr file");
    }
}

Material parseMaterial(Reader& r, const Json& j, const std::string& ptr) {
    Reader::expectObject(j, ptr);
    r.checkKeys(j, ptr, kMaterialKeys);
    Material m = defaultShapeMaterial();
    if (const Json* n = Reader::find(j, "name")) m.name = Reader::string(*n, ptr + "/name");
    if (const Json* c = Reader::find(j, "baseColor")) {
        const auto v = Reader::numbers(*c, ptr + "/baseColor", 3, 4, kUnit);
        m.baseColorFactor = {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
    }
    m.metallicFactor = Reader::number(j, ptr, "metallic", m.metallicFactor, kUnit);
    m.roughnessFactor = Reader::number(j, ptr, "roughness", m.roughnessFactor, kUnit);
    m.emissiveFactor = Reader::vec3(j, ptr, "emissive", m.emissiveFactor, kNonNegative);
    m.emissiveStrength = Reader::number(j, ptr, "emissiveStrength", m.emissiveStrength, kNonNegative);
    m.ior = Reader::number(j, ptr, "ior", m.ior, Range{1, INFINITY, false, false});
    if (const Json* a = Reader::find(j, "alphaMode")) {
        const std::string mode = Reader::choice(*a, ptr + "/alphaMode", {"OPAQUE", "MASK", "BLEND"});
        m.alphaMode = mode == "MASK" ? AlphaMode::Mask : mode == "BLEND" ? AlphaMode::Blend : AlphaMode::Opaque;
    }
    m.alphaCutoff = Reader::number(j, ptr, "alphaCutoff", m.alphaCutoff, kNonNegative);
    m.doubleSided = Reader::boolean(j, ptr, "doubleSided", m.doubleSided);
    m.unlit = Reader::boolean(j, ptr, "unlit", m.unlit);
    return m;
}

glm::mat4 parseTransform(const Json& j, const std::string& ptr) {
    if (const Json* m = Reader::find(j, "matrix")) {
        for (const char* k : {"translation", "rotation", "scale"})
            if (Reader::find(j, k)) bad(ptr + "/matrix", std::string("cannot be combined with ") + k);
        const auto v = Reader::numbers(*m, ptr + "/matrix", 16, 16);
        glm::mat4 out = glm::make_mat4(v.data());  // column-major, as glTF: the last row is numbers 4, 8, 12, 16
        if (!makeAffine(out))
            bad(ptr + "/matrix", "the last row (numbers 4, 8, 12, 16) must be 0, 0, 0, 1 (an affine transform), got " +
                                     (*m)[3].dump() + ", " + (*m)[7].dump() + ", " + (*m)[11].dump() + ", " +
                                     (*m)[15].dump());
        return out;
    }
    const glm::vec3 t = Reader::vec3(j, ptr, "translation", glm::vec3(0));
    glm::quat q(1, 0, 0, 0);
    if (const Json* rot = Reader::find(j, "rotation")) {
        // Any non-zero quaternion, normalised as a direction is (Reader::direction): [0, 1e20, 0, 1e20] had
        // become the zero matrix, and [0, 1e-30, 0, 1e-30] been refused as zero.
        const auto v = Reader::doubles(*rot, ptr + "/rotation", 4);
        const glm::dvec4 n = robustNormalize(glm::dvec4(v[0], v[1], v[2], v[3]));
        if (n == glm::dvec4(0)) bad(ptr + "/rotation", "must not be the zero quaternion");
        q = glm::quat(float(n.w), float(n.x), float(n.y), float(n.z));  // the file is xyzw (glTF), glm's constructor wxyz
    }
    glm::vec3 s(1);
    if (const Json* sc = Reader::find(j, "scale")) s = sc->is_number() ? glm::vec3(Reader::number(*sc, ptr + "/scale"))
                                                                       : Reader::vec3(*sc, ptr + "/scale");
    glm::mat4 m = glm::mat4_cast(q);
    m[0] *= s.x, m[1] *= s.y, m[2] *= s.z;
    m[3] = glm::vec4(t, 1);
    return m;
}

// Counts the `made` triangles of the shape at `ptr` into `used`, the scene's procedural triangles so far: past
// config::kMaxProceduralTriangles it is an error, before the shape is generated.
void spendTriangles(size_t& used, size_t made, const std::string& ptr, const std::string& shape,
                    const std::string& detail = {}) {
    used += made;
    if (used <= config::kMaxProceduralTriangles) return;
    std::string what = "this " + shape + " makes " + std::to_string(made) + " triangles";
    if (!detail.empty()) what += " (" + detail + ")";
    if (used != made) what += ", " + std::to_string(used) + " with the shapes before it";
    bad(ptr, what + ", beyond the " + std::to_string(config::kMaxProceduralTriangles) +
                 " a scene's procedural shapes may make");
}

// `triangles`: the scene's procedural triangles so far (spendTriangles).
Model parseShape(Reader& r, const Json& j, const std::string& ptr, const std::string& shape, size_t& triangles) {
    auto material = [&]() {
        const Json* m = Reader::find(j, "material");
        return m ? parseMaterial(r, *m, ptr + "/material") : defaultShapeMaterial();
    };
    if (shape == "sphere") {
        r.checkKeys(j, ptr, joined({&kModelKeys, &kSphereKeys}), kShapeKeys, "a sphere");
        const float radius = Reader::number(j, ptr, "radius", 0.5f, kPositive);
        // Without "segments" the sphere tessellates to its size on screen (kAutoSegments).
        const uint32_t segments = Reader::count(j, ptr, "segments", kAutoSegments, 3, 1024);
        spendTriangles(triangles, sphereTriangleCount(segments), ptr, shape);
        return makeSphere(radius, segments, material());
    }
    if (shape == "cube") {
        r.checkKeys(j, ptr, joined({&kModelKeys, &kCubeKeys}), kShapeKeys, "a cube");
        spendTriangles(triangles, kCubeTriangles, ptr, shape);
        return makeCube(Reader::number(j, ptr, "size", 1.0f, kPositive), material());
    }
    if (shape == "plane") {
        r.checkKeys(j, ptr, joined({&kModelKeys, &kPlaneKeys}), kShapeKeys, "a plane");
        spendTriangles(triangles, kPlaneTriangles, ptr, shape);
        return makePlane(Reader::number(j, ptr, "size", 10.0f, kPositive), material());
    }
    r.checkKeys(j, ptr, joined({&kModelKeys, &kGridKeys}), kShapeKeys, "a sphereGrid");
    const uint32_t rows = Reader::count(j, ptr, "rows", 5, 1, 64);
    const uint32_t columns = Reader::count(j, ptr, "columns", 5, 1, 64);
    const float radius = Reader::number(j, ptr, "radius", 0.5f, kPositive);
    const float spacing = Reader::number(j, ptr, "spacing", 1.25f, kPositive);
    glm::vec4 color(1);
    if (const Json* c = Reader::find(j, "baseColor")) {
        const auto v = Reader::numbers(*c, ptr + "/baseColor", 3, 4, kUnit);
        color = {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
    }
    const uint32_t segments = Reader::count(j, ptr, "segments", kAutoSegments, 3, 1024);
    spendTriangles(triangles, sphereGridTriangleCount(rows, columns, segments), ptr, shape,
                   std::to_string(rows) + " x " + std::to_string(columns) + " spheres of " +
                       std::to_string(sphereTriangleCount(segments, kGridAutoFinest)));
    return makeSphereGrid(rows, columns, spacing, radius, color, segments);
}

// A model placed beyond what float positions hold is an error at its entry, not a wrong picture.
void checkReach(const Model& part, const glm::mat4& transform, const std::string& ptr) {
    Bounds placed;
    placed.extend(part.bounds(), transform);
    if (std::string why = checkWorldReach(placed); !why.empty()) bad(ptr, "the model " + why);
}

// Each entry is imported or generated and appended to `model` with its transform.
Status parseModels(Reader& r, const Json& j, const std::string& ptr, const std::string& file, Model& model) {
    if (!j.is_array()) bad(ptr, "expected array");
    size_t triangles = 0;  // made by the procedural shapes so far
    for (size_t i = 0; i < j.size(); ++i) {
        const std::string p = ptr + "/" + std::to_string(i);
        const Json& e = j[i];
        Reader::expectObject(e, p);
        const Json* gltf = Reader::find(e, "gltf");
        const Json* shape = Reader::find(e, "shape");
        if (gltf && shape) bad(p, "has both gltf and shape (give one)");
        if (!gltf && !shape) bad(p, "needs gltf (a file) or shape (" + list({"sphere", "cube", "plane", "sphereGrid"}) + ")");
        if (gltf) {
            r.checkKeys(e, p, kModelKeys, kShapeKeys, "a glTF model");
            const fs::path path = r.existingFile(*gltf, p + "/gltf");
            const glm::mat4 transform = parseTransform(e, p);  // checked before the (slow) import
            auto imported = r.importModel(path);
            if (!imported) return fail("%s: %s/gltf: %s", file.c_str(), p.c_str(), imported.error().c_str());
            checkReach(*imported, transform, p);
            appendModel(model, std::move(*imported), transform);
            continue;
        }
        const std::string name = Reader::choice(*shape, p + "/shape", {"sphere", "cube", "plane", "sphereGrid"});
        Model part = parseShape(r, e, p, name, triangles);
        const glm::mat4 transform = parseTransform(e, p);
        checkReach(part, transform, p);
        appendModel(model, std::move(part), transform);
    }
    return {};
}

void parseEnvironment(Reader& r, const Json& j, const std::string& ptr, Environment& env) {
    Reader::expectObject(j, ptr);
    r.checkKeys(j, ptr, kEnvironmentKeys);
    std::vector<std::string_view> sources;
    for (const char* k : {"hdr", "ibl", "uniform", "procedural"})
        if (Reader::find(j, k)) sources.push_back(k);
    if (sources.size() > 1) bad(ptr, "give one of hdr, ibl, uniform or procedural, not " + list(sources, " and "));
    if (const Json* h = Reader::find(j, "hdr")) {
        env.source = EnvironmentSource::Hdr;
        env.file = r.existingFile(*h, ptr + "/hdr");
    } else if (const Json* i = Reader::find(j, "ibl")) {
        env.source = EnvironmentSource::Ibl;
        fs::path p = r.resolve(*i, ptr + "/ibl");
        std::error_code ec;
        if (fs::is_directory(p, ec)) p /= "ibl.json";  // a prism-bake output directory
        if (!fs::is_regular_file(p, ec)) bad(ptr + "/ibl", "file not found: " + p.string());
        env.file = p;
    } else if (const Json* u = Reader::find(j, "uniform")) {
        env.source = EnvironmentSource::Uniform;
        if (u->is_number()) env.uniform = glm::vec3(Reader::number(*u, ptr + "/uniform", kNonNegative));
        else if (u->is_array()) env.uniform = Reader::vec3(*u, ptr + "/uniform", kNonNegative);
        else bad(ptr + "/uniform", "expected number or array of 3 numbers");
    } else if (const Json* p = Reader::find(j, "procedural")) {
        Reader::choice(*p, ptr + "/procedural", {"studio"});
        env.source = EnvironmentSource::Procedural;
    }
    env.intensity = Reader::number(j, ptr, "intensity", env.intensity, kNonNegative);
    if (const Json* rotation = Reader::find(j, "rotation")) {
        Reader::number(*rotation, ptr + "/rotation");  // its errors: not a number, beyond a float
        // Reduced modulo 360 in double before it becomes a float: the float of 360000090 is 360000096, 6 degrees
        // off, and the shaders' float maths drifted further (25 dB from 90).
        env.rotationDegrees = float(std::fmod(rotation->get<double>(), 360.0));
    }
    if (const Json* i = Reader::find(j, "irradiance"))
        env.irradiance = Reader::choice(*i, ptr + "/irradiance", {"cube", "sh9"}) == "sh9" ? IrradianceSource::Sh9
                                                                                        : IrradianceSource::Cube;
    if (const Json* b = Reader::find(j, "background")) {
        const std::string bp = ptr + "/background";
        if (b->is_string()) {
            const std::string kind = Reader::choice(*b, bp, {"skybox", "transparent"});
            env.background = kind == "skybox" ? BackgroundKind::Skybox : BackgroundKind::Transparent;
        } else if (b->is_array()) {
            env.background = BackgroundKind::Color;
            env.backgroundColor = Reader::vec3(*b, bp, kNonNegative);
        } else if (b->is_object()) {
            r.checkKeys(*b, bp, kBackgroundKeys);
            env.background = BackgroundKind::Blur;
            env.blurRoughness = Reader::number(*b, bp, "blur", env.blurRoughness, kUnit);
        } else {
            bad(bp, "expected \"skybox\", \"transparent\", [r, g, b] or {\"blur\": roughness}");
        }
    }
}

void parseLights(Reader& r, const Json& j, const std::string& ptr, std::vector<Light>& out) {
    if (!j.is_array()) bad(ptr, "expected array");
    for (size_t i = 0; i < j.size(); ++i) {
        const std::string p = ptr + "/" + std::to_string(i);
        const Json& e = j[i];
        Reader::expectObject(e, p);
        const std::string type = Reader::choice(Reader::require(e, p, "type"), p + "/type", {"directional", "point", "spot"});
        Light l;
        l.name = "scene light " + std::to_string(i);
        l.type = type == "directional" ? LightType::Directional : type == "point" ? LightType::Point : LightType::Spot;
        r.checkKeys(e, p,
                    joined({&kLightCommonKeys, l.type == LightType::Directional ? &kDirectionalKeys
                                               : l.type == LightType::Point     ? &kPointKeys
                                                                                : &kSpotKeys}),
                    kLightKeys, "a " + type + " light");
        l.color = Reader::vec3(e, p, "color", l.color, kNonNegative);
        l.intensity = Reader::number(e, p, "intensity", l.intensity, kNonNegative);
        l.castShadows = Reader::boolean(e, p, "shadows", false);
        if (l.type != LightType::Point) l.direction = Reader::direction(e, p, "direction", l.direction);
        if (l.type != LightType::Directional) {
            l.position = Reader::vec3(e, p, "position", l.position, kWorldReach);  // as models (model.h)
            l.range = Reader::number(e, p, "range", 0.0f, kPositive);  // absent: 0 = infinite
        }
        if (l.type == LightType::Spot) {
            // Degrees in the file (every angle of the format is), radians in Light.
            const float outer = Reader::number(e, p, "outerConeAngle", 45.0f, Range{0, 90, true, false});
            const float inner = Reader::number(e, p, "innerConeAngle", 0.0f, Range{0, 90, false, true});
            if (inner >= outer) bad(p + "/innerConeAngle", "must be less than outerConeAngle (" + number(outer) + ")");
            l.innerConeAngle = glm::radians(inner);
            l.outerConeAngle = glm::radians(outer);
        }
        out.push_back(std::move(l));
    }
}

// The glTF camera that "gltf" (a name or an index, at JSON pointer `gp`) picks from the models' cameras.
Camera pickGltfCamera(const Json& g, const std::string& gp, const Model& model, Reader& r) {
    std::string names;
    for (const Camera& cam : model.cameras) names += (names.empty() ? "" : ", ") + ("'" + cam.name + "'");
    const std::string have = model.cameras.empty() ? "the models have no cameras"
                                                   : "the models have " + std::to_string(model.cameras.size()) +
                                                         ": " + names;
    if (g.is_string()) {
        const std::string name = g.get<std::string>();
        size_t named = 0;
        const int64_t found = findCamera(model, name, &named);
        if (found < 0) bad(gp, "no camera named '" + name + "' (" + have + ")");
        if (named > 1)
            r.warn(gp, std::to_string(named) + " cameras are named '" + name + "': using the first, index " +
                           std::to_string(found));
        return model.cameras[size_t(found)];
    }
    if (!Reader::isInteger(g)) bad(gp, "expected string (a camera name) or integer (an index)");
    const int64_t index = Reader::asInteger(g);
    if (index < 0 || size_t(index) >= model.cameras.size()) bad(gp, "no camera " + std::to_string(index) + " (" + have + ")");
    return model.cameras[size_t(index)];
}

// The camera, after the models (placements default to their bounds, "gltf" picks one of their cameras).
Camera parseCamera(Reader& r, const Json& j, const std::string& ptr, const Model& model, float aspect) {
    Reader::expectObject(j, ptr);
    const Json* typeJson = Reader::find(j, "type");
    const std::string type =
        typeJson ? Reader::choice(*typeJson, ptr + "/type", {"perspective", "orthographic"}) : "perspective";
    bool ortho = type == "orthographic";

    std::vector<std::string_view> placements;
    for (const char* k : {"lookAt", "orbit", "gltf"})
        if (Reader::find(j, k)) placements.push_back(k);
    if (placements.size() > 1) bad(ptr, "give one of lookAt, orbit or gltf, not " + list(placements, " and "));

    const Bounds bounds = model.bounds();
    const glm::vec3 centre = bounds.empty() ? glm::vec3(0) : bounds.center();
    const float radius = bounds.empty() || bounds.radius() <= 0 ? 1.0f : bounds.radius();

    Camera c;
    const Json* g = Reader::find(j, "gltf");
    if (g) c = pickGltfCamera(*g, ptr + "/gltf", model, r);
    // Without "type", a glTF camera keeps its own projection, and its parameter is the one that may be overridden.
    if (g && !typeJson) ortho = c.projection == Projection::Orthographic;
    Keys allowed = kCameraKeys;  // the other projection's parameter counts as unknown
    allowed.erase(std::find(allowed.begin(), allowed.end(), ortho ? "fovY" : "ymag"));
    r.checkKeys(j, ptr, allowed, kCameraKeys, ortho ? "an orthographic camera" : "a perspective camera");
    const float fovDeg = Reader::number(j, ptr, "fovY", kDefaultFovYDeg, Range{kMinCameraFovYDeg, 180, false, true});
    const float yfov = glm::radians(fovDeg);

    if (g) {
        // The keys given beside "gltf" override the glTF camera's projection.
        if (typeJson) c.projection = ortho ? Projection::Orthographic : Projection::Perspective;
        if (Reader::find(j, "fovY")) c.yfov = yfov;
    } else {
        if (const Json* l = Reader::find(j, "lookAt")) {
            const std::string lp = ptr + "/lookAt";
            Reader::expectObject(*l, lp);
            r.checkKeys(*l, lp, kLookAtKeys);
            const glm::vec3 eye = Reader::vec3(Reader::require(*l, lp, "eye"), lp + "/eye", kWorldReach);
            const glm::vec3 target = Reader::vec3(*l, lp, "target", centre);
            const glm::vec3 up = Reader::direction(*l, lp, "up", glm::vec3(0, 1, 0));
            if (target == eye) bad(lp + "/target", "must differ from eye");  // any other difference is a direction
            c = lookAtCamera(eye, target, up);
        } else if (const Json* o = Reader::find(j, "orbit")) {
            const std::string op = ptr + "/orbit";
            Reader::expectObject(*o, op);
            r.checkKeys(*o, op, kOrbitKeys);
            const glm::vec3 target = Reader::vec3(*o, op, "target", centre);
            const float theta = Reader::number(*o, op, "theta", 0.0f);
            const float phi = Reader::number(*o, op, "phi", 90.0f, Range{0, 180, false, false});
            const float dist = Reader::number(*o, op, "radius", frameDistance(radius, yfov, aspect),
                                              Range{0, kMaxWorldCoordinate, true, false});
            c = orbitCamera(target, theta, phi, dist);
            // A radius below the target's float resolution puts the eye on the target (lookAt refuses that).
            if (!(glm::length(glm::vec3(c.world[3]) - target) >= 0.5f * dist))
                bad(op + "/radius", number(dist) + " is below the float resolution of the target's coordinates");
        } else {
            c = frameBounds(bounds, aspect, yfov);
        }
        c.name = "scene camera";
        c.projection = ortho ? Projection::Orthographic : Projection::Perspective;
        c.yfov = yfov;
        const float distance = glm::length(glm::vec3(c.world[3]) - centre);
        c.znear = defaultNear(distance, radius);
        // Orthographic: the bounding sphere fits the height and the width; the far plane lies past its back.
        c.ymag = kFrameMargin * radius * std::max(1.0f, 1.0f / aspect);
        c.xmag = c.ymag * aspect;
        c.zfar = ortho ? distance + 2 * radius : 0.0f;
    }
    // A user's placement must keep the eye within float's reach (an orbit of radius 2e19 rendered flat grey).
    // The framing of the bounds is not checked: the models already are.
    if (!placements.empty()) {
        Bounds eye;
        eye.extend(glm::vec3(c.world[3]));
        const std::string at = placements[0] == "lookAt" ? ptr + "/lookAt/eye" : ptr + "/" + std::string(placements[0]);
        if (std::string why = checkWorldReach(eye); !why.empty()) bad(at, "the eye " + why);
    }
    // The limits of camera.h (kMinCameraNear, kMinCameraMagnification).
    if (const Json* y = Reader::find(j, "ymag"); y && ortho) {
        c.ymag = Reader::number(*y, ptr + "/ymag", Range{kMinCameraMagnification, kMaxWorldCoordinate});
        c.xmag = c.ymag * aspect;
    }
    c.znear = Reader::number(j, ptr, "near", c.znear, Range{kMinCameraNear, kMaxWorldCoordinate});
    if (const Json* f = Reader::find(j, "far")) {
        const float far = Reader::number(*f, ptr + "/far", Range{0, kMaxWorldCoordinate, true, false});
        if (far <= c.znear) bad(ptr + "/far", "must be greater than near (" + number(c.znear) + "), got " + number(far));
        c.zfar = far;
    } else if (c.zfar != 0 && c.zfar <= c.znear) {
        c.zfar = ortho ? c.znear + 2 * radius : 0.0f;  // a near given past the default far
    }
    return c;
}

// Scene of `text` (already known to be a JSON scene file).
Result<Scene> parseDocument(const Json& doc, const fs::path& path, const LoadOptions& options) {
    const std::string file = path.string();
    const fs::path dir = path.parent_path();
    Reader r(dir, options);
    Scene scene;
    scene.file = path;
    auto warnUnknown = [&] {
        if (options.quiet) return;
        for (const std::string& w : r.warnings()) PRISM_WARN("%s: %s", file.c_str(), w.c_str());
        if (r.unknownKeys().empty()) return;
        std::string keys;
        for (const std::string& k : r.unknownKeys()) keys += (keys.empty() ? "" : ", ") + k;
        PRISM_WARN("%s: unknown keys ignored: %s", file.c_str(), keys.c_str());
    };
    try {
        Reader::expectObject(doc, "");
        r.checkKeys(doc, "", kRootKeys);
        // The schema's reference, for editors; not read, but a string as the schema says (5 had passed).
        if (const Json* j = Reader::find(doc, "$schema")) Reader::string(*j, "/$schema");
        // Render first: the framing needs the aspect. Then models, whose bounds and cameras the camera needs.
        if (const Json* j = Reader::find(doc, "render")) parseRender(r, *j, "/render", scene.render);
        if (const Json* j = Reader::find(doc, "models")) {
            Status s = parseModels(r, *j, "/models", file, scene.model);
            if (!s) {
                warnUnknown();
                return std::move(s).takeError();
            }
        }
        const float aspect = float(scene.render.width) / float(scene.render.height);
        const Json* camera = Reader::find(doc, "camera");
        if (camera && !options.cameraReplaced) scene.camera = parseCamera(r, *camera, "/camera", scene.model, aspect);
        else scene.camera = frameBounds(scene.model.bounds(), aspect);
        if (const Json* j = Reader::find(doc, "environment")) parseEnvironment(r, *j, "/environment", scene.environment);
        scene.fileLightsBegin = scene.model.lights.size();
        if (const Json* j = Reader::find(doc, "lights")) parseLights(r, *j, "/lights", scene.model.lights);
    } catch (const FieldError& e) {
        warnUnknown();
        // Joined, not formatted: a name in the message (a glTF camera's) may hold a NUL, which %s stops at.
        return Error{file + ": " + (e.pointer.empty() ? std::string("/") : e.pointer) + ": " + e.what};
    }
    warnUnknown();
    return scene;
}


}  // namespace

Result<Scene> parseScene(const std::string& text, const fs::path& path, const LoadOptions& options) {
    Json doc;
    DuplicateKeys duplicates;
    try {
        doc = Json::parse(text, std::ref(duplicates));
    } catch (const Json::exception& e) {  // a syntax error, or a number beyond a double
        return fail("%s: %s", path.c_str(), jsonErrorMessage(e.what()).c_str());
    }
    duplicates.warn(path);
    try {
        Result<Scene> scene = parseDocument(doc, path, options);
        if (scene) scene->sourceText = text;
        return scene;
    } catch (const Json::exception& e) {  // not expected: every access is type-checked first
        return fail("%s: %s", path.c_str(), e.what());
    }
}

namespace {
// A binary glTF whatever its name says ("model" without .glb had been parsed as a scene file's JSON).
bool startsWithGlbMagic(const fs::path& path) {
    char magic[4] = {};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    const bool glb = std::fread(magic, 1, 4, f) == 4 && std::memcmp(magic, "glTF", 4) == 0;
    std::fclose(f);
    return glb;
}
}  // namespace

Result<Scene> loadScene(const fs::path& path, const LoadOptions& options) {
    std::error_code ec;
    if (isGltfPath(path) || (fs::is_regular_file(path, ec) && startsWithGlbMagic(path))) {
        Result<Model> model = options.importModel ? options.importModel(path) : importGltf(path);
        if (!model) return std::move(model).takeError();
        if (std::string why = checkWorldReach(model->bounds()); !why.empty())
            return fail("%s: the model %s", path.c_str(), why.c_str());
        Scene scene;
        scene.file = path;
        scene.model = std::move(*model);
        scene.fileLightsBegin = scene.model.lights.size();
        // The bounds, even when the file has cameras: the caller picks one of those by name (--camera).
        scene.camera = frameBounds(scene.model.bounds(), float(scene.render.width) / float(scene.render.height));
        return scene;
    }
    auto bytes = readFile(path);
    if (!bytes) return std::move(bytes).takeError();
    // An image in a scene's place (`prism-render sky.hdr`) is named as one, rather than failing as JSON
    // ("syntax error ... last read: '#'").
    if (const std::string image = image::describeImageFile(*bytes, path); !image.empty())
        return fail("%s: is %s, not a scene file (.json) or a glTF model (.gltf/.glb); an environment goes in a "
                    "scene's \"environment\" (or drop it on the --window)",
                    path.c_str(), image.c_str());
    return parseScene(std::string(bytes->begin(), bytes->end()), path, options);
}

const std::vector<KnownKeys>& knownKeys() {
    static const std::vector<KnownKeys> keys = [] {
        auto entry = [](const char* object, const Keys& k) {
            return KnownKeys{object, std::vector<std::string>(k.begin(), k.end())};
        };
        return std::vector<KnownKeys>{
            entry("", kRootKeys),
            entry("/models/*", joined({&kModelKeys, &kSphereKeys, &kCubeKeys, &kPlaneKeys, &kGridKeys})),
            entry("/models/*/material", kMaterialKeys),
            entry("/camera", kCameraKeys),
            entry("/camera/lookAt", kLookAtKeys),
            entry("/camera/orbit", kOrbitKeys),
            entry("/environment", kEnvironmentKeys),
            entry("/environment/background", kBackgroundKeys),
            entry("/lights/*", joined({&kLightCommonKeys, &kDirectionalKeys, &kPointKeys, &kSpotKeys})),
            entry("/render", kRenderKeys),
        };
    }();
    return keys;
}

bool isGltfPath(const fs::path& path) {
    std::string e = path.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    return e == ".gltf" || e == ".glb";
}

}  // namespace prism::scene
