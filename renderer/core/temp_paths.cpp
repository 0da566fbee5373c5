#include "core/temp_paths.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>

namespace prism {
namespace {

// The table the signal handler reads. A slot is free (0), being filled (1), watched (2) or taken by the
// handler (3); only a watched slot's path is stable, and the handler takes it before reading it, so an owner
// releasing or reusing it at the same time cannot change it under the handler.
enum SlotState : int { kFree = 0, kFilling = 1, kWatched = 2, kTaken = 3 };
constexpr int kSlots = 64;
constexpr size_t kMaxPath = 4096;
struct Slot {
    std::atomic<int> state{kFree};
    char path[kMaxPath];
};
Slot g_slots[kSlots];
const int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
std::atomic<pid_t> g_mainThread{0};

bool isDotOrDotDot(const char* name) {
    return name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0'));
}

// Removes `name` under directory fd `dir`: a file, or a directory and what it holds, a few levels deep (the
// bake's temporary directory has one level below it). Async-signal-safe: system calls only, no allocation.
void removeTree(int dir, const char* name, int depth) {
    if (unlinkat(dir, name, 0) == 0 || errno != EISDIR) return;
    const int fd = openat(dir, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    if (depth < 4) {
        // Removing entries while reading the directory may skip some: read it again until a pass removes none.
        for (int pass = 0; pass < 8; ++pass) {
            alignas(8) char buf[4096];
            bool removed = false;
            ssize_t n;
            while ((n = getdents64(fd, buf, sizeof buf)) > 0)
                for (ssize_t off = 0; off < n;) {
                    const auto* e = reinterpret_cast<const struct dirent64*>(buf + off);
                    off += e->d_reclen;
                    if (isDotOrDotDot(e->d_name)) continue;
                    removeTree(fd, e->d_name, depth + 1);
                    removed = true;
                }
            if (!removed || lseek(fd, 0, SEEK_SET) != 0) break;
        }
    }
    close(fd);
    unlinkat(dir, name, AT_REMOVEDIR);
}

void onSignal(int sig) {
    const int savedErrno = errno;
    // Only the main thread cleans up: the tools write and rename their outputs there, so while it runs this
    // handler nothing renames a temporary into place under it. Another thread passes the signal on.
    const pid_t main = g_mainThread.load();
    if (main != 0 && pid_t(syscall(SYS_gettid)) != main && syscall(SYS_tgkill, getpid(), main, sig) == 0) {
        errno = savedErrno;
        return;
    }
    for (Slot& s : g_slots) {
        int expected = kWatched;
        if (s.state.compare_exchange_strong(expected, kTaken)) removeTree(AT_FDCWD, s.path, 0);
    }
    // Die of the signal, as without the handler (the shell reports 128 + N).
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, nullptr);
    sigset_t unblock;
    sigemptyset(&unblock);
    sigaddset(&unblock, sig);
    raise(sig);
    pthread_sigmask(SIG_UNBLOCK, &unblock, nullptr);  // the handler blocks it until it returns
    errno = savedErrno;
}

int watch(const fs::path& path) {
    const std::string& s = path.native();
    if (s.empty() || s.size() >= kMaxPath) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!g_slots[i].state.compare_exchange_strong(expected, kFilling)) continue;
        std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
        g_slots[i].state.store(kWatched);
        return i;
    }
    return -1;  // the table is full: the path is still removed on a normal exit, just not on a signal
}

void unwatch(int slot) {
    if (slot < 0) return;
    int expected = kWatched;
    g_slots[slot].state.compare_exchange_strong(expected, kFree);  // kTaken: the handler has it; leave it
}

}  // namespace

void removeTemporariesOnSignal() {
    static std::once_flag once;
    std::call_once(once, [] {
        g_mainThread.store(pid_t(syscall(SYS_gettid)));
        struct sigaction sa {};
        sa.sa_handler = onSignal;
        sigemptyset(&sa.sa_mask);
        for (int sig : kSignals) sigaddset(&sa.sa_mask, sig);  // one cleanup at a time
        sa.sa_flags = SA_RESTART;
        for (int sig : kSignals) {
            struct sigaction old {};
            if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
            sigaction(sig, &sa, nullptr);
        }
    });
}

TempPath::TempPath(fs::path path) : path_(std::move(path)), slot_(watch(path_)) {}

TempPath::~TempPath() { reset(); }

TempPath::TempPath(TempPath&& other) noexcept : path_(std::move(other.path_)), slot_(other.slot_) {
    other.path_.clear();
    other.slot_ = -1;
}

TempPath& TempPath::operator=(TempPath&& other) noexcept {
    if (this != &other) {
        reset();
        path_ = std::move(other.path_);
        slot_ = other.slot_;
        other.path_.clear();
        other.slot_ = -1;
    }
    return *this;
}

void TempPath::reset() {
    if (path_.empty()) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
    release();
}

void TempPath::release() {
    unwatch(slot_);
    slot_ = -1;
    path_.clear();
}

int watchedTemporaryPaths() {
    int n = 0;
    for (const Slot& s : g_slots) n += s.state.load() == kWatched;
    return n;
}

}  // namespace prism
