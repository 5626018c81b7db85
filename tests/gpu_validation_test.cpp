// Negative tests of the validation modes: each mode must report the mistake
// it exists for, so a layer that is silently missing, disabled or configured
// wrong fails here instead of letting every other GPU suite pass. Each test
// makes its own context in a fixed mode, whatever LOCSHADE_VALIDATION says
// (CTest also runs this binary whole in sync and gpuav modes), and checks a
// correct twin of the misuse stays silent, so the message is the misuse's.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "shaders/test_copy_comp.h"
#include "shaders/test_read_at_comp.h"

namespace locshade::gpu {
namespace {

using Push = std::array<std::uint32_t, 4>;  // the test shaders' uvec4

ContextOptions withValidation(Validation validation) {
  ContextOptions options;
  options.validation = validation;
  return options;
}

std::size_t countContaining(const std::vector<std::string>& messages, const std::string& text) {
  return static_cast<std::size_t>(
      std::count_if(messages.begin(), messages.end(),
                    [&](const std::string& m) { return m.find(text) != std::string::npos; }));
}

// Shows the first message holding `text` in the test's output (what the
// layer said, for whoever reads the log).
void show(const std::vector<std::string>& messages, const std::string& text) {
  for (const std::string& m : messages)
    if (m.find(text) != std::string::npos) {
      std::cout << "[ layer   ] " << m << "\n";
      return;
    }
}

std::string listed(const std::vector<std::string>& messages) {
  std::string out;
  for (const std::string& m : messages) out += "\n  " + m;
  return out.empty() ? " (none)" : out;
}

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

// Synchronization validation: a dispatch reads the buffer the previous one
// wrote, with no barrier between them (lavapipe computes the right result
// anyway; core validation says nothing).
TEST(GpuValidationTest, SyncModeReportsMissingBarrier) {
  Context context(withValidation(Validation::Synchronization));
  constexpr std::uint32_t kCount = 256;
  Buffer a(context, kCount * sizeof(float), kStorage, "a");
  Buffer b(context, kCount * sizeof(float), kStorage, "b");
  Buffer c(context, kCount * sizeof(float), kStorage, "c");
  std::fill_n(a.as<float>().data(), kCount, 1.0f);
  ComputePipeline copy(context, locshade_spv_test_copy_comp, 2, sizeof(Push), "test_copy");
  const Push push{kCount, 0, 0, 0};
  const auto record = [&](bool barrier) {
    context.submit([&](VkCommandBuffer cb) {
      copy.dispatch(cb, {&a, &b}, &push, groupsFor(kCount, 64));  // writes b
      if (barrier) passBarrier(cb);
      copy.dispatch(cb, {&b, &c}, &push, groupsFor(kCount, 64));  // reads b
    });
  };
  context.clearValidationMessages();
  record(true);
  EXPECT_TRUE(context.validationMessages().empty()) << listed(context.validationMessages());

  context.clearValidationMessages();
  record(false);
  const auto messages = context.validationMessages();
  EXPECT_GE(countContaining(messages, "SYNC-HAZARD"), 1u) << listed(messages);
  show(messages, "SYNC-HAZARD");
  EXPECT_GE(countContaining(messages, "READ_AFTER_WRITE"), 1u) << listed(messages);
  EXPECT_EQ(c.as<float>()[0], 3.0f);  // the hazard is invisible in the result here
}

// GPU-assisted validation: a shader reads element `index` (a push constant)
// of a 16-float storage buffer (lavapipe returns 0 for the read silently).
TEST(GpuValidationTest, GpuAssistedModeReportsOutOfBoundsRead) {
  Context context(withValidation(Validation::GpuAssisted));
  Buffer src(context, 16 * sizeof(float), kStorage, "src");
  Buffer dst(context, 16 * sizeof(float), kStorage, "dst");
  for (std::size_t i = 0; i < 16; ++i) src.as<float>()[i] = static_cast<float>(i);
  ComputePipeline readAt(context, locshade_spv_test_read_at_comp, 2, sizeof(Push), "test_read_at");
  const auto run = [&](std::uint32_t index) {
    const Push push{index, 0, 0, 0};
    context.submit([&](VkCommandBuffer cb) { readAt.dispatch(cb, {&src, &dst}, &push, 1); });
  };
  context.clearValidationMessages();
  run(15);
  EXPECT_TRUE(context.validationMessages().empty()) << listed(context.validationMessages());
  EXPECT_EQ(dst.as<float>()[0], 15.0f);

  context.clearValidationMessages();
  run(1000);
  const auto messages = context.validationMessages();
  EXPECT_GE(countContaining(messages, "out of bounds"), 1u) << listed(messages);
  EXPECT_GE(countContaining(messages, "VUID-vkCmdDispatch-None-02706"), 1u) << listed(messages);
  show(messages, "out of bounds");
}

// Core checks: a buffer without VK_BUFFER_USAGE_STORAGE_BUFFER_BIT bound as a
// storage buffer through the engine's own dispatch helper.
TEST(GpuValidationTest, CoreModeReportsStorageBufferWithoutStorageUsage) {
  Context context(withValidation(Validation::Core));
  constexpr std::uint32_t kCount = 64;
  Buffer src(context, kCount * sizeof(float), kStorage, "src");
  Buffer good(context, kCount * sizeof(float), kStorage, "good");
  Buffer bad(context, kCount * sizeof(float), VK_BUFFER_USAGE_TRANSFER_DST_BIT, "bad");
  ComputePipeline copy(context, locshade_spv_test_copy_comp, 2, sizeof(Push), "test_copy");
  const Push push{kCount, 0, 0, 0};
  context.clearValidationMessages();
  context.submit([&](VkCommandBuffer cb) { copy.dispatch(cb, {&src, &good}, &push, 1); });
  EXPECT_TRUE(context.validationMessages().empty()) << listed(context.validationMessages());

  context.clearValidationMessages();
  context.submit([&](VkCommandBuffer cb) { copy.dispatch(cb, {&src, &bad}, &push, 1); });
  const auto messages = context.validationMessages();
  EXPECT_GE(countContaining(messages, "VUID-VkWriteDescriptorSet-descriptorType-00331"), 1u)
      << listed(messages);
  show(messages, "VUID-VkWriteDescriptorSet-descriptorType-00331");
}

}  // namespace
}  // namespace locshade::gpu
