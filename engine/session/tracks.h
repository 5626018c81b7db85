#pragma once
// Edits of a stroke log's key tracks (its camera, light directions and
// expression weights), as a front end makes them: each returns the log's
// header with one key set, and refuses, naming `request` and the field, what
// the header cannot take. The session reopens on the result
// (Session::setCamera, setLightKey, setExpressionKey), where the stroke
// log's own rules check it again.
#include <string>

#include <glm/glm.hpp>

#include "edit/stroke_log.h"
#include "render/renderer.h"
#include "session/shot.h"

namespace locshade::session {

// The header with `camera` as its camera at every frame.
edit::StrokeLog withCamera(edit::StrokeLog header, const render::CameraState& camera);

// The header with light `light`'s direction at `frame` as a key of its track
// (replacing a key at that frame; the first key also sets the light's
// direction). A header without lights first gets the shot's lights
// (shotLights). `light` must be a light the shot shades and directional;
// `direction` non-zero.
edit::StrokeLog withLightKey(edit::StrokeLog header, const Shot& shot, int timelineFrames,
                             int light, int frame, glm::dvec3 direction,
                             const std::string& request);

// The header with `expression`'s weight at `frame` as a key of its weight
// track (a new track when the header has none for it).
edit::StrokeLog withExpressionKey(edit::StrokeLog header, const edit::ExpressionRef& expression,
                                  int frame, double weight);

// The shot's lights as a log's lights: each light as frame 0 shades it. A
// spot light, a light with a range, more lights than the shader shades, or
// a light that moves within the first `timelineFrames` frames has no log
// form: refused, naming `request`.
std::vector<edit::LightSpec> shotLights(const Shot& shot, int timelineFrames,
                                        const std::string& request);

}  // namespace locshade::session
