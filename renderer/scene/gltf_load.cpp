// File -> tinygltf::Model. tinygltf parses; around it we (1) check a GLB's chunk layout ourselves before
// tinygltf sees it (its own check lets a BIN chunk run 8 bytes past the file), (2) check the JSON's version,
// required extensions and schema types first (scene/gltf_validate.h: tinygltf skips wrongly typed
// properties silently), and the sizes of data-URI buffers, and warn of keys an object repeats, (3) resolve
// external files only inside the model's directory tree (tinygltf also tries the current directory), (4) keep
// images encoded (our loader callback copies the bytes; prism_image decodes them later, in parallel), and (5)
// turn tinygltf's multi-line error text into one line.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <string_view>

#include "core/files.h"
#include "core/json_duplicate_keys.h"
#include "core/json_errors.h"
#include "core/log.h"
#include "scene/gltf_internal.h"
#include "scene/gltf_validate.h"

namespace prism::scene::gltf {

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A, kChunkBin = 0x004E4942;

uint32_t readU32(const uint8_t* p) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;  // GLB is little-endian, as is every target of this project
}

// The GLB container (glTF 2.0, "Binary glTF Layout"): 12-byte header, a JSON chunk, optionally a BIN chunk;
// every chunk is 8 bytes of length + type, then the payload, all inside the declared length.
Status checkGlb(const std::vector<uint8_t>& bytes) {
    if (bytes.size() < 20) return fail("truncated GLB header");
    const uint32_t version = readU32(&bytes[4]), length = readU32(&bytes[8]);
    if (version != 2) return fail("GLB version %u is not supported (2 only)", version);
    if (length > bytes.size()) return fail("truncated GLB (header says %u bytes, file has %zu)", length, bytes.size());
    const uint64_t jsonLength = readU32(&bytes[12]);
    if (readU32(&bytes[16]) != kChunkJson) return fail("GLB: first chunk is not JSON");
    if (jsonLength == 0 || 20 + jsonLength > length) return fail("GLB: JSON chunk exceeds the file");
    const uint64_t binStart = 20 + ((jsonLength + 3) & ~uint64_t(3));  // chunks are 4-byte aligned
    if (binStart + 8 <= length) {
        const uint64_t binLength = readU32(&bytes[binStart]);
        if (readU32(&bytes[binStart + 4]) == kChunkBin && binStart + 8 + binLength > length)
            return fail("GLB: BIN chunk exceeds the file");
    }
    return {};
}

// tinygltf's image callback: keep the encoded bytes (URI images) for prism_image. Images in a bufferView are
// read later from the view, after its bounds are checked (tinygltf hands us a pointer it never checked).
bool keepEncoded(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                 const unsigned char* bytes, int size, void* user) {
    auto* encoded = static_cast<std::vector<std::vector<uint8_t>>*>(user);
    if (index < 0 || size < 0) return false;
    if (size_t(index) >= encoded->size()) encoded->resize(size_t(index) + 1);
    if (image->bufferView < 0 && bytes) (*encoded)[size_t(index)].assign(bytes, bytes + size);
    return true;
}

// What tinygltf's file callbacks get: the model's directory, and the list of the files they let it read.
struct FileAccess {
    std::string base;
    std::vector<std::filesystem::path>* found;
    std::vector<std::pair<std::string, std::string>>* readErrors;
};

// External files: only paths under the model's directory (the URI is joined to it), never the current
// directory that tinygltf tries second. Each file found is one tinygltf reads next.
bool fileExistsUnderBase(const std::string& path, void* user) {
    const FileAccess& access = *static_cast<const FileAccess*>(user);
    if (path.compare(0, access.base.size(), access.base) != 0) return false;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    access.found->push_back(path);
    return true;
}

// Reads a file tinygltf asks for with this project's reader, whose reasons (an empty file, a permission) it keeps:
// tinygltf's own had said "File open error" alone, and an unreadable image had been called missing.
bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    const FileAccess& access = *static_cast<const FileAccess*>(user);
    auto bytes = readFile(path);
    std::string why;
    if (!bytes) {
        why = bytes.error();
        if (why.compare(0, path.size() + 2, path + ": ") == 0) why = why.substr(path.size() + 2);
    } else if (bytes->empty()) {
        why = "empty file";
    }
    if (!why.empty()) {
        access.readErrors->emplace_back(path, why);
        if (err) *err += "File read error : " + path + " : " + why + "\n";
        return false;
    }
    out->assign(bytes->begin(), bytes->end());
    return true;
}

std::string firstLine(const std::string& text) {
    size_t start = text.find_first_not_of(" \n\r\t");
    if (start == std::string::npos) return "";
    size_t end = text.find_first_of("\r\n", start);
    std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    while (!line.empty() && (line.back() == ' ' || line.back() == '.')) line.pop_back();
    return line;
}

