#pragma once
// GLSL 3.30 core sources of the soft effects: smoke sprites, the contact-shadow blobs, and the
// ground plane that the shadow darkens. The lit ones are linked with shaders::kLighting.
namespace phase::render::shaders {

// A camera-facing square per sprite: the corner is placed along the camera's right and up.
inline constexpr const char* kSpriteVertex = R"(#version 330 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 centerRadius;
layout(location = 2) in vec4 colorOpacity;
uniform mat4 viewProjection;
uniform vec3 cameraRight;
uniform vec3 cameraUp;
out vec2 offset;
out vec4 tint;
flat out float seed;
void main() {
  offset = corner;
  tint = colorOpacity;
  seed = float(gl_InstanceID);
  vec3 p = centerRadius.xyz + centerRadius.w * (corner.x * cameraRight + corner.y * cameraUp);
  gl_Position = viewProjection * vec4(p, 1.0);
}
)";

// A smooth radial falloff, (1 - r^2)^2: zero with zero slope at the rim, so no edge shows.
// The output is premultiplied by its alpha (blended with ONE, ONE_MINUS_SRC_ALPHA). Into an
// 8-bit target (the viewer's window) each of hundreds of faint sprites would round the same
// way over a whole disc and leave its rim as a ring: a dither of half a level per fragment
// (interleaved gradient noise, shifted per sprite so that the sprites' errors do not add
// up) breaks the rings into noise. `phase render` draws smoke into half floats instead.
inline constexpr const char* kSpriteFragment = R"(#version 330 core
in vec2 offset;
in vec4 tint;
flat in float seed;
out vec4 fragColor;
void main() {
  float r2 = dot(offset, offset);
  if (r2 >= 1.0) discard;
  float alpha = tint.a * (1.0 - r2) * (1.0 - r2);
  vec2 at = gl_FragCoord.xy + vec2(5.588238, 7.1) * seed;
  float noise = fract(52.9829189 * fract(dot(at, vec2(0.06711056, 0.00583715))));
  float scale = max(alpha + (noise - 0.5) / 255.0, 0.0) / max(alpha, 1e-6);
  fragColor = vec4(tint.rgb * alpha, alpha) * scale;
}
)";

// A blob of the contact shadow, drawn straight into the plane's square: clip space is the
// plane's (-1, -1) to (1, 1).
inline constexpr const char* kBlobVertex = R"(#version 330 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 blob;
out vec2 offset;
out float strength;
void main() {
  offset = corner;
  strength = blob.w;
  gl_Position = vec4(blob.xy + blob.z * corner, 0.0, 1.0);
}
)";

// Summed by additive blending into a one-channel texture, which saturates at 1.
inline constexpr const char* kBlobFragment = R"(#version 330 core
in vec2 offset;
in float strength;
out vec4 fragColor;
void main() {
  float r2 = dot(offset, offset);
  if (r2 >= 1.0) discard;
  fragColor = vec4(strength * (1.0 - r2) * (1.0 - r2));
}
)";

inline constexpr const char* kGroundVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 planeCoordinates;
uniform mat4 viewProjection;
out vec3 worldPosition;
out vec2 shadowCoordinates;
void main() {
  worldPosition = position;
  shadowCoordinates = planeCoordinates;
  gl_Position = viewProjection * vec4(position, 1.0);
}
)";

inline constexpr const char* kGroundFragment = R"(#version 330 core
in vec3 worldPosition;
in vec2 shadowCoordinates;
uniform vec3 eye;
uniform vec3 planeNormal;
uniform vec3 baseColor;
uniform sampler2D shadow;
uniform float shadowDarkness;
out vec4 fragColor;
vec3 shade(vec3 n, vec3 viewDir, vec3 base);
void main() {
  vec3 n = normalize(planeNormal);
  if (!gl_FrontFacing) n = -n;
  float occlusion = texture(shadow, shadowCoordinates).r;
  vec3 lit = shade(n, normalize(eye - worldPosition), baseColor);
  fragColor = vec4(lit * (1.0 - shadowDarkness * occlusion), 1.0);
}
)";

}  // namespace phase::render::shaders
