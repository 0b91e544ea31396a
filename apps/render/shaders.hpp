#pragma once
// The renderer's GLSL 3.30 core sources: instanced lit spheres, flat lines, and a lit
// two-sided triangle mesh. All light with one directional key light plus ambient.
namespace phase::render::shaders {

inline constexpr const char* kLighting = R"(
vec3 shade(vec3 n, vec3 viewDir, vec3 base) {
  vec3 light = normalize(vec3(0.35, 0.9, 0.45));
  float diffuse = max(dot(n, light), 0.0);
  float fill = max(dot(n, -light), 0.0) * 0.15;
  vec3 h = normalize(light + viewDir);
  float specular = pow(max(dot(n, h), 0.0), 48.0) * 0.35 * step(0.0, diffuse);
  return base * (0.25 + 0.75 * diffuse + fill) + vec3(specular);
}
)";

inline constexpr const char* kSphereVertex = R"(#version 330 core
layout(location = 0) in vec3 unitPosition;
layout(location = 1) in vec4 centerRadius;
layout(location = 2) in vec3 color;
uniform mat4 viewProjection;
out vec3 worldPosition;
out vec3 normal;
out vec3 baseColor;
void main() {
  worldPosition = centerRadius.xyz + centerRadius.w * unitPosition;
  normal = unitPosition;
  baseColor = color;
  gl_Position = viewProjection * vec4(worldPosition, 1.0);
}
)";

inline constexpr const char* kSphereFragment = R"(#version 330 core
in vec3 worldPosition;
in vec3 normal;
in vec3 baseColor;
uniform vec3 eye;
out vec4 fragColor;
vec3 shade(vec3 n, vec3 viewDir, vec3 base);
void main() {
  fragColor = vec4(shade(normalize(normal), normalize(eye - worldPosition), baseColor), 1.0);
}
)";

inline constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 viewProjection;
void main() { gl_Position = viewProjection * vec4(position, 1.0); }
)";

inline constexpr const char* kLineFragment = R"(#version 330 core
uniform vec3 color;
out vec4 fragColor;
void main() { fragColor = vec4(color, 1.0); }
)";

inline constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 vertexNormal;
uniform mat4 viewProjection;
out vec3 worldPosition;
out vec3 normal;
void main() {
  worldPosition = position;
  normal = vertexNormal;
  gl_Position = viewProjection * vec4(position, 1.0);
}
)";

// Two-sided: the back face is lit with the flipped normal and its own colour, so a cloth
// looks right from either side.
inline constexpr const char* kMeshFragment = R"(#version 330 core
in vec3 worldPosition;
in vec3 normal;
uniform vec3 eye;
uniform vec3 frontColor;
uniform vec3 backColor;
out vec4 fragColor;
vec3 shade(vec3 n, vec3 viewDir, vec3 base);
void main() {
  vec3 n = normalize(normal);
  if (!gl_FrontFacing) n = -n;
  vec3 base = gl_FrontFacing ? frontColor : backColor;
  fragColor = vec4(shade(n, normalize(eye - worldPosition), base), 1.0);
}
)";

}  // namespace phase::render::shaders
