// Structural check of a glTF 2.0 JSON document against the core schema's types, before tinygltf reads it.
// tinygltf silently skips a property of the wrong type ("scale": "not a number", "primitives": {...}, an index
// of -1), which would render a broken file as if it were fine; here each is an error naming the property:
// "materials[0].normalTexture.scale: expected a number". Only types, required properties and array lengths
// are checked, and that every number fits what tinygltf reads it into (an int, a size_t, a float) and that
// attributes name accessors that exist; other references and ranges are checked where they are used (gltf.cpp,
// gltf_accessors.cpp).
#pragma once
#include <nlohmann/json.hpp>

#include "core/result.h"

namespace prism::scene::gltf {

Status validateJson(const nlohmann::json& document);

}  // namespace prism::scene::gltf
