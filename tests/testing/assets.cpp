#include "testing/assets.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

namespace locshade::testing {

std::filesystem::path sourceDir() {
  return LOCSHADE_SOURCE_DIR;
}

std::filesystem::path asset(const std::string& relative) {
  return sourceDir() / "assets" / relative;
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::filesystem::path tempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  // The pid keeps parallel CTest runs of one test (core, sync, gpuav) apart.
  std::string name = "locshade-test-" + std::to_string(::getpid());
  if (info) name += std::string("-") + info->test_suite_name() + "-" + info->name();
  auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace locshade::testing
