#include "scene/gltf_accessors.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace prism::scene::gltf {

namespace {

// A resolved bufferView: its bytes inside the buffer, and its declared stride (0 = tightly packed).
struct View {
    const uint8_t* data = nullptr;
    size_t length = 0;
    size_t stride = 0;
};

Result<View> resolveView(const tinygltf::Model& model, int index) {
    if (index < 0 || size_t(index) >= model.bufferViews.size()) return fail("bufferView %d does not exist", index);
    const tinygltf::BufferView& bv = model.bufferViews[size_t(index)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
        return fail("bufferView %d: buffer %d does not exist", index, bv.buffer);
    const std::vector<unsigned char>& data = model.buffers[size_t(bv.buffer)].data;
    // Written so that nothing can overflow: offset first, then the length against what is left.
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
        return fail("bufferView %d (offset %zu, length %zu) exceeds buffer %d (%zu bytes)", index, bv.byteOffset,
                    bv.byteLength, bv.buffer, data.size());
    return View{data.data() + bv.byteOffset, bv.byteLength, bv.byteStride};
}

// One component at p, converted. Normalized integers use the glTF 2.0 spec's dequantisation table
// (f = max(c / (2^(b-1) - 1), -1) for signed b-bit c, f = c / (2^b - 1) for unsigned).
inline float toFloat(const uint8_t* p, int componentType, bool normalized) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(*p) / 255.0f : float(*p);
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? float(v) / 65535.0f : float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            // The spec allows normalized only for 8/16-bit types; a normalized UNSIGNED_INT gets the same
            // formula rather than an error (harmless, and what the formula means).
            uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? float(double(v) / 4294967295.0) : float(v);
        }
        default: {  // FLOAT (validated by the caller)
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
    }
}

inline uint32_t toIndex(const uint8_t* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        default: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
    }
}

// The element layout of an accessor, validated against its bufferView; elementAt(i) is then always in range.
struct Elements {
    const uint8_t* data = nullptr;  // null: no bufferView (all zeros before sparse substitution)
    size_t stride = 0;
    uint32_t components = 0, componentBytes = 0;
    const uint8_t* elementAt(size_t i) const { return data + i * stride; }
};

Result<Elements> layout(const tinygltf::Model& model, int index) {
    if (index < 0 || size_t(index) >= model.accessors.size()) return fail("accessor %d does not exist", index);
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    Elements e;
    e.componentBytes = componentSize(a.componentType);
    e.components = componentCount(a.type);
    if (!e.componentBytes) return fail("accessor %d: invalid componentType %d", index, a.componentType);
    if (!e.components) return fail("accessor %d: invalid type", index);
    if (uint64_t(a.count) * e.components > kMaxAccessorValues)
        return fail("accessor %d: absurd count %zu", index, a.count);
    const size_t elementBytes = size_t(e.components) * e.componentBytes;
    e.stride = elementBytes;
    if (a.bufferView < 0) return e;  // zeros (+ sparse)

    auto view = resolveView(model, a.bufferView);
    if (!view) return fail("accessor %d: %s", index, view.error().c_str());
    if (view->stride) {
        // The spec: a multiple of the component size, 4..252; smaller than an element would overlap elements.
        if (view->stride < elementBytes || view->stride > 252 || view->stride % e.componentBytes)
            return fail("accessor %d: invalid byteStride %zu for %zu-byte elements", index, view->stride,
                        elementBytes);
        e.stride = view->stride;
    }
    if (a.count == 0) return e;
    // offset + stride * (count - 1) + elementBytes <= view length, in 64 bits (count and stride are bounded).
    const uint64_t end = uint64_t(a.byteOffset) + uint64_t(e.stride) * (a.count - 1) + elementBytes;
    if (a.byteOffset > view->length || end > view->length)
        return fail("accessor %d: byteOffset %zu + %zu elements of stride %zu exceed bufferView %d (%zu bytes)",
                    index, a.byteOffset, a.count, e.stride, a.bufferView, view->length);
    e.data = view->data + a.byteOffset;
    return e;
}

