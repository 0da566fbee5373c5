// Scratch folders for tests: one root per test process, $TMPDIR/prism-test-<pid>/, removed when the process exits
// after its tests passed. After a failure the root is kept and its path printed, so that what the failing test
// wrote can be looked at. PRISM_KEEP_SCRATCH=1 keeps it always, PRISM_KEEP_SCRATCH=0 never. (Each test binary had made its own folders and
// left them: ten thousand of them in /tmp after a day of test runs.)
#pragma once
#include <filesystem>
#include <string>

namespace prism::test {

// The process's root, created on first use (which also arranges its removal at exit).
std::filesystem::path scratchRoot();

// The path `name` under the root (nothing is created there).
std::filesystem::path scratchFile(const std::string& name);

// A fresh, empty folder `name` under the root.
std::filesystem::path scratchDir(const std::string& name);

// A fresh, empty folder named after the running test: "<suite>.<test>".
std::filesystem::path testScratchDir();

}  // namespace prism::test
