// Helpers for prism_image's tests: scratch files (tests/support/scratch.h), byte files, and a log catcher.
#pragma once
#include <cstdint>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "core/files.h"
#include "core/log.h"
#include "scratch.h"

namespace prism::image::test {

using prism::test::scratchFile;

inline void writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline std::vector<uint8_t> bytesOf(const std::string& text) { return std::vector<uint8_t>(text.begin(), text.end()); }

// Collects warnings and errors while alive (and keeps them off stderr).
class LogCatcher {
public:
    LogCatcher() {
        previous_ = log::setSink([this](log::Level level, std::string_view text) {
            if (level < log::Level::Warn) return;
            std::lock_guard lock(mutex_);
            lines_.emplace_back(text);
        });
    }
    ~LogCatcher() { log::setSink(previous_); }
    std::vector<std::string> lines() {
        std::lock_guard lock(mutex_);
        return lines_;
    }

private:
    log::Sink previous_;
    std::mutex mutex_;
    std::vector<std::string> lines_;
};

}  // namespace prism::image::test
