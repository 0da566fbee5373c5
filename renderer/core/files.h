// File helpers shared by every reader and writer. Outputs are never half-written: AtomicFile writes to a
// temporary name beside the target and renames it over the target only on commit().
#pragma once
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/temp_paths.h"

namespace prism {

namespace fs = std::filesystem;

// Whole file into memory; errors name the file ("x.hdr: no such file").
Result<std::vector<uint8_t>> readFile(const fs::path& path);

// A temporary file that becomes `target` on commit(); removed if never committed (error, exception, early
// return, SIGINT/SIGTERM/SIGHUP: core/temp_paths.h). The temporary lives in the target's directory so that the
// rename is atomic. Replacing a file behaves like writing it in place, as `>` in a shell would: a symbolic link
// is written through (the file it names is replaced, the link stays; a loop is refused), the file's owner and
// permission bits are kept, and a file this process may not write (a read-only one) is refused rather than
// renamed over, as are a directory, device, FIFO or socket.
class AtomicFile {
public:
    explicit AtomicFile(fs::path target);

    const fs::path& tempPath() const { return temp_.path(); }
    const fs::path& target() const { return target_; }
    Status commit();  // fsync-free rename; fails with a message naming the target

private:
    fs::path target_;  // as given, for messages
    fs::path file_;    // what the rename replaces: the target with its symbolic links followed
    TempPath temp_;
};

// Whether `a` and `b` are one file (through links, hard links, `..`); false when either does not exist.
bool sameFile(const fs::path& a, const fs::path& b);

// `path` with its symbolic links followed to the file they name (which need not exist yet): a link's target
// relative to the link's directory; the path itself when it is no link, or after 40 links (a loop).
fs::path followLinks(const fs::path& path);

// `path` (not a link's target) owned by uid:gid where this process may give it (root), else by the group alone
// where this user belongs to it; else unchanged. What a replacement does to keep the replaced file's owner.
void giveOwner(const fs::path& path, uid_t uid, gid_t gid);

// Whether `target` can be written the way AtomicFile writes it: makes its temporary beside it and removes it,
// so that a command fails on a bad output path (too long a name, a read-only or virtual file system) before
// its work rather than after it, with the message the write would give ("x.png: cannot write: ...").
Status probeWritable(const fs::path& target);

// A name beside `target` for a temporary of it: NAME + tag + PID (`x.png.tmp.1234`, `ibl.tmp-1234`). Where
// NAME is too long to take the suffix, its head and a hash of it instead, so that every name the file system
// takes has one.
fs::path siblingPath(const fs::path& target, const std::string& tag);

// Removes the temporaries of `target` (siblingPath names with `tag`) that a process killed beyond cleaning up
// (SIGKILL, a crash, power loss) left behind: those whose PID is no live process and which have not changed for
// a minute (a process in another PID namespace writing there, sharing the directory, keeps its own). Each
// writer calls it before it makes its own temporary, so a killed bake's `DIR.tmp-PID` goes at the next bake.
void removeStaleTemporaries(const fs::path& target, const std::string& tag);
// The same for every NAME + tag + PID in `dir`, whatever NAME, for each of `tags` in one scan: for a folder of a
// program's own (the IBL cache, whose killed writer's `KEY.tmp-PID` the next write of KEY removes, but a cache hit
// writes nothing).
void removeStaleTemporariesIn(const fs::path& dir, std::initializer_list<std::string> tags);

// Whether `name` fits the longest file name of `dir` (pathconf NAME_MAX: 255 on the usual Linux file systems).
bool nameFits(const fs::path& dir, const std::string& name);

// Writes `bytes` into the temporary of `file` without committing it: the caller renames it into place later, as
// the bake does with a preview outside its directory once the directory is in.
Status writeStaged(AtomicFile& file, std::span<const uint8_t> bytes);
// Writes bytes to path atomically; or the pieces, one after another.
Status writeFileAtomic(const fs::path& path, std::span<const uint8_t> bytes);
Status writeFileAtomic(const fs::path& path, std::span<const std::span<const uint8_t>> pieces);

// 64-bit content hash (FNV-1a over 8-byte words, then a finaliser); stable across runs and platforms, used to
// key caches, not for security.
uint64_t hash64(std::span<const uint8_t> bytes, uint64_t seed = 0);
std::string hex64(uint64_t value);

// Last OS error as text ("Permission denied").
std::string osError();

}  // namespace prism
