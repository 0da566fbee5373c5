// The window's hot-reload watcher: a change is reported once the watched files have stopped changing for a
// poll, files changed together are reported together, and the program's own writes (rebase) are not reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>

#include "window/file_watcher.h"

namespace prism::window {
namespace {

namespace fs = std::filesystem;
constexpr std::chrono::milliseconds kEveryCall{0};

class FileWatcherTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("prism_file_watcher_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        a_ = dir_ / "scene.json";
        b_ = dir_ / "env.hdr";
        write(a_, "a");
        write(b_, "b");
        watcher_.watch({a_, b_});
    }
    void TearDown() override { fs::remove_all(dir_); }
    static void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
    std::vector<fs::path> poll() {
        std::vector<fs::path> c = watcher_.poll(kEveryCall);
        std::sort(c.begin(), c.end());
        return c;
    }

    fs::path dir_, a_, b_;
    FileWatcher watcher_;
};

TEST_F(FileWatcherTest, ReportsAChangeOnceItHasSettled) {
    EXPECT_TRUE(poll().empty());
    write(a_, "a, longer");
    EXPECT_TRUE(poll().empty()) << "reported while it could still be being written";
    EXPECT_EQ(poll(), std::vector<fs::path>{a_});
    EXPECT_TRUE(poll().empty()) << "reported twice";
    // A save in two writes (truncate, then the text) is one change.
    write(a_, "");
    EXPECT_TRUE(poll().empty());
    write(a_, "a, rewritten");
    EXPECT_TRUE(poll().empty());
    EXPECT_EQ(poll(), std::vector<fs::path>{a_});
}

TEST_F(FileWatcherTest, FilesChangedInSuccessivePollsAreReportedTogether) {
    write(b_, "b, broken");
    EXPECT_TRUE(poll().empty());
    write(a_, "a, edited");  // the scene file, a poll later: the HDR alone had been reloaded first
    EXPECT_TRUE(poll().empty());
    EXPECT_EQ(poll(), (std::vector<fs::path>{b_, a_}));  // sorted: env.hdr < scene.json
}

TEST_F(FileWatcherTest, WatchingAnotherSetKeepsTheChangesNotReportedYet) {
    // The scene file edited, then (before a poll reported it) a dropped HDR takes the environment's place.
    write(a_, "a, edited");
    const fs::path dropped = dir_ / "dropped.hdr";
    write(dropped, "c");
    watcher_.watch({a_, dropped});
    EXPECT_TRUE(poll().empty());
    EXPECT_EQ(poll(), std::vector<fs::path>{a_}) << "the edit before the new set was lost";
    write(dropped, "c, edited");
    EXPECT_TRUE(poll().empty());
    EXPECT_EQ(poll(), std::vector<fs::path>{dropped});
    write(b_, "b, edited");  // no longer watched
    EXPECT_TRUE(poll().empty());
    EXPECT_TRUE(poll().empty());
}

TEST_F(FileWatcherTest, RemovalAndCreationAreChanges) {
    fs::remove(a_);
    EXPECT_TRUE(poll().empty());
    EXPECT_EQ(poll(), std::vector<fs::path>{a_});
    write(a_, "back");
    EXPECT_TRUE(poll().empty());
    EXPECT_EQ(poll(), std::vector<fs::path>{a_});
}

TEST_F(FileWatcherTest, RebaseIgnoresTheProgramsOwnWrite) {
    write(a_, "saved by the window");
    watcher_.rebase();
    EXPECT_TRUE(poll().empty());
    EXPECT_TRUE(poll().empty());
}

TEST_F(FileWatcherTest, PollsAtMostEveryInterval) {
    EXPECT_TRUE(watcher_.poll(std::chrono::milliseconds(0)).empty());
    write(a_, "a, changed");
    // Within the interval nothing is looked at, however often it is called.
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(watcher_.poll(std::chrono::hours(1)).empty());
    EXPECT_TRUE(poll().empty());
    EXPECT_EQ(poll(), std::vector<fs::path>{a_});
}

}  // namespace
}  // namespace prism::window
