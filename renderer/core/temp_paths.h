// Temporary outputs (a file being written, a bake directory being filled) that never outlive the process:
// removed when their guard goes out of scope unreleased, and also when the process is stopped by SIGINT,
// SIGTERM or SIGHUP, which would otherwise skip every destructor and leave `x.png.tmp.PID` or `DIR.tmp-PID`
// behind. The signal handler uses only async-signal-safe calls (unlinkat, openat, getdents64) over a fixed
// table of registered paths, then lets the signal kill the process as it would have (exit status 128 + N).
#pragma once
#include <filesystem>

namespace prism {

namespace fs = std::filesystem;

// Installs the handlers for SIGINT, SIGTERM and SIGHUP (once; later calls do nothing). Each tool calls it at
// the start of main. A signal whose disposition was "ignore" when it was installed (nohup) stays ignored.
void removeTemporariesOnSignal();

// A path (file or directory tree) that is removed unless release() is called, e.g. once it has been renamed to
// its final name. Move-only.
class TempPath {
public:
    TempPath() = default;
    explicit TempPath(fs::path path);
    ~TempPath();
    TempPath(TempPath&& other) noexcept;
    TempPath& operator=(TempPath&& other) noexcept;
    TempPath(const TempPath&) = delete;
    TempPath& operator=(const TempPath&) = delete;

    const fs::path& path() const { return path_; }
    void release();  // keep the path (and stop watching it)
    void reset();    // remove the path now (what the destructor does), unless released; then as released

private:
    fs::path path_;
    int slot_ = -1;  // in the signal handler's table; -1: not there (the table was full, or a path too long)
};

// How many temporary paths the signal handler is watching now (for tests).
int watchedTemporaryPaths();

}  // namespace prism
