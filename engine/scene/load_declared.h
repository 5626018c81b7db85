#pragma once
// Internal to scene::load: what the file declares (scene::DeclaredScene),
// counted from its JSON after the references the count reads are checked.
#include "scene/load.h"
#include "scene/load_context.h"

namespace locshade::scene::detail {

// The triangle primitives with their accessor counts, the instances that draw
// them, the decoded images (`imageBytes`, from checkImages) and the values of
// animations and skins. Refuses, before anything is decoded, a triangle list
// whose index (or non-indexed vertex) count is not a multiple of 3.
DeclaredScene declareScene(const LoadContext& ctx, std::uint64_t imageBytes);

}  // namespace locshade::scene::detail
