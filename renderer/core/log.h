// Logging: one line per message to stderr, with a level. Tests install a sink to watch messages (the validation
// net counts them). Thread-safe.
#pragma once
#include <functional>
#include <string>
#include <string_view>

namespace prism::log {

enum class Level { Debug = 0, Info = 1, Warn = 2, Error = 3, Off = 4 };

void setLevel(Level level);  // messages below it are dropped (default Info; PRISM_LOG=debug|info|warn|error)
Level level();

// Replaces the stderr writer; an empty function restores it. Returns the previous sink.
using Sink = std::function<void(Level, std::string_view)>;
Sink setSink(Sink sink);

// The tool whose name starts each stderr line ("prism-bake: warning: ..."), as its own messages do; set once at
// the start of main. Empty (the default): no name.
void setProgram(std::string name);

void write(Level level, const char* fmt, ...) __attribute__((format(printf, 2, 3)));

// `text` as one printable line: newlines, carriage returns and tabs become spaces, other control bytes (an
// escape sequence from a file name or a JSON key) "\xNN"; UTF-8 is kept, and bytes that are not UTF-8 (a
// Latin-1 file name, a damaged file's text) are "\xNN" too. What reaches stderr goes through it.
std::string printable(std::string_view text);

}  // namespace prism::log

#define PRISM_DEBUG(...) ::prism::log::write(::prism::log::Level::Debug, __VA_ARGS__)
#define PRISM_INFO(...) ::prism::log::write(::prism::log::Level::Info, __VA_ARGS__)
#define PRISM_WARN(...) ::prism::log::write(::prism::log::Level::Warn, __VA_ARGS__)
#define PRISM_ERROR(...) ::prism::log::write(::prism::log::Level::Error, __VA_ARGS__)
