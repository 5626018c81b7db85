#pragma once
// The engine's one error mechanism for bad input and failed system calls:
// locshade::Error, thrown by the engine and caught only in cli/ (and tests).
// Programming errors use assert. The engine never prints or exits.
#include <stdexcept>
#include <string>

namespace locshade {

// What went wrong, in words a user can act on: it names the file, the field
// and the value (e.g. "scene.gltf: accessors[3].count: 4611686018427387904
// elements overrun bufferView 2 (byteLength 96)").
class Error : public std::runtime_error {
 public:
  enum class Kind {
    InvalidInput,  // a malformed scene, stroke log or argument: exit code 2
    Runtime,       // the device, the file system, anything else: exit code 1
  };
  explicit Error(std::string message, Kind kind = Kind::InvalidInput)
      : std::runtime_error(std::move(message)), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

}  // namespace locshade
