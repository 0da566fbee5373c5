#include "window/file_watcher.h"

#include <algorithm>

namespace prism::window {

FileWatcher::State FileWatcher::stat(const std::filesystem::path& path) {
    State s;
    std::error_code ec;
    s.mtime = std::filesystem::last_write_time(path, ec);
    if (ec) return s;
    s.size = std::filesystem::file_size(path, ec);
    s.exists = !ec;
    return s;
}

void FileWatcher::add(const std::filesystem::path& path) {
    if (std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.path == path; })) return;
    const State s = stat(path);
    entries_.push_back({path, s, s});
}

void FileWatcher::watch(const std::vector<std::filesystem::path>& files) {
    std::vector<Entry> before;
    before.swap(entries_);
    for (const auto& f : files) {
        const auto it = std::find_if(before.begin(), before.end(), [&](const Entry& e) { return e.path == f; });
        if (it == before.end()) add(f);
        else if (std::none_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.path == f; }))
            entries_.push_back(*it);
    }
}

void FileWatcher::watchTree(const std::filesystem::path& dir, const std::vector<std::string>& extensions) {
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        const std::string ext = it->path().extension().string();
        if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) add(it->path());
    }
}

std::vector<std::filesystem::path> FileWatcher::poll(std::chrono::milliseconds interval) {
    std::vector<std::filesystem::path> changed;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < interval) return changed;
    last_ = now;
    bool moving = false;
    for (Entry& e : entries_)
        if (const State s = stat(e.path); s != e.seen) {
            e.seen = s;
            moving = true;
        }
    if (moving) return changed;  // still being written: wait for a quiet poll
    for (Entry& e : entries_)
        if (e.seen != e.reported) {
            changed.push_back(e.path);
            e.reported = e.seen;
        }
    return changed;
}

void FileWatcher::rebase() {
    for (Entry& e : entries_) e.reported = e.seen = stat(e.path);
}

}  // namespace prism::window
