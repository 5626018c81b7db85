#version 460
#extension GL_GOOGLE_include_directive : require
// The face-map bake's sweep (bake/face_map.h, docs/face-map.md): per texel
// of the face's UV raster, the key light swept round the head from the
// front (angle 0) to the back (pi) on each side, and the angle at which the
// texel stops being lit (L.N + o >= d0). The boundary is the one that
// misclassifies the fewest angles of the sweep (the first such), placed
// between its two angles where the linear interpolation of L.N + o - d0
// crosses 0; a texel lit at every angle gets pi, one in shade at every angle
// 0. A texel whose state changes more than once, or that turns lit as the
// light goes round, is flagged: no threshold holds it. The same sweep above
// and below the sweep's elevation, with and without the edit, flags texels
// where the edit moves the boundary by a different angle there. A texel
// without an edit (every offset 0), and the unedited references of the
// probes, are swept in closed form (closedForm: L.N - d0 is a sinusoid of
// the angle), so the cost is in the edited texels.
// Rows and channels: layout.h (FaceSweepPush); rows are padded to groups of
// four floats and read as vec4 dot products.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Channels { float channels[]; };
layout(std430, binding = 1) readonly buffer Spread { float spread[]; };
layout(std430, binding = 2) readonly buffer Rows { vec4 rows[]; };
layout(std430, binding = 3) readonly buffer Tolerance { float tolerance[]; };
layout(std430, binding = 4) writeonly buffer Right { float outRight[]; };
layout(std430, binding = 5) writeonly buffer Left { float outLeft[]; };
layout(std430, binding = 6) writeonly buffer Flags { uint outFlags[]; };
layout(push_constant) uniform Push { FaceSweepPush pc; };

const uint kMaxGroups = (kFaceMaxChannels + 3u) / 4u;
// The texel's channels in groups of four (zero past the last), and its
// unedited first group (N, -d0).
vec4 x[kMaxGroups];
vec4 plain;

struct Sweep {
  float angle;       // radians: where the texel stops being lit
  uint transitions;  // changes of state between consecutive angles
  bool litFirst;     // lit at angle 0
};

// One set of `count` rows from `first`, `step` radians apart, each row
// `stride` groups of four: L.N + o - d0.
Sweep sweep(uint first, uint count, float step, uint stride) {
  int walk = 0;
  int best = 0;
  uint boundary = 0u;  // rows before it lit, from it in shade
  float before = 0.0;
  float after = 0.0;
  bool capture = false;
  bool previous = false;
  Sweep s;
  s.transitions = 0u;
  s.litFirst = false;
  for (uint r = 0u; r < count; ++r) {
    uint at = (first + r) * stride;
    float f = dot(rows[at], x[0]);
    for (uint g = 1u; g < stride; ++g) f += dot(rows[at + g], x[g]);
    bool lit = f >= 0.0;
    if (capture) {
      after = f;
      capture = false;
    }
    if (r == 0u) s.litFirst = lit;
    else if (lit != previous) s.transitions += 1u;
    previous = lit;
    walk += lit ? -1 : 1;
    if (walk < best) {
      best = walk;
      boundary = r + 1u;
      before = f;
      capture = true;
    }
  }
  if (boundary == 0u) s.angle = 0.0;
  else if (boundary == count) s.angle = float(count - 1u) * step;
  else s.angle = (float(boundary) - 1.0 + before / (before - after)) * step;
  return s;
}