// Sparse substitution: calls write(targetIndex, valueBytes) for each of the sparse.count pairs, every range
// checked first.
template <class Write>
Status applySparse(const tinygltf::Model& model, int index, const Elements& e, Write&& write) {
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    if (!a.sparse.isSparse) return {};
    const auto& sp = a.sparse;
    if (sp.count < 1 || size_t(sp.count) > a.count)
        return fail("accessor %d: sparse count %d outside 1..%zu", index, sp.count, a.count);
    const int it = sp.indices.componentType;
    if (it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        it != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return fail("accessor %d: invalid sparse indices componentType %d", index, it);
    auto iv = resolveView(model, sp.indices.bufferView);
    if (!iv) return fail("accessor %d: sparse indices: %s", index, iv.error().c_str());
    auto vv = resolveView(model, sp.values.bufferView);
    if (!vv) return fail("accessor %d: sparse values: %s", index, vv.error().c_str());
    const size_t indexBytes = componentSize(it), elementBytes = size_t(e.components) * e.componentBytes;
    const uint64_t count = uint64_t(sp.count);
    if (sp.indices.byteOffset < 0 || uint64_t(sp.indices.byteOffset) + count * indexBytes > iv->length)
        return fail("accessor %d: sparse indices exceed bufferView %d", index, sp.indices.bufferView);
    if (sp.values.byteOffset < 0 || uint64_t(sp.values.byteOffset) + count * elementBytes > vv->length)
        return fail("accessor %d: sparse values exceed bufferView %d", index, sp.values.bufferView);
    const uint8_t* indices = iv->data + sp.indices.byteOffset;
    const uint8_t* values = vv->data + sp.values.byteOffset;
    for (size_t i = 0; i < size_t(count); ++i) {
        const uint32_t target = toIndex(indices + i * indexBytes, it);
        if (target >= a.count)
            return fail("accessor %d: sparse index %u >= count %zu", index, target, a.count);
        write(target, values + i * elementBytes);
    }
    return {};
}

}  // namespace

uint32_t componentSize(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;  // INT (5124) and DOUBLE are not glTF 2.0 accessor types
    }
}

uint32_t componentCount(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}

Result<FloatArray> readFloats(const tinygltf::Model& model, int index, std::initializer_list<uint32_t> allowed,
                              bool forceNormalized) {
    // The type first, as for indices: a VEC2 where a VEC3 belongs is the problem, not the bounds its
    // elements would have at the wrong size.
    if (index >= 0 && size_t(index) < model.accessors.size()) {
        const tinygltf::Accessor& a = model.accessors[size_t(index)];
        if (a.type == TINYGLTF_TYPE_MAT2 || a.type == TINYGLTF_TYPE_MAT3 || a.type == TINYGLTF_TYPE_MAT4)
            return fail("accessor %d: matrix type where a scalar or vector is expected", index);
        const uint32_t components = componentCount(a.type);
        if (components && std::find(allowed.begin(), allowed.end(), components) == allowed.end())
            return fail("accessor %d: %u components per element are not allowed here", index, components);
    }
    auto e = layout(model, index);
    if (!e) return std::move(e).takeError();
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    const bool normalized = a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && (a.normalized || forceNormalized);

    FloatArray out;
    out.components = e->components;
    out.count = a.count;
    out.values.assign(a.count * e->components, 0.0f);
    const uint32_t n = e->components, cb = e->componentBytes;
    if (e->data) {
        float* dst = out.values.data();
        for (size_t i = 0; i < a.count; ++i) {
            const uint8_t* src = e->elementAt(i);
            for (uint32_t c = 0; c < n; ++c) *dst++ = toFloat(src + c * cb, a.componentType, normalized);
        }
    }
    PRISM_TRY(applySparse(model, index, *e, [&](uint32_t target, const uint8_t* src) {
        for (uint32_t c = 0; c < n; ++c)
            out.values[size_t(target) * n + c] = toFloat(src + c * cb, a.componentType, normalized);
    }));
    return out;
}

// The type and component type of an index accessor, checked before its layout: a FLOAT or VEC3 accessor's
// bounds are those of elements of another size, and a message about them ("6 elements of stride 4 exceed
// bufferView 3") had hidden the real problem. An accessor that does not exist is layout's to name.
Status checkIndexType(const tinygltf::Model& model, int index) {
    if (index < 0 || size_t(index) >= model.accessors.size()) return {};
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    if (a.type != TINYGLTF_TYPE_SCALAR) return fail("accessor %d: indices must be SCALAR", index);
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return fail("accessor %d: indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT (got %d)", index,
                    a.componentType);
    return {};
}

Result<std::vector<uint32_t>> readIndices(const tinygltf::Model& model, int index) {
    PRISM_TRY(checkIndexType(model, index));
    auto e = layout(model, index);
    if (!e) return std::move(e).takeError();
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    std::vector<uint32_t> out(a.count, 0u);
    if (e->data)
        for (size_t i = 0; i < a.count; ++i) out[i] = toIndex(e->elementAt(i), a.componentType);
    PRISM_TRY(applySparse(model, index, *e,
                          [&](uint32_t target, const uint8_t* src) { out[target] = toIndex(src, a.componentType); }));
    return out;
}

Result<std::pair<const uint8_t*, size_t>> viewBytes(const tinygltf::Model& model, int index) {
    auto view = resolveView(model, index);
    if (!view) return std::move(view).takeError();
    return std::pair<const uint8_t*, size_t>{view->data, view->length};
}

}  // namespace prism::scene::gltf