// tinygltf's messages, made into this project's one-liners where we know them.
std::string translate(const std::string& err, const std::string& base) {
    std::string line = firstLine(err);
    // tinygltf quotes a bad data URI whole: megabytes of base64 on one line.
    constexpr size_t kMaxQuoted = 240;
    if (line.size() > kMaxQuoted) line = line.substr(0, kMaxQuoted) + "... (" + std::to_string(line.size()) + " bytes)";
    auto relative = [&](std::string p) {
        if (p.compare(0, base.size(), base) == 0) p = p.substr(base.size());
        while (!p.empty() && p.front() == '/') p.erase(0, 1);
        return p;
    };
    constexpr std::string_view notFound = "File not found : ";
    if (line.compare(0, notFound.size(), notFound) == 0) {
        const std::string uri = line.substr(notFound.size());
        // Files are read from the model's directory only (an absolute uri too), so an existing /abs/x.bin or
        // /dev/zero had been called missing without the reason.
        if (!uri.empty() && uri.front() == '/')
            return "missing buffer file '" + uri + "' (an absolute path: a glTF's files are read from its own directory)";
        return "missing buffer file '" + uri + "'";
    }
    if (line == "File not found :") return "missing buffer file (a buffer's uri names no file)";
    // readWholeFile's "File read error : PATH : why", after tinygltf's own "File read error : URI : ".
    constexpr std::string_view readError = "File read error : ";
    if (line.compare(0, readError.size(), readError) == 0) {
        const std::string rest = line.substr(line.rfind(readError) + readError.size());
        const size_t sep = rest.rfind(" : ");
        if (sep != std::string::npos) return "buffer file '" + relative(rest.substr(0, sep)) + "': " + rest.substr(sep + 3);
    }
    constexpr std::string_view mismatch = "File size mismatch : ";
    if (line.compare(0, mismatch.size(), mismatch) == 0) {
        // "File size mismatch : PATH, requestedBytes N, but got M"
        std::string rest = line.substr(mismatch.size());
        const size_t comma = rest.find(", requestedBytes ");
        if (comma != std::string::npos) {
            const std::string numbers = rest.substr(comma + 17);
            const size_t got = numbers.find(", but got ");
            if (got != std::string::npos)
                return "buffer file '" + relative(rest.substr(0, comma)) + "' has " + numbers.substr(got + 10) +
                       " bytes, its byteLength is " + numbers.substr(0, got);
        }
    }
    if (line.empty()) return "invalid glTF";
    return "invalid glTF: " + line;
}

// The bytes tinygltf's base64 decoder makes of `payload`, counted without decoding: it reads up to the first
// '=' or other character outside the alphabet (is_base64 in tiny_gltf.h), 3 bytes per 4 characters.
size_t base64AlphabetRun(std::string_view payload) {
    auto inAlphabet = [](unsigned char c) { return std::isalnum(c) || c == '+' || c == '/'; };
    size_t n = 0;
    while (n < payload.size() && inAlphabet(static_cast<unsigned char>(payload[n]))) ++n;
    return n;
}
size_t base64DecodedSize(std::string_view payload) {
    const size_t n = base64AlphabetRun(payload);
    return n / 4 * 3 + (n % 4 ? n % 4 - 1 : 0);
}

// A buffer's data URI must decode to exactly its byteLength, as tinygltf requires. Said as an external file's
// size is ("buffer file 'x.bin' has N bytes, its byteLength is M", translate below): tinygltf's own message
// quotes the URI and not the sizes. `doc` is validated (byteLength an integer >= 0, uri a string).
Status checkDataUriBuffers(const nlohmann::json& doc) {
    const auto buffers = doc.find("buffers");
    if (buffers == doc.end()) return {};
    for (size_t i = 0; i < buffers->size(); ++i) {
        const nlohmann::json& buffer = (*buffers)[i];
        const auto uri = buffer.find("uri"), length = buffer.find("byteLength");
        if (uri == buffer.end() || length == buffer.end()) continue;
        const std::string& text = uri->get_ref<const std::string&>();
        if (!tinygltf::IsDataURI(text)) {
            // tinygltf looks for any other URI as a file, so a data URI it does not decode (another media type,
            // not base64) had been reported as a "missing buffer file" named by its whole text.
            if (text.compare(0, 5, "data:") != 0) continue;
            const size_t end = text.find(',');
            return fail("buffer %zu: data URI '%s' is not read (only base64 ones of type "
                        "application/octet-stream or application/gltf-buffer are)",
                        i, log::printable(text.substr(0, std::min<size_t>(end == std::string::npos ? 40 : end + 1, 40))).c_str());
        }
        const std::string_view payload = std::string_view(text).substr(text.find(',') + 1);
        // Base64 is the alphabet, then at most two '=' to end it: tinygltf decodes up to the first other
        // character and drops the rest, so "AAAA!!!!garbage" had loaded as three bytes without a word.
        const size_t alphabet = base64AlphabetRun(payload);
        size_t end = alphabet;
        while (end < payload.size() && end - alphabet < 2 && payload[end] == '=') ++end;
        if (end != payload.size())
            return fail("buffer %zu: data URI: %s at base64 character %zu", i,
                        payload[end] == '=' ? "'=' beyond the padding"
                                            : ("'" + log::printable(std::string(1, payload[end])) + "' is not base64").c_str(),
                        end);
        const size_t bytes = base64DecodedSize(payload);
        const uint64_t byteLength = length->get<uint64_t>();
        if (bytes != byteLength)
            return fail("buffer %zu: data URI has %zu bytes, its byteLength is %llu", i, bytes,
                        static_cast<unsigned long long>(byteLength));
    }
    return {};
}

