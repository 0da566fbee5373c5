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

std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '\n' || c == '\r' || c == '\t') {
            out += ' ';
        } else if (c < 0x20 || c == 0x7f) {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        } else {
            out += ch;
        }
    }
    return out;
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
        std::fprintf(stderr, "%s%s\n", prefix(l), printable(text).c_str());
    }
}

}  // namespace prism::log
