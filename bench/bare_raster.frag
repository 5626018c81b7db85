#version 460
// The yardstick's fragment shader: one constant colour, no varyings.
layout(location = 0) out vec4 fragColor;

void main() { fragColor = vec4(1.0, 0.5, 0.25, 1.0); }