// nlohmann's own document builder, the one nlohmann::json::parse runs (the same document, the same exceptions),
// which also tells DuplicateKeys the structure. A parse callback would do that too, but makes nlohmann use its
// callback builder: 8.7 MB of glTF JSON took 370 ms to parse instead of 109 (this: the plain parse's time).
// nlohmann::detail is not nlohmann's documented API; the class has kept this shape since 3.2.
class DocumentAndDuplicateKeys : public nlohmann::detail::json_sax_dom_parser<nlohmann::json> {
    using Base = nlohmann::detail::json_sax_dom_parser<nlohmann::json>;

public:
    DocumentAndDuplicateKeys(nlohmann::json& doc, DuplicateKeys& keys) : Base(doc), keys_(keys) {}
    bool null() { return keys_.value(), Base::null(); }
    bool boolean(bool v) { return keys_.value(), Base::boolean(v); }
    bool number_integer(number_integer_t v) { return keys_.value(), Base::number_integer(v); }
    bool number_unsigned(number_unsigned_t v) { return keys_.value(), Base::number_unsigned(v); }
    bool number_float(number_float_t v, const string_t& s) { return keys_.value(), Base::number_float(v, s); }
    bool string(string_t& v) { return keys_.value(), Base::string(v); }
    bool binary(binary_t& v) { return keys_.value(), Base::binary(v); }
    bool start_object(std::size_t n) { return deeper() && (keys_.start(true), Base::start_object(n)); }
    bool key(string_t& k) { return keys_.key(k), Base::key(k); }
    bool end_object() { return --depth_, keys_.end(), Base::end_object(); }
    bool start_array(std::size_t n) { return deeper() && (keys_.start(false), Base::start_array(n)); }
    bool end_array() { return --depth_, keys_.end(), Base::end_array(); }

    // Objects and arrays nest at most kMaxDepth deep: tinygltf converts extras and extensions recursively, and
    // 50,000 levels of nested arrays (a 100 KB file) had overflowed its stack. The parse stops at the first
    // level beyond, with tooDeep() set.
    static constexpr int kMaxDepth = 512;
    bool tooDeep() const { return tooDeep_; }

private:
    bool deeper() {
        tooDeep_ = ++depth_ > kMaxDepth;
        return !tooDeep_;
    }
    DuplicateKeys& keys_;
    int depth_ = 0;
    bool tooDeep_ = false;
};

// asset.minVersion, the oldest glTF an asset can be read as: a client MUST NOT load an asset whose minVersion
// it does not support (glTF 2.0, "Versioning"), and this importer reads 2.0. So a 2.1 asset loads without a
// minVersion or with 2.0 (minor versions add only what older readers may ignore), and not with 2.1. A
// minVersion that is not a string is validateJson's to name.
Status checkMinVersion(const nlohmann::json& doc) {
    if (!doc.is_object() || !doc.contains("asset") || !doc["asset"].is_object()) return {};
    const auto it = doc["asset"].find("minVersion");
    if (it == doc["asset"].end() || !it->is_string()) return {};
    const std::string& v = it->get_ref<const std::string&>();
    // 2.0 as the schema's "<major>.<minor>" (digits, a dot, digits) writes it, leading zeros allowed ("02.00").
    const size_t dot = v.find('.');
    const std::string_view major = std::string_view(v).substr(0, dot);
    const std::string_view minor = dot == std::string::npos ? "" : std::string_view(v).substr(dot + 1);
    const size_t significant = major.find_first_not_of('0');
    if (significant != std::string_view::npos && major.substr(significant) == "2" && !minor.empty() &&
        minor.find_first_not_of('0') == std::string_view::npos)
        return {};
    return fail("glTF minVersion %s is not supported (2.0 only)", v.c_str());
}

