#include "scratch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <system_error>

namespace prism::test {
namespace {

namespace fs = std::filesystem;

// Never destroyed, so that the exit handler can still read it.
const fs::path* g_root = nullptr;
pid_t g_owner = 0;  // the process that made the root: a forked child that exits must not remove it

void removeRootAtExit() {
    if (::getpid() != g_owner) return;
    const fs::path& root = *g_root;
    const char* keep = std::getenv("PRISM_KEEP_SCRATCH");
    const std::string policy = keep ? keep : "";
    if (policy == "1" || (policy != "0" && !testing::UnitTest::GetInstance()->Passed())) {
        std::fprintf(stderr, "test files kept in %s\n", root.c_str());
        return;
    }
    std::error_code ec;
    fs::remove_all(root, ec);
}

}  // namespace

fs::path scratchRoot() {
    static std::once_flag once;
    std::call_once(once, [] {
        g_root = new fs::path(fs::temp_directory_path() / ("prism-test-" + std::to_string(::getpid())));
        g_owner = ::getpid();
        std::atexit(removeRootAtExit);
    });
    fs::create_directories(*g_root);
    return *g_root;
}

fs::path scratchFile(const std::string& name) { return scratchRoot() / name; }

fs::path scratchDir(const std::string& name) {
    const fs::path dir = scratchRoot() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

fs::path testScratchDir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    return scratchDir(info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("no-test"));
}

}  // namespace prism::test
