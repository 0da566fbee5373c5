#include "core/files.h"

#include <sys/stat.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>

namespace prism {

std::string osError() { return std::strerror(errno); }

Result<std::vector<uint8_t>> readFile(const fs::path& path) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (fs::is_directory(st)) return fail("%s: is a directory, expected a file", path.c_str());
    // A device never ends (/dev/zero had been read until memory ran out); a pipe does (`<(command)`), so it stays.
    if (fs::is_character_file(st) || fs::is_block_file(st) || fs::is_socket(st))
        return fail("%s: is a device or socket, expected a file", path.c_str());
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return fail("%s: %s", path.c_str(), osError().c_str());
    std::vector<uint8_t> bytes;
    uint8_t chunk[1 << 16];
    size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) bytes.insert(bytes.end(), chunk, chunk + n);
    const bool bad = std::ferror(f);
    std::fclose(f);
    if (bad) return fail("%s: read error", path.c_str());
    return bytes;
}

namespace {
// The longest file name the target's directory takes (255 on the usual Linux file systems).
size_t nameMax(const fs::path& target) {
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const long n = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    return n > 0 ? size_t(n) : size_t(NAME_MAX);
}
}  // namespace

bool nameFits(const fs::path& dir, const std::string& name) { return name.size() <= nameMax(dir / name); }

namespace {
fs::path siblingPathOf(const fs::path& target, const std::string& tag, long pid) {
    const std::string suffix = tag + std::to_string(pid);
    const std::string name = target.filename().string();
    const size_t limit = nameMax(target);
    if (name.size() + suffix.size() <= limit) {
        fs::path p = target;
        p += suffix;
        return p;
    }
    const std::string hash = "." + hex64(hash64({reinterpret_cast<const uint8_t*>(name.data()), name.size()}));
    const size_t head = limit > suffix.size() + hash.size() ? limit - suffix.size() - hash.size() : 0;
    return target.parent_path() / (name.substr(0, head) + hash + suffix);
}
}  // namespace

fs::path siblingPath(const fs::path& target, const std::string& tag) { return siblingPathOf(target, tag, ::getpid()); }

namespace {

// The PID of an entry named NAME + tag + digits (at most 9), or 0.
long pidAfter(const std::string& entry, const std::string& tag) {
    const size_t at = entry.rfind(tag);
    if (at == std::string::npos || at + tag.size() == entry.size() || entry.size() - at - tag.size() > 9 ||
        entry.find_first_not_of("0123456789", at + tag.size()) != std::string::npos)
        return 0;
    return std::stol(entry.substr(at + tag.size()));
}

// Removes the entries of `dir` named NAME + one of `tags` + PID that `ours(entry, tag, pid)` accepts, once no
// process has that PID and they have not changed for a minute. One scan of `dir` for every tag.
void removeStale(const fs::path& dir, std::span<const std::string> tags,
                 const std::function<bool(const std::string& entry, const std::string& tag, long pid)>& ours) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string entry = it->path().filename().string();
        long pid = 0;
        for (const std::string& tag : tags) {
            pid = pidAfter(entry, tag);
            if (pid > 0 && ours(entry, tag, pid)) break;
            pid = 0;
        }
        if (pid <= 0 || pid == ::getpid()) continue;
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask about)
        struct stat st {};
        if (::lstat(it->path().c_str(), &st) != 0 || ::time(nullptr) - st.st_mtime < 60) continue;
        std::error_code ignored;
        fs::remove_all(it->path(), ignored);
    }
}

}  // namespace

void removeStaleTemporaries(const fs::path& target, const std::string& tag) {
    // NAME + tag + digits (or, for a long NAME, its head + hash + tag + digits): the names target's would have.
    removeStale(target.has_parent_path() ? target.parent_path() : fs::path("."), std::span(&tag, 1),
                [&](const std::string& entry, const std::string&, long pid) {
                    return siblingPathOf(target, tag, pid).filename() == entry;
                });
}

void removeStaleTemporariesIn(const fs::path& dir, std::initializer_list<std::string> tags) {
    removeStale(dir, std::span(tags.begin(), tags.size()),
                [](const std::string&, const std::string&, long) { return true; });
}

void giveOwner(const fs::path& path, uid_t uid, gid_t gid) {
    if (::lchown(path.c_str(), uid, gid) != 0) {
        // Not root: the group alone, where this user belongs to it; else the file stays the user's.
        [[maybe_unused]] const int ignored = ::lchown(path.c_str(), uid_t(-1), gid);
    }
}

fs::path followLinks(const fs::path& path) {
    fs::path p = path;
    for (int hops = 0; hops < 40; ++hops) {
        std::error_code ec;
        if (!fs::is_symlink(p, ec)) return p;
        const fs::path next = fs::read_symlink(p, ec);
        if (ec) return p;
        p = next.is_absolute() ? next : p.parent_path() / next;
    }
    return path;
}

bool sameFile(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    return fs::equivalent(a, b, ec) && !ec;
}

