// scene.schema.json and the reader must describe the same format. There is no JSON Schema validator among the
// project's dependencies, so this checks consistency instead: every key the reader accepts is a property of the
// matching schema object, and every property the schema lists is a key the reader accepts.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "scene/scene_file.h"

namespace prism::scene {
namespace {

using Json = nlohmann::json;

Json readSchema() {
    std::ifstream in(std::string(PRISM_SOURCE_DIR) + "/renderer/scene/scene.schema.json");
    std::stringstream text;
    text << in.rdbuf();
    return Json::parse(text.str());  // throws (and fails the test) on a syntax error
}

// Follows "$ref": "#/$defs/name" and picks the object form of a oneOf / anyOf.
const Json& resolve(const Json& root, const Json& node) {
    if (auto ref = node.find("$ref"); ref != node.end()) {
        const std::string r = ref->get<std::string>();
        EXPECT_EQ(r.rfind("#/$defs/", 0), 0u) << r;
        return resolve(root, root.at("$defs").at(r.substr(8)));
    }
    for (const char* k : {"oneOf", "anyOf"})
        if (auto alt = node.find(k); alt != node.end())
            for (const Json& a : *alt)
                if (resolve(root, a).contains("properties")) return resolve(root, a);
    return node;
}

// The schema object at a knownKeys() path ("/models/*/material").
const Json& objectAt(const Json& root, const std::string& path) {
    const Json* node = &root;
    std::stringstream parts(path);
    std::string part;
    std::getline(parts, part, '/');  // the empty segment before the first "/"
    while (std::getline(parts, part, '/')) {
        node = &resolve(root, *node);
        node = part == "*" ? &node->at("items") : &node->at("properties").at(part);
    }
    return resolve(root, *node);
}

TEST(SceneSchema, IsDraft2020_12) {
    const Json schema = readSchema();
    EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
    EXPECT_EQ(schema.at("type"), "object");
}

TEST(SceneSchema, AgreesWithTheReaderOnEveryKey) {
    const Json schema = readSchema();
    ASSERT_FALSE(knownKeys().empty());
    for (const KnownKeys& object : knownKeys()) {
        SCOPED_TRACE("object '" + object.object + "'");
        const Json& node = objectAt(schema, object.object);
        ASSERT_TRUE(node.contains("properties"));
        std::set<std::string> schemaKeys;
        for (auto it = node.at("properties").begin(); it != node.at("properties").end(); ++it) schemaKeys.insert(it.key());
        const std::set<std::string> readerKeys(object.keys.begin(), object.keys.end());
        for (const std::string& k : readerKeys) EXPECT_TRUE(schemaKeys.count(k)) << k << " is read but not in the schema";
        for (const std::string& k : schemaKeys) EXPECT_TRUE(readerKeys.count(k)) << k << " is in the schema but not read";
    }
}

TEST(SceneSchema, EveryEnumMatchesTheReader) {
    // The enums the reader accepts, and where the schema lists them; a value added to one side only fails here.
    const Json schema = readSchema();
    auto enumAt = [&](const std::string& path, const char* key) {
        return objectAt(schema, path).at("properties").at(key);
    };
    EXPECT_EQ(enumAt("/models/*", "shape").at("enum"), Json({"sphere", "cube", "plane", "sphereGrid"}));
    EXPECT_EQ(enumAt("/models/*/material", "alphaMode").at("enum"), Json({"OPAQUE", "MASK", "BLEND"}));
    EXPECT_EQ(enumAt("/camera", "type").at("enum"), Json({"perspective", "orthographic"}));
    EXPECT_EQ(enumAt("/environment", "procedural").at("enum"), Json({"studio"}));
    EXPECT_EQ(enumAt("/lights/*", "type").at("enum"), Json({"directional", "point", "spot"}));
    EXPECT_EQ(enumAt("/render", "msaa").at("enum"), Json({1, 2, 4, 8}));
    Json tonemaps = Json::array();
    for (ToneMapper t : {ToneMapper::Aces, ToneMapper::KhronosNeutral, ToneMapper::Agx, ToneMapper::Reinhard,
                         ToneMapper::None})
        tonemaps.push_back(toneMapperName(t));
    EXPECT_EQ(enumAt("/render", "tonemap").at("enum"), tonemaps);
    // Each of these values loads (and a value outside them does not: scene_errors_test).
    // Keep the schema nodes alive: enumAt returns a copy, and a range-for over a member of a temporary would
    // iterate freed memory (ASan caught it).
    const Json shapes = enumAt("/models/*", "shape").at("enum");
    const Json types = enumAt("/lights/*", "type").at("enum");
    for (const Json& shape : shapes)
        EXPECT_TRUE(parseScene(R"({"models": [{"shape": )" + shape.dump() + "}]}", "s.json").ok()) << shape;
    for (const Json& type : types)
        EXPECT_TRUE(parseScene(R"({"lights": [{"type": )" + type.dump() + "}]}", "s.json").ok()) << type;
}

// The camera's numeric limits in the schema are the reader's: each bound loads, a value just beyond it does not.
TEST(SceneSchema, CameraLimitsMatchTheReader) {
    const Json schema = readSchema();
    const Json& camera = objectAt(schema, "/camera").at("properties");
    const Json& orbit = objectAt(schema, "/camera/orbit").at("properties");
    const Json& eye = objectAt(schema, "/camera/lookAt").at("properties").at("eye").at("items");
    auto loads = [](const Json& cam) { return parseScene(Json{{"camera", cam}}.dump(), "s.json").ok(); };
    const struct {
        const char* what;
        double lo, hi;
        std::function<Json(double)> camera;
    } limits[] = {
        {"near", camera.at("near").at("minimum"), camera.at("near").at("maximum"),
         [](double v) { return Json{{"near", v}}; }},
        {"far", 0, camera.at("far").at("maximum"), [](double v) { return Json{{"near", 1e-6}, {"far", v}}; }},
        {"ymag", camera.at("ymag").at("minimum"), camera.at("ymag").at("maximum"),
         [](double v) { return Json{{"type", "orthographic"}, {"ymag", v}}; }},
        {"orbit radius", 0, orbit.at("radius").at("maximum"),
         [](double v) { return Json{{"orbit", {{"radius", v}}}}; }},
        {"eye", eye.at("minimum"), eye.at("maximum"), [](double v) { return Json{{"lookAt", {{"eye", {0, v, 1}}}}}; }},
    };
    EXPECT_EQ(camera.at("far").at("exclusiveMinimum"), 0);
    EXPECT_EQ(orbit.at("radius").at("exclusiveMinimum"), 0);
    for (const auto& l : limits) {
        SCOPED_TRACE(l.what);
        if (l.lo != 0) {
            EXPECT_TRUE(loads(l.camera(l.lo)));
            EXPECT_FALSE(loads(l.camera(l.lo < 0 ? l.lo * 1.01 : l.lo * 0.99)));
        }
        EXPECT_TRUE(loads(l.camera(l.hi)));
        EXPECT_FALSE(loads(l.camera(l.hi * 1.01)));
    }
}

}  // namespace
}  // namespace prism::scene
