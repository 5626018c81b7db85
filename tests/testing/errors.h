// The message a call fails with, for tests that check what an error says.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>

#include "error.h"

namespace locshade::testing {

// The message of the locshade::Error `f` throws, or "<no error>" when it
// returns; with `kind`, a failure unless the error is of that kind.
inline std::string errorMessage(const std::function<void()>& f,
                                std::optional<Error::Kind> kind = std::nullopt) {
  try {
    f();
  } catch (const Error& e) {
    if (kind) {
      EXPECT_EQ(e.kind(), *kind) << e.what();
    }
    return e.what();
  }
  return "<no error>";
}

}  // namespace locshade::testing
