// glTF accessors read into plain arrays, with every bound checked before a byte is touched: the accessor's
// elements must lie inside its bufferView and the view inside its buffer (else an error, never an out-of-range
// read), sparse substitution is applied (tinygltf parses it but leaves it to us), and an accessor without a
// bufferView starts as zeros. Integer components convert as the spec says: normalized ones with the
// spec's dequantisation formulas (e.g. SHORT: max(c / 32767, -1)), the others as plain numbers.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/result.h"
#include "scene/gltf_tinygltf.h"

namespace prism::scene::gltf {

// Limit on elements x components of one accessor: 2^28 floats are 1 GiB. Accessors with a bufferView are
// bounded by the file anyway; this stops a sparse-only or bufferView-less accessor from asking for terabytes.
inline constexpr uint64_t kMaxAccessorValues = 1ull << 28;

struct FloatArray {
    std::vector<float> values;  // count * components
    uint32_t components = 0;
    size_t count = 0;
};

// Accessor `index` as floats. `allowed` lists the component counts the caller accepts (1..4; matrices are not
// read here). `forceNormalized` treats integer components as normalized even without the flag (COLOR_0, whose
// integer forms the spec requires to be normalized).
Result<FloatArray> readFloats(const tinygltf::Model& model, int index, std::initializer_list<uint32_t> allowed,
                              bool forceNormalized = false);

// Accessor `index` as vertex indices: SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT.
Result<std::vector<uint32_t>> readIndices(const tinygltf::Model& model, int index);

// The bytes of bufferView `index`, checked against its buffer (embedded images).
Result<std::pair<const uint8_t*, size_t>> viewBytes(const tinygltf::Model& model, int index);

// Bytes per component (1, 2 or 4), 0 for an unknown component type; components per element, 0 if unknown.
uint32_t componentSize(int componentType);
uint32_t componentCount(int type);

}  // namespace prism::scene::gltf
