// GPU test support: the shared validated Vulkan context and the validation-message net.
#pragma once
#include <filesystem>

#include "scratch.h"
#include "vk/context.h"

namespace prism::test {

// The process-wide context: validation layer on, pipeline cache in the process's scratch root (scratch.h).
// Created on first use; a failure to create it fails the calling test with the reason.
vk::Context& gpu();

// Destroys the shared context (the harness does this after the last test, under the validation net).
void releaseGpu();

// A scope in which validation messages are expected (the harness self-test): they do not fail the test.
class ExpectValidationMessages {
public:
    ExpectValidationMessages();
    ~ExpectValidationMessages();
    uint64_t seen() const;  // messages since the scope began
private:
    uint64_t start_;
};

}  // namespace prism::test
