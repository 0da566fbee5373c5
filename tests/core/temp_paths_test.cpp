// core/temp_paths.h: temporaries go on every way out, a signal included. The signal cases run in a forked
// child (the handler kills its process), and the parent checks how it died and what is left on disk.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <thread>

#include "core/files.h"
#include "core/temp_paths.h"
#include "scratch.h"

namespace prism {
namespace {

using prism::test::scratchDir;

void touch(const fs::path& p) { std::ofstream(p) << "partial"; }

// A temporary directory two levels deep with more entries than one getdents64 buffer holds, an AtomicFile in
// the middle of its write, and a released path that must stay.
struct Layout {
    fs::path tree, file, atomicTarget, kept;
};

Layout makeLayout(const fs::path& dir) {
    return {dir / "out.tmp-1", dir / "single.tmp", dir / "image.png", dir / "kept.tmp"};
}

// Child side: set up the layout, then have `kill` deliver the signal (in this thread or another).
[[noreturn]] void childRun(const Layout& l, int sig, bool fromOtherThread) {
    removeTemporariesOnSignal();
    TempPath tree(l.tree);
    fs::create_directories(l.tree / "exr");
    for (int i = 0; i < 300; ++i) touch(l.tree / ("mip_" + std::to_string(i) + "_with_a_long_name.ktx2"));
    for (int i = 0; i < 5; ++i) touch(l.tree / "exr" / ("face" + std::to_string(i) + ".exr"));
    TempPath file(l.file);
    touch(l.file);
    AtomicFile atomic(l.atomicTarget);
    touch(atomic.tempPath());
    TempPath kept(l.kept);
    touch(l.kept);
    kept.release();
    if (fromOtherThread) {
        std::thread([sig] { raise(sig); }).join();  // raise() in a thread signals that thread
        pause();
    } else {
        raise(sig);
    }
    _exit(3);  // not reached: the signal kills the process
}

int runChild(const Layout& l, int sig, bool fromOtherThread) {
    const pid_t pid = fork();
    if (pid == 0) childRun(l, sig, fromOtherThread);
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
}

void expectCleanedUp(const Layout& l, int status, int sig) {
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_FALSE(fs::exists(l.tree)) << "the temporary directory is left";
    EXPECT_FALSE(fs::exists(l.file));
    EXPECT_FALSE(fs::exists(l.atomicTarget));
    fs::path atomicTemp = l.atomicTarget;
    atomicTemp += ".tmp.";
    for (const auto& e : fs::directory_iterator(l.tree.parent_path()))
        EXPECT_EQ(e.path().string().rfind(atomicTemp.string(), 0), std::string::npos) << e.path() << " is left";
    EXPECT_TRUE(fs::exists(l.kept)) << "a released path was removed";
}

TEST(TempPaths, SigintRemovesTheTemporariesAndStillKills) {
    const Layout l = makeLayout(scratchDir("sigint"));
    expectCleanedUp(l, runChild(l, SIGINT, false), SIGINT);
}

TEST(TempPaths, SigtermAndSighupToo) {
    for (int sig : {SIGTERM, SIGHUP}) {
        const Layout l = makeLayout(scratchDir("sig" + std::to_string(sig)));
        expectCleanedUp(l, runChild(l, sig, false), sig);
    }
}

// A signal that lands on another thread is passed to the main thread, which does the cleanup.
TEST(TempPaths, ASignalOnAnotherThreadIsHandledOnTheMainOne) {
    const Layout l = makeLayout(scratchDir("thread"));
    expectCleanedUp(l, runChild(l, SIGINT, true), SIGINT);
}

// nohup and background jobs ignore some signals: that stays so, and nothing is removed.
TEST(TempPaths, AnIgnoredSignalStaysIgnored) {
    const fs::path dir = scratchDir("ignored");
    const pid_t pid = fork();
    if (pid == 0) {
        signal(SIGHUP, SIG_IGN);
        removeTemporariesOnSignal();
        TempPath t(dir / "t.tmp");
        touch(t.path());
        raise(SIGHUP);
        t.release();
        _exit(fs::exists(dir / "t.tmp") ? 0 : 4);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(TempPaths, GuardsRemoveOnScopeExitAndStopWatching) {
    const fs::path dir = scratchDir("scope");
    const int before = watchedTemporaryPaths();
    fs::path moved;
    {
        TempPath a(dir / "a");
        fs::create_directories(a.path() / "sub");
        touch(a.path() / "sub" / "f");
        TempPath b(std::move(a));
        EXPECT_TRUE(a.path().empty());
        moved = b.path();
        EXPECT_EQ(watchedTemporaryPaths(), before + 1);
        TempPath c(dir / "c");
        touch(c.path());
        c.release();
        EXPECT_EQ(watchedTemporaryPaths(), before + 1);
    }
    EXPECT_FALSE(fs::exists(moved));
    EXPECT_TRUE(fs::exists(dir / "c"));
    EXPECT_EQ(watchedTemporaryPaths(), before);
}

}  // namespace
}  // namespace prism
