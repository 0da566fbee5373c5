// Test helper: builds small glTF files in memory (JSON + one binary buffer) and writes them as .gltf with a
// base64 data URI, .gltf + external .bin, or .glb, so every test states its input exactly.
#pragma once
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scratch.h"

namespace prism::test {

namespace fs = std::filesystem;
using json = nlohmann::json;

// glTF enums used by the tests.
enum : int { kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126 };

std::string base64(const std::vector<uint8_t>& bytes);
std::vector<uint8_t> readBytes(const fs::path& path);
void writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes);
void writeText(const fs::path& path, const std::string& text);

class GltfBuilder {
public:
    GltfBuilder();
    json j;                 // the document (asset is set; buffers are added when written)
    std::vector<uint8_t> bin;  // buffer 0

    // Appends raw bytes (4-byte aligned) as a new bufferView; returns its index.
    int view(const void* data, size_t bytes, size_t stride = 0);
    template <class T>
    int view(const std::vector<T>& v, size_t stride = 0) { return view(v.data(), v.size() * sizeof(T), stride); }
    // An accessor on `view` (-1: none).
    int accessor(int view, int componentType, size_t count, const char* type, bool normalized = false,
                 size_t byteOffset = 0);
    // A tightly packed view + accessor of `values`.
    template <class T>
    int data(const std::vector<T>& values, int componentType, const char* type, size_t components,
             bool normalized = false) {
        return accessor(view(values), componentType, values.size() / components, type, normalized);
    }
    // Adds a mesh with one primitive and a node using it; returns the mesh index.
    int meshNode(const json& primitive, const json& node = json::object());

    enum class Buffers { DataUri, External, Glb };
    // Writes NAME.gltf (or NAME.glb) in dir; External also writes NAME.bin.
    fs::path write(const fs::path& dir, const std::string& name, Buffers mode = Buffers::DataUri) const;
};

// A triangle's positions in the XY plane, as float VEC3 data.
inline std::vector<float> trianglePositions() { return {0, 0, 0, 1, 0, 0, 0, 1, 0}; }

}  // namespace prism::test

#include "core/log.h"

namespace prism::test {

// Collects warnings while alive (and keeps them off stderr).
struct LogCapture {
    std::vector<std::string> warnings;
    log::Sink previous;
    LogCapture() {
        previous = log::setSink([this](log::Level level, std::string_view text) {
            if (level == log::Level::Warn) warnings.emplace_back(text);
        });
    }
    ~LogCapture() { log::setSink(previous); }
};

}  // namespace prism::test
