#version 460
// The capture pipeline's fragment stage: never runs (every point is clipped).
layout(location = 0) out vec4 fragColor;
void main() { fragColor = vec4(0.0); }