// The checks tinygltf does not make, on the document it is about to parse. Keys an object gives twice (glTF
// requires them unique; tinygltf, like this parse, keeps the last value) are one warning naming `file`, found in
// this same parse.
Status precheck(const char* text, size_t length, const std::filesystem::path& file) {
    nlohmann::json doc;
    DuplicateKeys duplicates;
    try {
        DocumentAndDuplicateKeys sax(doc, duplicates);
        if (!nlohmann::json::sax_parse(text, text + length, &sax)) {
            if (sax.tooDeep())
                return fail("invalid JSON: nested deeper than %d objects and arrays", DocumentAndDuplicateKeys::kMaxDepth);
            return fail("invalid JSON");  // a syntax error throws first
        }
    } catch (const nlohmann::json::exception& e) {
        return fail("invalid JSON: %s", jsonErrorMessage(e.what()).c_str());
    }
    duplicates.warn(file);
    // The version first: a glTF 1.0 file fails 2.0's schema in ways that would hide the real reason.
    // (Old exporters wrote the 1.0 version as a number.)
    if (doc.is_object() && doc.contains("asset") && doc["asset"].is_object() && doc["asset"].contains("version") &&
        (doc["asset"]["version"].is_string() || doc["asset"]["version"].is_number())) {
        const nlohmann::json& v = doc["asset"]["version"];
        const std::string version = v.is_string() ? v.get<std::string>() : v.dump();
        if (version.compare(0, 2, "2.") != 0)
            return fail("glTF version %s is not supported (2.x only)", version.c_str());
    }
    PRISM_TRY(checkMinVersion(doc));
    PRISM_TRY(validateJson(doc));
    if (auto it = doc.find("extensionsRequired"); it != doc.end())
        for (const auto& e : *it)
            if (!isSupportedExtension(e.get<std::string>()))
                return fail("required extension %s is not supported", e.get<std::string>().c_str());
    return checkDataUriBuffers(doc);
}

}  // namespace

Result<Loaded> load(const std::filesystem::path& path) {
    auto bytes = readFile(path);
    if (!bytes) {
        // readFile names the file itself; importGltf adds the name again, so keep only the problem.
        std::string msg = bytes.error();
        const std::string prefix = path.string() + ": ";
        if (msg.compare(0, prefix.size(), prefix) == 0) msg = msg.substr(prefix.size());
        return Error{msg};
    }
    if (bytes->size() >= 0xFFFFFFFFull) return fail("file too large (4 GiB or more)");
    if (bytes->empty()) return fail("empty file");

    std::error_code ec;
    std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
    std::string base = dir.lexically_normal().string();
    while (base.size() > 1 && base.back() == '/') base.pop_back();

    Loaded out;
    tinygltf::TinyGLTF parser;
    parser.SetImageLoader(&keepEncoded, &out.encoded);
    FileAccess access{base, &out.files, &out.readErrors};
    tinygltf::FsCallbacks fsCallbacks{&fileExistsUnderBase, &tinygltf::ExpandFilePath, &readWholeFile,
                                      &tinygltf::WriteWholeFile, &access};
    parser.SetFsCallbacks(fsCallbacks);

    std::string err, warn;
    bool ok = false;
    const bool glb = bytes->size() >= 4 && readU32(bytes->data()) == kGlbMagic;
    try {
        if (glb) {
            PRISM_TRY(checkGlb(*bytes));
            PRISM_TRY(precheck(reinterpret_cast<const char*>(bytes->data()) + 20, readU32(&(*bytes)[12]), path));
            ok = parser.LoadBinaryFromMemory(&out.model, &err, &warn, bytes->data(), unsigned(bytes->size()), base);
        } else {
            PRISM_TRY(precheck(reinterpret_cast<const char*>(bytes->data()), bytes->size(), path));
            ok = parser.LoadASCIIFromString(&out.model, &err, &warn, reinterpret_cast<const char*>(bytes->data()),
                                            unsigned(bytes->size()), base);
        }
    } catch (const std::exception& e) {  // tinygltf catches nlohmann's parse errors, not every type error
        return fail("invalid glTF: %s", e.what());
    }
    if (!warn.empty()) PRISM_DEBUG("%s: tinygltf: %s", path.c_str(), firstLine(warn).c_str());
    if (!ok) return Error{translate(err, base)};
    out.encoded.resize(out.model.images.size());
    return out;
}

}  // namespace prism::scene::gltf
