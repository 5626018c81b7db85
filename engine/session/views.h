#pragma once
// The views a session renders a frame in, one table for every front end
// (locshade-replay --view, the painter's "view"): the raster pass's modes, and
// before-after, the unedited frame and the edited one side by side, which is
// composed here and nowhere else.
#include <optional>
#include <string>
#include <string_view>

#include "render/renderer.h"

namespace locshade::session {

enum class View { Toon, Offset, Contours, BeforeAfter, Classes };

// The view's name as --view and the painter spell it ("before-after").
std::string describeView(View view);
// The view `name` names, if any.
std::optional<View> findView(std::string_view name);
// The raster pass's mode for the view (before-after: the edited half).
render::ViewMode rasterMode(View view);

// Two images of one size and pixel format side by side: `left` then `right`
// (before-after: unedited left, edited right).
render::FrameImage sideBySide(const render::FrameImage& left, const render::FrameImage& right);

}  // namespace locshade::session
