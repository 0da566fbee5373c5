#include "gpu_test.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>

namespace prism::test {

namespace detail {
int g_expectDepth = 0;
uint64_t g_expected = 0;  // messages that arrived inside ExpectValidationMessages scopes
}  // namespace detail

namespace {
std::unique_ptr<vk::Context> g_ctx;
}

void releaseGpu() { g_ctx.reset(); }

vk::Context& gpu() {
    if (!g_ctx) g_ctx = [] {
        vk::ContextOptions o = vk::optionsFromEnvironment();
        o.validation = true;  // always, in tests
        o.cacheDir = scratchDir("pipeline-cache");
        auto created = vk::Context::create(o);
        if (!created) {
            std::fprintf(stderr, "GPU tests need a Vulkan 1.3 device: %s\n", created.error().c_str());
            std::exit(1);
        }
        return std::move(*created);
    }();
    return *g_ctx;
}

ExpectValidationMessages::ExpectValidationMessages() : start_(vk::validationMessageCount()) { detail::g_expectDepth++; }

ExpectValidationMessages::~ExpectValidationMessages() {
    detail::g_expected += seen();
    detail::g_expectDepth--;
}

uint64_t ExpectValidationMessages::seen() const { return vk::validationMessageCount() - start_; }

}  // namespace prism::test
