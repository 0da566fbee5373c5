#include "core/log.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

namespace prism::log {
namespace {

Level levelFromEnv() {
    const char* e = std::getenv("PRISM_LOG");
    if (!e) return Level::Info;
    if (!std::strcmp(e, "debug")) return Level::Debug;
    if (!std::strcmp(e, "warn")) return Level::Warn;
    if (!std::strcmp(e, "error")) return Level::Error;
    if (!std::strcmp(e, "off")) return Level::Off;
    return Level::Info;
}

std::atomic<Level> g_level{levelFromEnv()};
std::mutex g_mutex;
Sink g_sink;
std::string g_program;  // with ": " appended when set

const char* prefix(Level l) {
    switch (l) {
        case Level::Debug: return "debug: ";
        case Level::Info: return "";
        case Level::Warn: return "warning: ";
        case Level::Error: return "error: ";
        default: return "";
    }
}

}  // namespace

namespace {
// The length of the well-formed UTF-8 sequence at text[i] (RFC 3629: no overlong forms, no surrogates, nothing
// past U+10FFFF), or 0.
size_t utf8Length(std::string_view text, size_t i) {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    size_t n = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // the range of the second byte
    if (c >= 0xc2 && c <= 0xdf) n = 2;
    else if (c >= 0xe0 && c <= 0xef) {
        n = 3;
        if (c == 0xe0) lo = 0xa0;       // overlong
        else if (c == 0xed) hi = 0x9f;  // surrogates
    } else if (c >= 0xf0 && c <= 0xf4) {
        n = 4;
        if (c == 0xf0) lo = 0x90;       // overlong
        else if (c == 0xf4) hi = 0x8f;  // past U+10FFFF
    } else {
        return 0;
    }
    if (i + n > text.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
    for (size_t k = 2; k < n; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return 0;
    return n;
}
}  // namespace

std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n' || c == '\r' || c == '\t') {
            out += ' ';
            ++i;
        } else if (c < 0x20 || c == 0x7f) {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
            ++i;
        } else if (c < 0x80) {
            out += char(c);
            ++i;
        } else if (const size_t n = utf8Length(text, i)) {
            out.append(text.substr(i, n));
            i += n;
        } else {  // not UTF-8 (a Latin-1 file name, a damaged file's bytes): spelled out like control bytes
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
            ++i;
        }
    }
    return out;
}

void setProgram(std::string name) {
    std::lock_guard lock(g_mutex);
    g_program = name.empty() ? std::string() : name + ": ";
}

void setLevel(Level l) { g_level = l; }
Level level() { return g_level; }

Sink setSink(Sink sink) {
    std::lock_guard lock(g_mutex);
    std::swap(sink, g_sink);
    return sink;
}

void write(Level l, const char* fmt, ...) {
    // Warnings and errors always reach a sink (the validation net must see them even when output is quiet).
    const bool belowLevel = l < g_level.load();
    std::lock_guard lock(g_mutex);
    if (belowLevel && !(g_sink && l >= Level::Warn)) return;
    va_list args;
    va_start(args, fmt);
    char stackBuf[512];
    va_list copy;
    va_copy(copy, args);
    int n = std::vsnprintf(stackBuf, sizeof stackBuf, fmt, copy);
    va_end(copy);
    std::string text;
    if (n >= int(sizeof stackBuf)) {
        text.resize(size_t(n));
        std::vsnprintf(text.data(), size_t(n) + 1, fmt, args);
    } else {
        text.assign(stackBuf, n > 0 ? size_t(n) : 0);
    }
    va_end(args);
    if (g_sink) {
        g_sink(l, text);
    } else {
        std::fprintf(stderr, "%s%s%s\n", g_program.c_str(), prefix(l), printable(text).c_str());
    }
}

}  // namespace prism::log
