#include "session/keys.h"

namespace locshade::session {

bool KeyRef::sameKey(const KeyRef& other) const {
  if (kind != other.kind) return false;
  switch (kind) {
    case edit::KeyKind::Time:
      return frame == other.frame;
    case edit::KeyKind::Light:
      return light == other.light && direction == other.direction;
    case edit::KeyKind::Expression:
      return instance == other.instance && target == other.target;
  }
  return false;
}

const gpu::Buffer* PendingKey::bufferOf(std::size_t instance) const {
  for (const auto& [i, buffer] : buffers)
    if (i == instance) return &buffer;
  return nullptr;
}

std::size_t PendingKey::bytes() const {
  std::size_t n = 0;
  for (const auto& [i, buffer] : buffers) n += buffer.size();
  return n;
}

}  // namespace locshade::session
