#pragma once
// A Vulkan context for GPU tests, with the Khronos validation layer on and a
// check after every test that the layer sent no message. The mode comes from
// LOCSHADE_VALIDATION: "core" (default), "sync" (synchronization validation)
// or "gpuav" (GPU-assisted validation); CTest runs the GPU suites in all three.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "gpu/context.h"

namespace locshade::testing {

inline gpu::Validation validationFromEnvironment() {
  const char* env = std::getenv("LOCSHADE_VALIDATION");
  const std::string mode = env ? env : "core";
  if (mode == "sync") return gpu::Validation::Synchronization;
  if (mode == "gpuav") return gpu::Validation::GpuAssisted;
  if (mode == "off") return gpu::Validation::Off;
  return gpu::Validation::Core;
}

// One context per test binary (creating one with validation costs ~0.1-0.5 s).
inline gpu::Context& sharedContext() {
  static std::unique_ptr<gpu::Context> context = [] {
    gpu::ContextOptions options;
    options.validation = validationFromEnvironment();
    return std::make_unique<gpu::Context>(options);
  }();
  return *context;
}

// Base fixture: fails the test on any validation message sent during it.
class GpuTest : public ::testing::Test {
 protected:
  gpu::Context& context() { return sharedContext(); }
  void SetUp() override { sharedContext().clearValidationMessages(); }
  void TearDown() override {
    const auto messages = sharedContext().validationMessages();
    EXPECT_TRUE(messages.empty()) << messages.size() << " validation message(s), first: "
                                  << (messages.empty() ? "" : messages.front());
  }
};

}  // namespace locshade::testing
