#pragma once
namespace locshade::replay {
// Reported by --version and in report.json; bump with user-visible changes.
inline constexpr const char* kVersion = "0.1.0";
}  // namespace locshade::replay
