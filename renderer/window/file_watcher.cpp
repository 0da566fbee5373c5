#include "window/file_watcher.h"

#include <algorithm>

namespace prism::window {

FileWatcher::Entry FileWatcher::stat(const std::filesystem::path& path) {
    Entry e;
    e.path = path;
    std::error_code ec;
    e.mtime = std::filesystem::last_write_time(path, ec);
    if (ec) return e;
    e.size = std::filesystem::file_size(path, ec);
    e.exists = !ec;
    return e;
}

void FileWatcher::watch(const std::vector<std::filesystem::path>& files) {
    entries_.clear();
    for (const auto& f : files)
        if (std::none_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.path == f; }))
            entries_.push_back(stat(f));
}

void FileWatcher::watchTree(const std::filesystem::path& dir, const std::vector<std::string>& extensions) {
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        const std::string ext = it->path().extension().string();
        if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) continue;
        if (std::none_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.path == it->path(); }))
            entries_.push_back(stat(it->path()));
    }
}

std::vector<std::filesystem::path> FileWatcher::poll(std::chrono::milliseconds interval) {
    std::vector<std::filesystem::path> changed;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < interval) return changed;
    last_ = now;
    for (Entry& e : entries_) {
        Entry n = stat(e.path);
        if (n.exists != e.exists || n.mtime != e.mtime || n.size != e.size) {
            changed.push_back(e.path);
            e = n;
        }
    }
    return changed;
}

void FileWatcher::rebase() {
    for (Entry& e : entries_) e = stat(e.path);
}

}  // namespace prism::window
