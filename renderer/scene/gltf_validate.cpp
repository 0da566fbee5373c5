#include "scene/gltf_validate.h"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

namespace prism::scene::gltf {

namespace {

using json = nlohmann::json;

enum class Kind {
    Index,        // integer >= 0 (a reference or an enum)
    Number,
    Bool,
    String,
    Object,
    Numbers,      // array of numbers (of `length` if non-zero)
    Indices,      // array of integers >= 0
    Strings,
    Objects,      // array of objects
};
struct Field {
    const char* key;
    Kind kind;
    size_t length = 0;
    bool required = false;
};
using Fields = std::initializer_list<Field>;

bool isIndex(const json& v) {
    return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
}

const char* expected(Kind k) {
    switch (k) {
        case Kind::Index: return "an integer >= 0";
        case Kind::Number: return "a number";
        case Kind::Bool: return "true or false";
        case Kind::String: return "a string";
        case Kind::Object: return "an object";
        case Kind::Numbers: return "an array of numbers";
        case Kind::Indices: return "an array of integers >= 0";
        case Kind::Strings: return "an array of strings";
        case Kind::Objects: return "an array of objects";
    }
    return "";
}

bool matches(const json& v, const Field& f) {
    auto all = [&](auto pred) {
        if (!v.is_array()) return false;
        for (const json& e : v)
            if (!pred(e)) return false;
        return true;
    };
    switch (f.kind) {
        case Kind::Index: return isIndex(v);
        case Kind::Number: return v.is_number();
        case Kind::Bool: return v.is_boolean();
        case Kind::String: return v.is_string();
        case Kind::Object: return v.is_object();
        case Kind::Numbers:
            return all([](const json& e) { return e.is_number(); }) && (!f.length || v.size() == f.length);
        case Kind::Indices: return all(isIndex);
        case Kind::Strings: return all([](const json& e) { return e.is_string(); });
        case Kind::Objects: return all([](const json& e) { return e.is_object(); });
    }
    return false;
}

// Checks the fields of object `o` at `where`; "name" must be a string and "extensions" an object of objects
// everywhere, so those two are checked on every object.
Status fields(const json& o, const std::string& where, Fields list) {
    if (!o.is_object()) return fail("%s: expected an object", where.c_str());
    for (const Field& f : list) {
        auto it = o.find(f.key);
        if (it == o.end()) {
            if (f.required) return fail("%s: required property '%s' is missing", where.c_str(), f.key);
            continue;
        }
        if (!matches(*it, f)) {
            if (f.kind == Kind::Numbers && f.length && it->is_array())
                return fail("%s.%s: expected %zu numbers", where.c_str(), f.key, f.length);
            return fail("%s.%s: expected %s", where.c_str(), f.key, expected(f.kind));
        }
    }
    if (auto it = o.find("name"); it != o.end() && !it->is_string())
        return fail("%s.name: expected a string", where.c_str());
    if (auto it = o.find("extensions"); it != o.end()) {
        if (!it->is_object()) return fail("%s.extensions: expected an object", where.c_str());
        for (auto e = it->begin(); e != it->end(); ++e)
            if (!e->is_object()) return fail("%s.extensions.%s: expected an object", where.c_str(), e.key().c_str());
    }
    return {};
}

std::string at(const std::string& where, const char* key) { return where + "." + key; }
std::string at(const std::string& array, size_t i) { return array + "[" + std::to_string(i) + "]"; }

// Runs `check(element, path)` for every element of the array property `key` of `o` (already type-checked).
template <class F>
Status each(const json& o, const char* key, const std::string& prefix, F&& check) {
    auto it = o.find(key);
    if (it == o.end()) return {};
    for (size_t i = 0; i < it->size(); ++i) PRISM_TRY(check((*it)[i], at(prefix, i)));
    return {};
}

// An optional sub-object checked with `list`.
Status child(const json& o, const char* key, const std::string& where, Fields list) {
    auto it = o.find(key);
    return it == o.end() ? Status{} : fields(*it, at(where, key), list);
}

Status textureTransform(const json& info, const std::string& where) {
    auto ext = info.find("extensions");
    if (ext == info.end()) return {};
    return child(*ext, "KHR_texture_transform", at(where, "extensions"),
                 {{"offset", Kind::Numbers, 2}, {"rotation", Kind::Number}, {"scale", Kind::Numbers, 2},
                  {"texCoord", Kind::Index}});
}

Status textureInfo(const json& o, const char* key, const std::string& where, const char* factor = nullptr) {
    auto it = o.find(key);
    if (it == o.end()) return {};
    const std::string w = at(where, key);
    if (factor) PRISM_TRY(fields(*it, w, {{"index", Kind::Index, 0, true}, {"texCoord", Kind::Index}, {factor, Kind::Number}}));
    else PRISM_TRY(fields(*it, w, {{"index", Kind::Index, 0, true}, {"texCoord", Kind::Index}}));
    return textureTransform(*it, w);
}

Status material(const json& m, const std::string& w) {
    PRISM_TRY(fields(m, w, {{"pbrMetallicRoughness", Kind::Object}, {"normalTexture", Kind::Object},
                            {"occlusionTexture", Kind::Object}, {"emissiveTexture", Kind::Object},
                            {"emissiveFactor", Kind::Numbers, 3}, {"alphaMode", Kind::String},
                            {"alphaCutoff", Kind::Number}, {"doubleSided", Kind::Bool}}));
    if (auto pbr = m.find("pbrMetallicRoughness"); pbr != m.end()) {
        const std::string p = at(w, "pbrMetallicRoughness");
        PRISM_TRY(fields(*pbr, p, {{"baseColorFactor", Kind::Numbers, 4}, {"metallicFactor", Kind::Number},
                                   {"roughnessFactor", Kind::Number}}));
        PRISM_TRY(textureInfo(*pbr, "baseColorTexture", p));
        PRISM_TRY(textureInfo(*pbr, "metallicRoughnessTexture", p));
    }
    PRISM_TRY(textureInfo(m, "normalTexture", w, "scale"));
    PRISM_TRY(textureInfo(m, "occlusionTexture", w, "strength"));
    PRISM_TRY(textureInfo(m, "emissiveTexture", w));
    if (auto ext = m.find("extensions"); ext != m.end()) {
        const std::string e = at(w, "extensions");
        PRISM_TRY(child(*ext, "KHR_materials_emissive_strength", e, {{"emissiveStrength", Kind::Number}}));
        PRISM_TRY(child(*ext, "KHR_materials_ior", e, {{"ior", Kind::Number}}));
        PRISM_TRY(child(*ext, "KHR_materials_specular", e,
                        {{"specularFactor", Kind::Number}, {"specularColorFactor", Kind::Numbers, 3}}));
        if (auto spec = ext->find("KHR_materials_specular"); spec != ext->end()) {
            PRISM_TRY(textureInfo(*spec, "specularTexture", at(e, "KHR_materials_specular")));
            PRISM_TRY(textureInfo(*spec, "specularColorTexture", at(e, "KHR_materials_specular")));
        }
    }
    return {};
}

Status mesh(const json& m, const std::string& w) {
    PRISM_TRY(fields(m, w, {{"primitives", Kind::Objects, 0, true}, {"weights", Kind::Numbers}}));
    return each(m, "primitives", at(w, "primitives"), [](const json& p, const std::string& pw) -> Status {
        PRISM_TRY(fields(p, pw, {{"attributes", Kind::Object, 0, true}, {"indices", Kind::Index},
                                 {"material", Kind::Index}, {"mode", Kind::Index}, {"targets", Kind::Objects}}));
        const json& attributes = p["attributes"];
        for (auto a = attributes.begin(); a != attributes.end(); ++a)
            if (!isIndex(*a)) return fail("%s.attributes.%s: expected an integer >= 0", pw.c_str(), a.key().c_str());
        return {};
    });
}

Status accessor(const json& a, const std::string& w) {
    PRISM_TRY(fields(a, w, {{"bufferView", Kind::Index}, {"byteOffset", Kind::Index},
                            {"componentType", Kind::Index, 0, true}, {"normalized", Kind::Bool},
                            {"count", Kind::Index, 0, true}, {"type", Kind::String, 0, true},
                            {"max", Kind::Numbers}, {"min", Kind::Numbers}, {"sparse", Kind::Object}}));
    auto sparse = a.find("sparse");
    if (sparse == a.end()) return {};
    const std::string s = at(w, "sparse");
    PRISM_TRY(fields(*sparse, s, {{"count", Kind::Index, 0, true}, {"indices", Kind::Object, 0, true},
                                  {"values", Kind::Object, 0, true}}));
    PRISM_TRY(fields((*sparse)["indices"], at(s, "indices"),
                     {{"bufferView", Kind::Index, 0, true}, {"byteOffset", Kind::Index},
                      {"componentType", Kind::Index, 0, true}}));
    return fields((*sparse)["values"], at(s, "values"),
                  {{"bufferView", Kind::Index, 0, true}, {"byteOffset", Kind::Index}});
}

Status camera(const json& c, const std::string& w) {
    PRISM_TRY(fields(c, w, {{"type", Kind::String, 0, true}, {"perspective", Kind::Object},
                            {"orthographic", Kind::Object}}));
    PRISM_TRY(child(c, "perspective", w,
                    {{"aspectRatio", Kind::Number}, {"yfov", Kind::Number, 0, true}, {"zfar", Kind::Number},
                     {"znear", Kind::Number, 0, true}}));
    // The schema's exclusiveMinimum 0, checked here: tinygltf reads an aspectRatio of 0 as an absent one.
    if (const auto p = c.find("perspective"); p != c.end())
        if (const auto a = p->find("aspectRatio"); a != p->end() && !(a->get<double>() > 0))
            return fail("%s.perspective.aspectRatio: %g is not greater than 0", w.c_str(), a->get<double>());
    return child(c, "orthographic", w,
                 {{"xmag", Kind::Number, 0, true}, {"ymag", Kind::Number, 0, true}, {"zfar", Kind::Number, 0, true},
                  {"znear", Kind::Number, 0, true}});
}

Status node(const json& n, const std::string& w) {
    PRISM_TRY(fields(n, w, {{"camera", Kind::Index}, {"children", Kind::Indices}, {"skin", Kind::Index},
                            {"matrix", Kind::Numbers, 16}, {"mesh", Kind::Index}, {"rotation", Kind::Numbers, 4},
                            {"scale", Kind::Numbers, 3}, {"translation", Kind::Numbers, 3},
                            {"weights", Kind::Numbers}}));
    if (auto ext = n.find("extensions"); ext != n.end())
        PRISM_TRY(child(*ext, "KHR_lights_punctual", at(w, "extensions"), {{"light", Kind::Index, 0, true}}));
    // "A node MAY have either a matrix or any combination of translation/rotation/scale" (glTF 2.0, 3.5.3):
    // which one a reader takes is not defined, so a file giving both is refused rather than read one way.
    if (n.contains("matrix"))
        for (const char* trs : {"translation", "rotation", "scale"})
            if (n.contains(trs))
                return fail("%s: has both matrix and %s (glTF allows one or the other)", w.c_str(), trs);
    return {};
}

Status lights(const json& doc) {
    auto ext = doc.find("extensions");
    if (ext == doc.end()) return {};
    auto lp = ext->find("KHR_lights_punctual");
    if (lp == ext->end()) return {};
    const std::string w = "extensions.KHR_lights_punctual";
    PRISM_TRY(fields(*lp, w, {{"lights", Kind::Objects}}));
    Status types = each(*lp, "lights", at(w, "lights"), [](const json& l, const std::string& lw) -> Status {
        PRISM_TRY(fields(l, lw, {{"type", Kind::String, 0, true}, {"color", Kind::Numbers, 3},
                                 {"intensity", Kind::Number}, {"range", Kind::Number}, {"spot", Kind::Object}}));
        return child(l, "spot", lw, {{"innerConeAngle", Kind::Number}, {"outerConeAngle", Kind::Number}});
    });
    if (!types) return types;
    // A range, when present, must be > 0 (the extension's schema; absent means infinite). A range check, but
    // only here can it be made: tinygltf reads an absent range as 0, so "range": 0 had rendered as infinite.
    // The message is convertLight's for a range out of bounds.
    if (auto list = lp->find("lights"); list != lp->end())
        for (size_t i = 0; i < list->size(); ++i)
            if (auto r = (*list)[i].find("range"); r != (*list)[i].end() && !(r->get<double>() > 0))
                return fail("light %zu: range %g: expected a number > 0", i, r->get<double>());
    return {};
}

// Every number outside `extras` fits what tinygltf reads it into: an integer an int (a reference, an enum, a
// texCoord), except the sizes (byteOffset, byteLength, count, byteStride: size_t), and any other number a float.
// tinygltf had read a mesh index of 2^32 as mesh 0 and a translation of 1e39 as infinity, without a word. The
// path is built only for the message: a megabyte of accessor bounds is a walk, not string work.
class NumberRanges {
public:
    Status check(const json& v) {
        if (v.is_object()) {
            for (auto it = v.begin(); it != v.end(); ++it) {
                if (it.key() == "extras") continue;  // application data, which tinygltf keeps as it is
                path_.push_back({&it.key(), 0});
                PRISM_TRY(check(it.value()));
                path_.pop_back();
            }
        } else if (v.is_array()) {
            for (size_t i = 0; i < v.size(); ++i) {
                path_.push_back({nullptr, i});
                PRISM_TRY(check(v[i]));
                path_.pop_back();
            }
        } else if (v.is_number_integer() || v.is_number_unsigned()) {
            const bool size = sized();
            const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= (size ? UINT64_MAX : uint64_t(INT32_MAX))
                                                     : v.get<int64_t>() >= INT32_MIN;
            if (!fits)
                return fail("%s: %s is out of range (at most %d)", where().c_str(), v.dump().c_str(), INT32_MAX);
        } else if (v.is_number_float()) {
            const double d = v.get<double>();
            if (!(std::abs(d) <= double(std::numeric_limits<float>::max())))
                return fail("%s: %s is beyond single precision's range", where().c_str(), v.dump().c_str());
        }
        return {};
    }

private:
    struct Step {
        const std::string* key;  // null: an array element
        size_t index;
    };
    bool sized() const {
        for (auto s = path_.rbegin(); s != path_.rend(); ++s)
            if (s->key) return *s->key == "byteOffset" || *s->key == "byteLength" || *s->key == "count" ||
                               *s->key == "byteStride";
        return false;
    }
    std::string where() const {
        std::string w;
        for (const Step& s : path_) w += s.key ? (w.empty() ? "" : ".") + *s.key : "[" + std::to_string(s.index) + "]";
        return w;
    }
    std::vector<Step> path_;
};

// A uri (checked to be a string) without NUL, where a file name would end for the system: "a.bin\u0000x"
// had read a.bin.
Status noNul(const json& o, const std::string& w) {
    const auto uri = o.find("uri");
    if (uri != o.end() && uri->get_ref<const std::string&>().find('\0') != std::string::npos)
        return fail("%s.uri: a URI must not hold a NUL character (\\u0000)", w.c_str());
    return {};
}

// A primitive's attributes and morph targets name accessors that exist, used or not (the spec's rule):
// tinygltf reads only the ones it knows, so a dangling JOINTS_0 or _CUSTOM had passed unseen.
Status attributeAccessors(const json& doc) {
    const auto accessors = doc.find("accessors");
    const size_t count = accessors == doc.end() ? 0 : accessors->size();
    return each(doc, "meshes", "meshes", [&](const json& m, const std::string& mw) {
        return each(m, "primitives", at(mw, "primitives"), [&](const json& p, const std::string& pw) -> Status {
            auto check = [&](const json& set, const std::string& w) -> Status {
                if (!set.is_object()) return {};
                for (auto a = set.begin(); a != set.end(); ++a)
                    if (a->is_number_unsigned() && a->get<uint64_t>() >= count)
                        return fail("%s.%s: accessor %llu does not exist (%zu accessors)", w.c_str(),
                                    a.key().c_str(), (unsigned long long)a->get<uint64_t>(), count);
                return {};
            };
            PRISM_TRY(check(p["attributes"], at(pw, "attributes")));
            return each(p, "targets", at(pw, "targets"), check);
        });
    });
}

}  // namespace

Status validateJson(const json& doc) {
    if (!doc.is_object()) return fail("the document is not a JSON object");
    PRISM_TRY(NumberRanges{}.check(doc));
    PRISM_TRY(fields(doc, "glTF",
                     {{"asset", Kind::Object, 0, true}, {"scene", Kind::Index}, {"extensionsUsed", Kind::Strings},
                      {"extensionsRequired", Kind::Strings}, {"accessors", Kind::Objects},
                      {"animations", Kind::Objects}, {"buffers", Kind::Objects}, {"bufferViews", Kind::Objects},
                      {"cameras", Kind::Objects}, {"images", Kind::Objects}, {"materials", Kind::Objects},
                      {"meshes", Kind::Objects}, {"nodes", Kind::Objects}, {"samplers", Kind::Objects},
                      {"scenes", Kind::Objects}, {"skins", Kind::Objects}, {"textures", Kind::Objects}}));
    PRISM_TRY(fields(doc["asset"], "asset", {{"version", Kind::String, 0, true}, {"minVersion", Kind::String},
                                             {"generator", Kind::String}, {"copyright", Kind::String}}));
    PRISM_TRY(each(doc, "accessors", "accessors", accessor));
    PRISM_TRY(each(doc, "bufferViews", "bufferViews", [](const json& v, const std::string& w) {
        return fields(v, w, {{"buffer", Kind::Index, 0, true}, {"byteOffset", Kind::Index},
                             {"byteLength", Kind::Index, 0, true}, {"byteStride", Kind::Index},
                             {"target", Kind::Index}});
    }));
    PRISM_TRY(each(doc, "buffers", "buffers", [](const json& v, const std::string& w) {
        Status f = fields(v, w, {{"uri", Kind::String}, {"byteLength", Kind::Index, 0, true}});
        return f ? noNul(v, w) : f;
    }));
    PRISM_TRY(each(doc, "images", "images", [](const json& v, const std::string& w) {
        Status f = fields(v, w, {{"uri", Kind::String}, {"mimeType", Kind::String}, {"bufferView", Kind::Index}});
        return f ? noNul(v, w) : f;
    }));
    PRISM_TRY(each(doc, "samplers", "samplers", [](const json& v, const std::string& w) {
        return fields(v, w, {{"magFilter", Kind::Index}, {"minFilter", Kind::Index}, {"wrapS", Kind::Index},
                             {"wrapT", Kind::Index}});
    }));
    PRISM_TRY(each(doc, "textures", "textures", [](const json& v, const std::string& w) {
        return fields(v, w, {{"sampler", Kind::Index}, {"source", Kind::Index}});
    }));
    PRISM_TRY(each(doc, "materials", "materials", material));
    PRISM_TRY(each(doc, "meshes", "meshes", mesh));
    PRISM_TRY(each(doc, "nodes", "nodes", node));
    PRISM_TRY(each(doc, "scenes", "scenes", [](const json& v, const std::string& w) {
        return fields(v, w, {{"nodes", Kind::Indices}});
    }));
    PRISM_TRY(each(doc, "cameras", "cameras", camera));
    PRISM_TRY(attributeAccessors(doc));
    return lights(doc);
}

}  // namespace prism::scene::gltf
