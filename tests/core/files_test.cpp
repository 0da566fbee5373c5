#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "core/files.h"
#include "scratch.h"

namespace prism {
namespace {

using test::scratchFile;

TEST(Files, AtomicWriteThenRead) {
    const fs::path p = scratchFile("a.bin");
    std::vector<uint8_t> bytes = {1, 2, 3, 250};
    ASSERT_TRUE(writeFileAtomic(p, bytes));
    auto back = readFile(p);
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, bytes);
    // No temporary is left beside the target.
    for (auto& e : fs::directory_iterator(p.parent_path()))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Files, UncommittedAtomicFileLeavesNothing) {
    const fs::path p = scratchFile("never.bin");
    fs::path temp;
    {
        AtomicFile f(p);
        temp = f.tempPath();
        std::ofstream(temp) << "partial";
        ASSERT_TRUE(fs::exists(temp));
    }
    EXPECT_FALSE(fs::exists(temp));
    EXPECT_FALSE(fs::exists(p));
}

std::string textOf(const fs::path& p) {
    auto bytes = readFile(p);
    return bytes ? std::string(bytes->begin(), bytes->end()) : "<" + bytes.error() + ">";
}

Status writeText(const fs::path& p, const std::string& text) {
    return writeFileAtomic(p, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

// Replacing a file through a symbolic link writes the file it names (a scene file kept as a link into a
// repository stays a link), also through a chain of relative links.
TEST(Files, ReplacingALinkWritesTheFileItNames) {
    const fs::path dir = scratchFile("links");
    fs::remove_all(dir);
    fs::create_directories(dir / "real");
    ASSERT_TRUE(writeText(dir / "real" / "scene.json", "old"));
    fs::create_symlink("real/scene.json", dir / "link.json");
    fs::create_symlink("link.json", dir / "link2.json");
    ASSERT_TRUE(writeText(dir / "link2.json", "new"));
    EXPECT_TRUE(fs::is_symlink(dir / "link2.json"));
    EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
    EXPECT_EQ(textOf(dir / "real" / "scene.json"), "new");
    // A dangling link: the file it names is created.
    fs::create_symlink("real/later.json", dir / "dangling.json");
    ASSERT_TRUE(writeText(dir / "dangling.json", "made"));
    EXPECT_TRUE(fs::is_symlink(dir / "dangling.json"));
    EXPECT_EQ(textOf(dir / "real" / "later.json"), "made");
    EXPECT_EQ(followLinks(dir / "link2.json"), dir / "real/scene.json");
    // A loop is no file to follow: refused as the shell refuses it, the links left as they were.
    fs::create_symlink("loop-b", dir / "loop-a");
    fs::create_symlink("loop-a", dir / "loop-b");
    EXPECT_EQ(followLinks(dir / "loop-a"), dir / "loop-a");
    const Status loop = writeText(dir / "loop-a", "x");
    ASSERT_FALSE(loop);
    EXPECT_EQ(loop.error(), (dir / "loop-a").string() + ": cannot write: Too many levels of symbolic links");
    EXPECT_FALSE(probeWritable(dir / "loop-a"));
    EXPECT_TRUE(fs::is_symlink(dir / "loop-a"));
    fs::remove_all(dir);
}

// A FIFO (or a device: a link named x.png to /dev/null) is not replaced by a regular file.
TEST(Files, ANonRegularFileIsRefusedNotReplaced) {
    const fs::path dir = scratchFile("special");
    fs::remove_all(dir);
    fs::create_directories(dir);
    ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0644), 0);
    fs::create_symlink("pipe", dir / "out.png");
    for (const char* name : {"pipe", "out.png"}) {
        const Status s = writeText(dir / name, "x");
        ASSERT_FALSE(s) << name;
        EXPECT_EQ(s.error(), (dir / name).string() + ": cannot write: not a regular file (a device, FIFO or socket)");
        EXPECT_FALSE(probeWritable(dir / name)) << name;
    }
    EXPECT_TRUE(fs::is_fifo(dir / "pipe"));
    EXPECT_TRUE(fs::is_symlink(dir / "out.png"));
    fs::remove_all(dir);
}

// Rewritten by root, a file keeps its owner and group (as writing it in place would), not root's.
TEST(Files, ReplacingAFileKeepsItsOwner) {
    if (::geteuid() != 0) GTEST_SKIP() << "only root may give a file to another user";
    const fs::path p = scratchFile("owned.json");
    ASSERT_TRUE(writeText(p, "theirs"));
    ASSERT_EQ(::chown(p.c_str(), 65534, 65534), 0);
    ASSERT_TRUE(writeText(p, "still theirs"));
    struct stat st {};
    ASSERT_EQ(::stat(p.c_str(), &st), 0);
    EXPECT_EQ(st.st_uid, 65534u);
    EXPECT_EQ(st.st_gid, 65534u);
    fs::remove(p);
}

// The replacement keeps the permission bits of the file it replaces.
TEST(Files, ReplacingAFileKeepsItsPermissions) {
    const fs::path p = scratchFile("private.json");
    ASSERT_TRUE(writeText(p, "secret"));
    fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
    ASSERT_TRUE(writeText(p, "still secret"));
    EXPECT_EQ(fs::status(p).permissions() & fs::perms::mask, fs::perms::owner_read | fs::perms::owner_write);
    EXPECT_EQ(textOf(p), "still secret");
    fs::remove(p);
}

// A read-only file is refused, by the probe and the write, as `>` would refuse it; the file stays. The rename
// itself would succeed (the directory is writable), so this is the writer's own check. Run as an unprivileged
// user in a child process, since root may write a read-only file.
TEST(Files, AReadOnlyFileIsRefusedNotReplaced) {
    const fs::path dir = scratchFile("shared-dir");
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::permissions(dir, fs::perms::all);  // 0777: anyone may rename into it
    const fs::path p = dir / "readonly.json";
    ASSERT_TRUE(writeText(p, "keep me"));
    fs::permissions(p, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        if (::geteuid() == 0 && ::setuid(65534) != 0) ::_exit(3);  // nobody
        const Status probe = probeWritable(p);
        const Status write = writeText(p, "replaced");
        const bool named = !write && write.error() == p.string() + ": cannot write: Permission denied";
        ::_exit(!probe && named ? 0 : write ? 1 : 2);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the read-only file was replaced; 2: refused with another message or "
                                         "the probe passed; 3: could not become an unprivileged user";
    EXPECT_EQ(textOf(p), "keep me");
    for (auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path(), p) << "left behind";
    fs::remove_all(dir);
}

// probeWritable(p) and a write of p, run as nobody (from root) in a child process: both must be refused with the
// message that names dir's permission.
void expectRefusedAsNobody(const fs::path& dir, const fs::path& p) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        if (::geteuid() == 0 && ::setuid(65534) != 0) ::_exit(3);  // nobody
        const std::string expected = p.string() + ": cannot write: the directory " + dir.string() +
                                     " is not writable (the file is replaced by a new one written beside it): "
                                     "Permission denied";
        const Status probe = probeWritable(p);
        const Status write = writeText(p, "replaced");
        ::_exit(!probe && probe.error() == expected && !write && write.error() == expected ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "1: not refused, or refused with another message; 3: could not become "
                                         "an unprivileged user";
}

// A file anyone may write, in a directory this user may not write: refused (the file is replaced by a rename,
// which needs the directory), and the message names the directory; it had said only "Permission denied", of a
// file that was writable. As an unprivileged user in a child process.
TEST(Files, AFileInADirectoryThatIsNotWritableNamesTheDirectory) {
    const fs::path dir = scratchFile("locked-dir");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path p = dir / "out.png";
    ASSERT_TRUE(writeText(p, "keep me"));
    fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::group_write |
                           fs::perms::others_read | fs::perms::others_write);
    fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                             fs::perms::others_read | fs::perms::others_exec);  // 0755
    expectRefusedAsNobody(dir, p);
    EXPECT_EQ(textOf(p), "keep me");
    fs::remove_all(dir);
}

