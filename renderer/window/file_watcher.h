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
    // Replaces the watched set. A file newly watched has its current state as the baseline (no change reported
    // for it); one watched already keeps its own, so that a change of it not reported yet still is (the scene
    // file edited just before a dropped HDR replaced the environment file watched beside it).
    void watch(const std::vector<std::filesystem::path>& files);
    // Adds every file under `dir` (recursively) whose extension is one of `extensions` (".frag", ...).
    void watchTree(const std::filesystem::path& dir, const std::vector<std::string>& extensions);
    // Files changed (or created, or removed) since they were last reported or watch(); at most every `interval`.
    // Reported only by a poll that saw no file change since the one before: an editor's save in several writes
    // is then reloaded once, whole, and files saved together (a scene file and its HDR) are reported together
    // (a script's waitReload had ended at the first of two reloads). So an edit is seen 1-2 intervals later.
    std::vector<std::filesystem::path> poll(std::chrono::milliseconds interval = std::chrono::milliseconds(200));
    // Takes the files' current state as the baseline (after the program wrote one of them itself).
    void rebase();

private:
    struct State {
        std::filesystem::file_time_type mtime{};
        uintmax_t size = 0;
        bool exists = false;
        bool operator==(const State&) const = default;
    };
    struct Entry {
        std::filesystem::path path;
        State reported;  // as last reported (or at watch() / rebase())
        State seen;      // at the last poll
    };
    static State stat(const std::filesystem::path& path);
    void add(const std::filesystem::path& path);
    std::vector<Entry> entries_;
    std::chrono::steady_clock::time_point last_{};
};

}  // namespace prism::window
