// prism-shaderc as the build runs it: outputs, depfile, exit codes and messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/files.h"
#include "shader/embed_writer.h"
#include "test_util.h"
#include "scratch.h"

namespace prism::shader {
namespace {

using test::contains;
using test::data;
using test::shadersDir;

struct ToolRun {
    int exitCode = -1;
    std::string output;  // stdout + stderr
};

ToolRun runShaderc(const std::string& args) {
    ToolRun r;
    const std::string cmd = std::string(PRISM_SHADERC_PATH) + " " + args + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int status = ::pclose(p);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}


std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(Shaderc, WritesSourceDepfileAndSpirv) {
    const fs::path dir = prism::test::scratchRoot();
    const fs::path cpp = dir / "pattern.cpp", dep = dir / "pattern.d", spv = dir / "pattern.spv";
    const ToolRun r = runShaderc((shadersDir() / "test/pattern.comp").string() + " -o " + cpp.string() +
                             " --name test/pattern.comp -I " + shadersDir().string() + " --depfile " + dep.string() +
                             " --spv " + spv.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::string src = slurp(cpp);
    EXPECT_TRUE(contains(src, "const EmbeddedShader shader_test_pattern_comp = {\"test/pattern.comp\", kWords, "));
    EXPECT_TRUE(contains(src, "0x07230203u,"));
    const std::string d = slurp(dep);
    EXPECT_EQ(d.rfind(cpp.string() + ":", 0), 0u) << d;
    EXPECT_TRUE(contains(d, (shadersDir() / "test/pattern.comp").lexically_normal().string()));
    EXPECT_TRUE(contains(d, (shadersDir() / "shared/test_pattern.h").lexically_normal().string()));
    EXPECT_TRUE(contains(d, (shadersDir() / "shared/glsl_cpp.h").lexically_normal().string()));
    auto bytes = readFile(spv);
    ASSERT_TRUE(bytes);
    ASSERT_GE(bytes->size(), 20u);
    EXPECT_EQ(bytes->size() % 4, 0u);
    EXPECT_EQ((*bytes)[0], 0x03);  // magic 0x07230203, little-endian
    EXPECT_EQ((*bytes)[3], 0x07);
    // The word count in the record is the .spv's.
    EXPECT_TRUE(contains(src, "kWords, " + std::to_string(bytes->size() / 4) + "};"));
    fs::remove_all(dir);
}

TEST(Shaderc, BrokenShaderExitsOneWithFileAndLine) {
    const fs::path dir = prism::test::scratchRoot();
    const fs::path cpp = dir / "broken.cpp";
    const ToolRun r = runShaderc(data("broken/main.comp").string() + " -o " + cpp.string() + " --depfile " +
                             (dir / "broken.d").string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(contains(r.output, data("broken/bad.h").string() + ":4: error: "));
    EXPECT_FALSE(fs::exists(cpp));  // no output, so the build cannot go on with a stale or half file
    EXPECT_FALSE(fs::exists(dir / "broken.d"));
    fs::remove_all(dir);
}

TEST(Shaderc, UsageErrorsExitTwo) {
    EXPECT_EQ(runShaderc("").exitCode, 2);
    const ToolRun unknown = runShaderc("x.comp -o y.cpp --frobnicate");
    EXPECT_EQ(unknown.exitCode, 2);
    EXPECT_TRUE(contains(unknown.output, "unknown option '--frobnicate'"));
    EXPECT_EQ(runShaderc("x.comp -o").exitCode, 2);
}

TEST(Shaderc, DepfileEscapesSpacesAndDollars) {
    const std::vector<fs::path> deps = {"/a b/c.h", "/d$e.h"};
    EXPECT_EQ(depfileText("/out dir/x.cpp", deps), "/out\\ dir/x.cpp: \\\n  /a\\ b/c.h \\\n  /d$$e.h\n");
    EXPECT_EQ(embeddedSymbol("ibl/pre-filter.comp"), "shader_ibl_pre_filter_comp");
}

TEST(Shaderc, EmbeddedSourceLayout) {
    const std::vector<uint32_t> words = {0x07230203u, 1, 2, 3, 4, 5, 6, 7, 8};
    const std::string s = embeddedSource(words, "a/\"q\".comp", "sym", "/src/a.comp");
    EXPECT_TRUE(contains(s, "    0x07230203u, 0x00000001u, 0x00000002u, 0x00000003u, 0x00000004u, 0x00000005u, "
                            "0x00000006u, 0x00000007u,\n    0x00000008u,\n};"));
    EXPECT_TRUE(contains(s, "const EmbeddedShader sym = {\"a/\\\"q\\\".comp\", kWords, 9};"));
}

}  // namespace
}  // namespace prism::shader