// The unedited sweep of unit normal n on `side` (+1 right, -1 left) at
// `elevation` in closed form: f = a cos(t) + b sin(t) + c = r cos(t - phi) + c
// is lit on the arc |t - phi| <= acos(-c / r) (mod 2 pi); its crossings in
// (0, pi) and the boundary that misclassifies the least of [0, pi] (the
// continuous form of sweep()'s rule, ties to the earlier boundary).
Sweep closedForm(vec3 n, float side, float elevation) {
  float ce = cos(elevation);
  float a = ce * dot(pc.forward.xyz, n);
  float b = side * ce * dot(pc.right.xyz, n);
  float c = sin(elevation) * dot(pc.up.xyz, n) - pc.params.w;
  float r = length(vec2(a, b));
  const float pi = 3.14159265358979;
  Sweep s;
  s.litFirst = a + c >= 0.0;
  s.transitions = 0u;
  float crossings[2];
  if (r > 0.0 && abs(c) < r) {
    float phi = atan(b, a);
    float d = acos(-c / r);
    for (int k = -1; k <= 1; ++k) {
      for (int e = 0; e < 2; ++e) {
        float t = phi + (e == 0 ? -d : d) + float(k) * 2.0 * pi;
        if (t > 0.0 && t < pi && s.transitions < 2u) crossings[s.transitions++] = t;
      }
    }
    if (s.transitions == 2u && crossings[0] > crossings[1]) {
      float t = crossings[0];
      crossings[0] = crossings[1];
      crossings[1] = t;
    }
  }
  if (s.transitions == 0u) {
    s.angle = s.litFirst ? pi : 0.0;
  } else if (s.transitions == 1u) {
    float t = crossings[0];
    s.angle = s.litFirst ? t : (pi - t <= t ? 0.0 : pi);
  } else {
    float t1 = crossings[0], t2 = crossings[1];
    s.angle = s.litFirst ? (pi - t2 <= t2 - t1 ? t1 : pi) : (t2 - t1 <= t1 ? 0.0 : t2);
  }
  return s;
}

bool representable(Sweep s) {
  return s.transitions == 0u || (s.transitions == 1u && s.litFirst);
}

// Whether the edit moves the boundary on `side` at the probes above and
// below the sweep's elevation (sets `up` and `down`) by more than the
// tolerance away from `editShift`, how far it moves it at the sweep's.
bool elevationDependent(uint up, uint down, float side, uint stride, float editShift) {
  for (uint k = 0u; k < 2u; ++k) {
    float edited = sweep(k == 0u ? up : down, pc.counts.w, pc.params.y, stride).angle;
    float unedited = closedForm(plain.xyz, side, k == 0u ? pc.elevations.y : pc.elevations.z).angle;
    if (abs((edited - unedited) - editShift) > pc.params.z) return true;
  }
  return false;
}

void main() {
  uint i = INVOCATION_INDEX();
  uint texels = pc.counts.x;
  if (i >= texels) return;
  if (floatBitsToUint(channels[i]) == kBakeUncoveredBits) {
    outRight[i] = uintBitsToFloat(kBakeUncoveredBits);
    outLeft[i] = uintBitsToFloat(kBakeUncoveredBits);
    outFlags[i] = 0u;
    return;
  }
  uint flags = kFaceCovered;
  uint count = pc.counts.y;
  uint stride = (count + 3u) / 4u;
  bool edited = false;
  for (uint g = 0u; g < stride; ++g) x[g] = vec4(0.0);
  for (uint c = 0u; c < count; ++c) {
    float v = channels[c * texels + i];
    x[c / 4u][c % 4u] = v;
    if (c >= 3u && v != 0.0) edited = true;
    if (spread[c * texels + i] > tolerance[c]) flags |= kFaceOverlap;
  }
  plain = vec4(x[0].xyz, -pc.params.w);
  x[0].w -= pc.params.w;
  uint main = pc.counts.z;
  uint probe = pc.counts.w;
  Sweep right, left;
  if (!edited) {
    // L.N - d0 alone, in closed form, and no edit to move
    right = closedForm(plain.xyz, 1.0, pc.elevations.x);
    left = closedForm(plain.xyz, -1.0, pc.elevations.x);
  } else {
    right = sweep(0u, main, pc.params.x, stride);
    left = sweep(main, main, pc.params.x, stride);
    if (probe > 0u) {
      uint sets = 2u * main;
      float rightShift = right.angle - closedForm(plain.xyz, 1.0, pc.elevations.x).angle;
      float leftShift = left.angle - closedForm(plain.xyz, -1.0, pc.elevations.x).angle;
      if (elevationDependent(sets, sets + probe, 1.0, stride, rightShift))
        flags |= kFaceRightElevation;
      if (elevationDependent(sets + 2u * probe, sets + 3u * probe, -1.0, stride, leftShift))
        flags |= kFaceLeftElevation;
    }
  }
  if (right.transitions > 1u) flags |= kFaceRightFlipsTwice;
  else if (!representable(right)) flags |= kFaceRightTurnsLit;
  if (left.transitions > 1u) flags |= kFaceLeftFlipsTwice;
  else if (!representable(left)) flags |= kFaceLeftTurnsLit;
  outRight[i] = right.angle;
  outLeft[i] = left.angle;
  outFlags[i] = flags;
}
