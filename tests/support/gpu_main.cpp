// main() of every GPU test binary. The validation net: a listener notes the validation-message count when a test
// starts and, when it ends, fails it if new messages arrived (those inside ExpectValidationMessages excepted).
// gtest records failures added in OnTestEnd against the test that just ran; the net is installed before the
// result printer so that the printed verdict already includes them.
#include <gtest/gtest.h>

#include "gpu_test.h"

namespace prism::test::detail {
extern uint64_t g_expected;
}

namespace {

class ValidationNet : public testing::EmptyTestEventListener {
    uint64_t before_ = 0, expectedBefore_ = 0;

    void OnTestStart(const testing::TestInfo&) override {
        before_ = prism::vk::validationMessageCount();
        expectedBefore_ = prism::test::detail::g_expected;
    }
    void OnTestEnd(const testing::TestInfo&) override {
        const uint64_t raised = prism::vk::validationMessageCount() - before_;
        const uint64_t expected = prism::test::detail::g_expected - expectedBefore_;
        if (raised > expected)
            ADD_FAILURE() << "validation net: " << (raised - expected)
                          << " Vulkan validation message(s) during this test (logged above)";
    }
};

// Destroying the device is where leaked objects are reported: do it under the net too.
class ReleaseContext : public testing::Environment {
    void TearDown() override {
        const uint64_t before = prism::vk::validationMessageCount();
        prism::test::releaseGpu();
        const uint64_t raised = prism::vk::validationMessageCount() - before;
        if (raised) ADD_FAILURE() << "validation net: " << raised << " message(s) while destroying the device";
    }
};

}  // namespace

int main(int argc, char** argv) {
    testing::InitGoogleTest(&argc, argv);
    auto& listeners = testing::UnitTest::GetInstance()->listeners();
    auto* printer = listeners.Release(listeners.default_result_printer());
    listeners.Append(new ValidationNet);
    if (printer) listeners.Append(printer);
    testing::AddGlobalTestEnvironment(new ReleaseContext);
    return RUN_ALL_TESTS();
}