namespace {
// Why `file` (its links followed) may not be replaced by this process, or "" when it may (or does not exist):
// a link still (a loop, or a chain past 40), as the shell says; a directory; a device, FIFO or socket, which a
// rename would replace by a regular file (a link named x.png to /dev/null had replaced /dev/null when run as
// root); a file it may not write ("Permission denied": access() answers as an open for writing would, so root
// may write a read-only file).
std::string whyNotReplaceable(const fs::path& file) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(file, ec);
    if (ec || !fs::exists(st)) return "";
    if (fs::is_symlink(st)) return std::strerror(ELOOP);
    if (fs::is_directory(st)) return std::strerror(EISDIR);
    if (!fs::is_regular_file(st)) return "not a regular file (a device, FIFO or socket)";
    if (::access(file.c_str(), W_OK) != 0 && (errno == EACCES || errno == EROFS)) return osError();
    return "";
}
}  // namespace

AtomicFile::AtomicFile(fs::path target)
    : target_(std::move(target)), file_(followLinks(target_)) {
    removeStaleTemporaries(file_, ".tmp.");
    temp_ = TempPath(siblingPath(file_, ".tmp."));
}

Status AtomicFile::commit() {
    if (const std::string why = whyNotReplaceable(file_); !why.empty())
        return fail("%s: cannot write: %s", target_.c_str(), why.c_str());
    // The replacement keeps the replaced file's owner (where this process may give it: root) and permissions
    // (a private 0600 file stays private), as writing it in place would.
    struct stat old {};
    if (::stat(file_.c_str(), &old) == 0 && S_ISREG(old.st_mode)) {
        giveOwner(temp_.path(), old.st_uid, old.st_gid);
        ::chmod(temp_.path().c_str(), old.st_mode & 07777);
    }
    std::error_code ec;
    fs::rename(temp_.path(), file_, ec);
    if (ec) return fail("%s: cannot write: %s", target_.c_str(), ec.message().c_str());
    temp_.release();
    return {};
}

// The temporary beside `target` could not be made (`err`, the errno of the failed open: taken by the caller at
// once, since resolving `target`'s links lstat()s a file that does not exist and had left ENOENT in errno, "No such
// file or directory" for a directory the user may not write): where the directory refuses it, say so; the file
// itself may be writable, and "Permission denied" on it sent users looking at its mode.
Status tempNotCreated(const fs::path& target, const fs::path& resolved, int err) {
    const std::string why = std::strerror(err);
    if (err == EACCES || err == EPERM || err == EROFS) {
        const fs::path dir = resolved.has_parent_path() ? resolved.parent_path() : fs::path(".");
        return fail("%s: cannot write: the directory %s is not writable (the file is replaced by a new one written "
                    "beside it): %s", target.c_str(), dir.c_str(), why.c_str());
    }
    return fail("%s: cannot write: %s", target.c_str(), why.c_str());
}

Status probeWritable(const fs::path& target) {
    // The temporary's name fits even where the target's does not: the rename would fail.
    if (!nameFits(target.has_parent_path() ? target.parent_path() : fs::path("."), target.filename().string()))
        return fail("%s: cannot write: %s", target.c_str(), std::strerror(ENAMETOOLONG));
    // What the commit would refuse (a directory, a device, a read-only file), refused now, before the work.
    if (const std::string why = whyNotReplaceable(followLinks(target)); !why.empty())
        return fail("%s: cannot write: %s", target.c_str(), why.c_str());
    AtomicFile file(target);  // never committed: the temporary goes when it does
    FILE* f = std::fopen(file.tempPath().c_str(), "wb");
    if (!f) {
        const int err = errno;
        return tempNotCreated(target, followLinks(target), err);
    }
    std::fclose(f);
    return {};
}

Status writeFileAtomic(const fs::path& path, std::span<const uint8_t> bytes) {
    return writeFileAtomic(path, std::span(&bytes, 1));
}

namespace {

Status writePieces(AtomicFile& file, std::span<const std::span<const uint8_t>> pieces) {
    const fs::path& path = file.target();
    FILE* f = std::fopen(file.tempPath().c_str(), "wb");
    if (!f) {
        const int err = errno;
        return tempNotCreated(path, followLinks(path), err);
    }
    bool ok = true;
    for (std::span<const uint8_t> bytes : pieces)
        ok = ok && (bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size());
    ok = ok && std::fflush(f) == 0;
    const std::string why = ok ? "" : osError();
    std::fclose(f);
    if (!ok) return fail("%s: write failed: %s", path.c_str(), why.c_str());
    return {};
}

}  // namespace

Status writeStaged(AtomicFile& file, std::span<const uint8_t> bytes) { return writePieces(file, std::span(&bytes, 1)); }

Status writeFileAtomic(const fs::path& path, std::span<const std::span<const uint8_t>> pieces) {
    AtomicFile file(path);
    PRISM_TRY(writePieces(file, pieces));
    return file.commit();
}

uint64_t hash64(std::span<const uint8_t> bytes, uint64_t seed) {
    constexpr uint64_t kPrime = 0x100000001b3ull;
    uint64_t h = 0xcbf29ce484222325ull ^ seed;
    size_t i = 0;
    for (; i + 8 <= bytes.size(); i += 8) {
        uint64_t w;
        std::memcpy(&w, bytes.data() + i, 8);
        h = (h ^ w) * kPrime;
        h ^= h >> 29;
    }
    for (; i < bytes.size(); ++i) h = (h ^ bytes[i]) * kPrime;
    h ^= bytes.size();
    // splitmix64 finaliser: spreads the last words over every bit.
    h ^= h >> 30; h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27; h *= 0x94d049bb133111ebull;
    h ^= h >> 31;
    return h;
}

std::string hex64(uint64_t value) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
    return buf;
}

}  // namespace prism
