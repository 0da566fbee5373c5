#include "gltf_builder.h"

#include <fstream>

namespace prism::test {

std::string base64(const std::vector<uint8_t>& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < in.size(); i += 3) {
        const uint32_t b = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) |
                           (i + 2 < in.size() ? in[i + 2] : 0);
        out += t[b >> 18 & 63];
        out += t[b >> 12 & 63];
        out += i + 1 < in.size() ? t[b >> 6 & 63] : '=';
        out += i + 2 < in.size() ? t[b & 63] : '=';
    }
    return out;
}

std::vector<uint8_t> readBytes(const fs::path& path) {
    std::ifstream f(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

void writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
}

GltfBuilder::GltfBuilder() {
    j["asset"] = {{"version", "2.0"}};
    j["bufferViews"] = json::array();
    j["accessors"] = json::array();
}

int GltfBuilder::view(const void* data, size_t bytes, size_t stride) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    const auto* p = static_cast<const uint8_t*>(data);
    bin.insert(bin.end(), p, p + bytes);
    j["bufferViews"].push_back(v);
    return int(j["bufferViews"].size()) - 1;
}

int GltfBuilder::accessor(int viewIndex, int componentType, size_t count, const char* type, bool normalized,
                          size_t byteOffset) {
    json a = {{"componentType", componentType}, {"count", count}, {"type", type}};
    if (viewIndex >= 0) a["bufferView"] = viewIndex;
    if (byteOffset) a["byteOffset"] = byteOffset;
    if (normalized) a["normalized"] = true;
    j["accessors"].push_back(a);
    return int(j["accessors"].size()) - 1;
}

int GltfBuilder::meshNode(const json& primitive, const json& node) {
    j["meshes"].push_back({{"primitives", json::array({primitive})}});
    const int mesh = int(j["meshes"].size()) - 1;
    json n = node;
    n["mesh"] = mesh;
    j["nodes"].push_back(n);
    if (!j.contains("scenes")) j["scenes"] = json::array({{{"nodes", json::array()}}});
    j["scenes"][0]["nodes"].push_back(int(j["nodes"].size()) - 1);
    return mesh;
}

fs::path GltfBuilder::write(const fs::path& dir, const std::string& name, Buffers mode) const {
    json doc = j;
    std::vector<uint8_t> data = bin;
    while (data.size() % 4) data.push_back(0);
    if (!data.empty()) {
        json buffer = {{"byteLength", data.size()}};
        if (mode == Buffers::DataUri) buffer["uri"] = "data:application/octet-stream;base64," + base64(data);
        if (mode == Buffers::External) {
            buffer["uri"] = name + ".bin";
            writeBytes(dir / (name + ".bin"), data);
        }
        doc["buffers"] = json::array({buffer});
    }
    if (mode != Buffers::Glb) {
        fs::path path = dir / (name + ".gltf");
        writeText(path, doc.dump(1));
        return path;
    }
    std::string text = doc.dump();
    while (text.size() % 4) text += ' ';
    std::vector<uint8_t> glb;
    auto u32 = [&](uint32_t v) {
        for (int i = 0; i < 4; ++i) glb.push_back(uint8_t(v >> (8 * i)));
    };
    const uint32_t total = 12 + 8 + uint32_t(text.size()) + (data.empty() ? 0 : 8 + uint32_t(data.size()));
    u32(0x46546C67), u32(2), u32(total);
    u32(uint32_t(text.size())), u32(0x4E4F534A);
    glb.insert(glb.end(), text.begin(), text.end());
    if (!data.empty()) {
        u32(uint32_t(data.size())), u32(0x004E4942);
        glb.insert(glb.end(), data.begin(), data.end());
    }
    fs::path path = dir / (name + ".glb");
    writeBytes(path, glb);
    return path;
}

}  // namespace prism::test
