// Polls files for changes (modification time and size), for hot reload of shaders, the scene file and the
// environment. Polling rather than inotify: portable, cheap at a few dozen files, and robust to editors that
// replace a file by renaming a new one over it.
#pragma once
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace prism::window {

class FileWatcher {
public:
    // Replaces the watched set; the current state of each file is the baseline (no change reported for it).
    void watch(const std::vector<std::filesystem::path>& files);
    // Adds every file under `dir` (recursively) whose extension is one of `extensions` (".frag", ...).
    void watchTree(const std::filesystem::path& dir, const std::vector<std::string>& extensions);
    // Files changed (or created, or removed) since the last call or watch(); at most every `interval`.
    std::vector<std::filesystem::path> poll(std::chrono::milliseconds interval = std::chrono::milliseconds(200));
    // Takes the files' current state as the baseline (after the program wrote one of them itself).
    void rebase();

private:
    struct Entry {
        std::filesystem::path path;
        std::filesystem::file_time_type mtime{};
        uintmax_t size = 0;
        bool exists = false;
    };
    static Entry stat(const std::filesystem::path& path);
    std::vector<Entry> entries_;
    std::chrono::steady_clock::time_point last_{};
};

}  // namespace prism::window