// The same for a file that does not exist yet (a first pipeline cache in another user's directory): the cause is
// the directory's permission; it had said "No such file or directory", the errno of a later lstat of the new
// file's name.
TEST(Files, ANewFileInADirectoryThatIsNotWritableNamesThePermission) {
    const fs::path dir = scratchFile("locked-dir-new");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path p = dir / "new.bin";
    fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                             fs::perms::others_read | fs::perms::others_exec);  // 0755
    expectRefusedAsNobody(dir, p);
    EXPECT_FALSE(fs::exists(p));
    fs::remove_all(dir);
}

TEST(Files, ErrorsNameTheFile) {
    auto missing = readFile("/nonexistent/prism/x.hdr");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("/nonexistent/prism/x.hdr"), std::string::npos);
    auto unwritable = writeFileAtomic("/nonexistent/prism/out.png", std::vector<uint8_t>{1});
    ASSERT_FALSE(unwritable);
    EXPECT_NE(unwritable.error().find("/nonexistent/prism/out.png"), std::string::npos);
}

// The probe of an output leaves nothing behind, and fails as the write itself would: a name too long for the file
// system, a missing directory.
TEST(Files, ProbingAnOutputLeavesNothingAndFailsAsTheWriteWould) {
    const fs::path ok = scratchFile("probe.png");
    ASSERT_TRUE(probeWritable(ok));
    EXPECT_FALSE(fs::exists(ok));
    for (auto& e : fs::directory_iterator(ok.parent_path()))
        EXPECT_EQ(e.path().string().find("probe.png"), std::string::npos) << e.path();

    const fs::path tooLong = scratchFile(std::string(300, 'a') + ".png");
    const Status probe = probeWritable(tooLong);
    ASSERT_FALSE(probe);
    EXPECT_NE(probe.error().find("cannot write: File name too long"), std::string::npos) << probe.error();
    const Status write = writeFileAtomic(tooLong, std::vector<uint8_t>{1});
    ASSERT_FALSE(write);
    EXPECT_EQ(probe.error(), write.error());

    // A name the file system takes, too long to take the temporary's ".tmp.PID" too: written all the same.
    const fs::path longest = scratchFile(std::string(251, 'b') + ".png");
    ASSERT_TRUE(probeWritable(longest));
    ASSERT_TRUE(writeFileAtomic(longest, std::vector<uint8_t>{7, 8}));
    auto back = readFile(longest);
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, (std::vector<uint8_t>{7, 8}));
    size_t files = 0;
    for (auto& e : fs::directory_iterator(longest.parent_path()))
        files += e.path().filename().string().find(".tmp.") == std::string::npos ? 0 : 1;
    EXPECT_EQ(files, 0u) << "a temporary was left";
    fs::remove(longest);

    // A directory of the target's name: refused by the probe, as the rename over it would be after the work.
    const fs::path dir = scratchFile("dir.png");
    fs::create_directories(dir);
    const Status directory = probeWritable(dir);
    ASSERT_FALSE(directory);
    EXPECT_NE(directory.error().find("dir.png: cannot write: Is a directory"), std::string::npos) << directory.error();
    fs::remove(dir);

    const Status missing = probeWritable("/nonexistent/prism/out.png");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("/nonexistent/prism/out.png: cannot write"), std::string::npos) << missing.error();
}

// Temporaries' names: the tag and the PID after the name; for a name too long to take them, a hashed head that
// fits, distinct for names that differ only past the head, and that the file system takes (the bake directory's
// DIR.tmp-PID and DIR.old-PID had failed for a 250-character DIR).
TEST(Files, SiblingNamesFitTheFileSystem) {
    const std::string pid = std::to_string(::getpid());
    EXPECT_EQ(siblingPath("/x/ibl", ".tmp-"), fs::path("/x/ibl.tmp-" + pid));
    const fs::path dir = scratchFile("unused").parent_path();
    const fs::path a = siblingPath(dir / (std::string(250, 'c') + "1"), ".tmp-");
    const fs::path b = siblingPath(dir / (std::string(250, 'c') + "2"), ".tmp-");
    EXPECT_NE(a, b);
    for (const fs::path& p : {a, b}) {
        const std::string name = p.filename().string();
        EXPECT_TRUE(nameFits(dir, name)) << name.size();
        EXPECT_EQ(name.substr(name.size() - pid.size() - 5), ".tmp-" + pid);
        EXPECT_EQ(p.parent_path(), dir);
        ASSERT_TRUE(fs::create_directory(p)) << p;
        fs::remove(p);
    }
    EXPECT_TRUE(nameFits(dir, std::string(255, 'd')));
    EXPECT_FALSE(nameFits(dir, std::string(256, 'd')));
}

// The PID of a process that has exited and been reaped (0 if fork failed): no process has it, for a while.
pid_t deadPid() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    if (child < 0) return 0;
    int status = 0;
    return ::waitpid(child, &status, 0) == child ? child : 0;
}

// A writer removes the temporaries of its target that dead processes left (SIGKILL) once they are a minute
// old, also in the hashed form of a long name; a fresh one, a live process's and another target's stay.
TEST(Files, AWriterRemovesTheStaleTemporariesOfItsTarget) {
    const std::string dead = std::to_string(deadPid());
    ASSERT_NE(dead, "0");
    const fs::path dir = scratchFile("stale").parent_path() / "stale";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path target = dir / "out.png", longTarget = dir / (std::string(250, 'l') + ".png");
    const fs::path stale = dir / ("out.png.tmp." + dead), fresh = dir / ("out.png.tmp.999999999"),
                   live = dir / "out.png.tmp.1", other = dir / ("other.png.tmp." + dead);
    // The long name's temporary of the dead PID: what siblingPath gives it, with the PID's digits in place.
    const std::string mine = siblingPath(longTarget, ".tmp.").filename().string();
    const std::string ownPid = std::to_string(::getpid());
    std::string longName = mine.substr(0, mine.size() - ownPid.size());
    ASSERT_EQ(longName.size() + ownPid.size(), mine.size());
    const fs::path longStale = dir / (longName + dead);
    for (const fs::path& p : {stale, fresh, live, other}) std::ofstream(p) << "partial";
    const timespec old[2] = {{::time(nullptr) - 120, 0}, {::time(nullptr) - 120, 0}};
    for (const fs::path& p : {stale, live, other}) ASSERT_EQ(::utimensat(AT_FDCWD, p.c_str(), old, 0), 0) << p;
    ASSERT_TRUE(writeText(target, "new"));
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(fresh)) << "changed within the minute (and PID 999999999 is no process)";
    EXPECT_TRUE(fs::exists(live)) << "PID 1 is alive";
    EXPECT_TRUE(fs::exists(other)) << "another target's";
    EXPECT_EQ(textOf(target), "new");

    ASSERT_NE(longName.find(std::string(8, 'l') + "."), std::string::npos) << "hashed: " << longName;
    std::ofstream(longStale) << "partial";
    ASSERT_EQ(::utimensat(AT_FDCWD, longStale.c_str(), old, 0), 0) << longStale;
    ASSERT_TRUE(writeText(longTarget, "long"));
    EXPECT_FALSE(fs::exists(longStale)) << longStale;
    fs::remove_all(dir);
}

// The sweep of a whole folder (the IBL cache, where a hit writes nothing and so never sweeps its entry): every
// NAME + tag + dead PID a minute old goes, directories too; a fresh one, a live process's and another tag's stay.
TEST(Files, AFolderSweepRemovesEveryStaleTemporary) {
    const std::string dead = std::to_string(deadPid());
    ASSERT_NE(dead, "0");
    const fs::path dir = scratchFile("sweep").parent_path() / "sweep";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path a = dir / ("0123abcd.tmp-" + dead), b = dir / ("ffee.tmp-" + dead), fresh = dir / "99.tmp-999999999",
                   live = dir / "77.tmp-1", otherTag = dir / ("0123abcd.old-" + dead), entry = dir / "0123abcd";
    fs::create_directories(a / "exr");
    std::ofstream(a / "exr" / "x.exr") << "partial";
    for (const fs::path& p : {b, fresh, live, otherTag}) std::ofstream(p) << "partial";
    fs::create_directories(entry);
    const timespec old[2] = {{::time(nullptr) - 120, 0}, {::time(nullptr) - 120, 0}};
    for (const fs::path& p : {a, b, live, otherTag, entry}) ASSERT_EQ(::utimensat(AT_FDCWD, p.c_str(), old, 0), 0) << p;
    removeStaleTemporariesIn(dir, {".tmp-"});
    EXPECT_FALSE(fs::exists(a));
    EXPECT_FALSE(fs::exists(b));
    EXPECT_TRUE(fs::exists(fresh)) << "changed within the minute";
    EXPECT_TRUE(fs::exists(live)) << "PID 1 is alive";
    EXPECT_TRUE(fs::exists(otherTag)) << "another tag's";
    EXPECT_TRUE(fs::exists(entry)) << "no temporary";
    // Both tags in one sweep (the cache's .tmp- and .old-): the other tag's goes too, the rest stay.
    removeStaleTemporariesIn(dir, {".tmp-", ".old-"});
    EXPECT_FALSE(fs::exists(otherTag));
    EXPECT_TRUE(fs::exists(fresh));
    EXPECT_TRUE(fs::exists(live));
    EXPECT_TRUE(fs::exists(entry));
    fs::remove_all(dir);
}

// A device is refused at once (reading /dev/zero had never ended); a pipe is read to its end, as `<(command)`.
TEST(Files, DevicesAreRefusedAndPipesRead) {
    auto device = readFile("/dev/zero");
    ASSERT_FALSE(device);
    EXPECT_EQ(device.error(), "/dev/zero: is a device or socket, expected a file");
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    ASSERT_EQ(::write(fds[1], "abc", 3), 3);
    ::close(fds[1]);
    auto piped = readFile("/dev/fd/" + std::to_string(fds[0]));
    ::close(fds[0]);
    ASSERT_TRUE(piped) << piped.error();
    EXPECT_EQ(std::string(piped->begin(), piped->end()), "abc");
}

TEST(Files, HashIsStableAndSensitive) {
    std::vector<uint8_t> a(1000, 7), b = a;
    b[999] = 8;
    EXPECT_EQ(hash64(a), hash64(a));
    EXPECT_NE(hash64(a), hash64(b));
    EXPECT_NE(hash64(a), hash64(std::span(a).first(999)));
    EXPECT_EQ(hex64(0x1234).size(), 16u);
}

}  // namespace
}  // namespace prism
