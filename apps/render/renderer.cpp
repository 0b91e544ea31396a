#include "renderer.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "contact_shadow.hpp"
#include "effect_shaders.hpp"
#include "gl.hpp"
#include "shader_program.hpp"
#include "shaders.hpp"
#include "shadow_map.hpp"
#include "smoke.hpp"

namespace phase::render {
namespace {

const Vec3f kBackground(0.93f, 0.94f, 0.96f);
const Vec3f kParticleColor(0.90f, 0.45f, 0.12f);
const Vec3f kPinnedColor(0.25f, 0.27f, 0.32f);
const Vec3f kHighlightColor(0.15f, 0.55f, 0.95f);
const Vec3f kSphereColliderColor(0.55f, 0.62f, 0.70f);
const Vec3f kLineColor(0.15f, 0.17f, 0.22f);
const Vec3f kClothFront(0.20f, 0.50f, 0.80f);
const Vec3f kClothBack(0.80f, 0.35f, 0.30f);
const Vec3f kPlaneColor(0.78f, 0.80f, 0.83f);
constexpr float kShadowDarkness = 0.6f;  // the ground's light taken by a full contact shadow

/// The unit sphere as latitude/longitude triangles: positions double as normals.
void buildUnitSphere(std::vector<float>& vertices, std::vector<GLuint>& indices) {
  constexpr int kRings = 12, kSegments = 20;
  constexpr float kPi = 3.14159265358979f;
  for (int r = 0; r <= kRings; ++r) {
    const float polar = kPi * static_cast<float>(r) / kRings;
    for (int s = 0; s <= kSegments; ++s) {
      const float azimuth = 2 * kPi * static_cast<float>(s) / kSegments;
      vertices.push_back(std::sin(polar) * std::cos(azimuth));
      vertices.push_back(std::cos(polar));
      vertices.push_back(std::sin(polar) * std::sin(azimuth));
    }
  }
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      const GLuint a = static_cast<GLuint>(r * (kSegments + 1) + s), b = a + kSegments + 1;
      indices.insert(indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
}

/// A vertex array with its buffers, deleted together.
struct VertexArray {
  GLuint vao = 0, vertices = 0, elements = 0, instances = 0;
  VertexArray() {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vertices);
    glGenBuffers(1, &elements);
    glGenBuffers(1, &instances);
  }
  ~VertexArray() {
    glDeleteBuffers(1, &instances);
    glDeleteBuffers(1, &elements);
    glDeleteBuffers(1, &vertices);
    glDeleteVertexArrays(1, &vao);
  }
  VertexArray(const VertexArray&) = delete;
  VertexArray& operator=(const VertexArray&) = delete;
};

template <class T>
void upload(GLenum target, GLuint buffer, const std::vector<T>& data) {
  glBindBuffer(target, buffer);
  glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(),
               GL_STREAM_DRAW);
}

void setMatrix(const ShaderProgram& p, const Eigen::Matrix4f& m) {
  glUniformMatrix4fv(p.uniform("viewProjection"), 1, GL_FALSE, m.data());  // column-major
}

void setVec3(const ShaderProgram& p, const char* name, const Vec3f& v) {
  glUniform3f(p.uniform(name), v.x(), v.y(), v.z());
}

}  // namespace

struct Renderer::Impl {
  ShaderProgram spheres{shaders::kSphereVertex,
                        (std::string(shaders::kSphereFragment) + shaders::kLighting).c_str()};
  ShaderProgram lines{shaders::kLineVertex, shaders::kLineFragment};
  ShaderProgram mesh{shaders::kMeshVertex,
                     (std::string(shaders::kMeshFragment) + shaders::kLighting).c_str()};
  ShaderProgram ground{shaders::kGroundVertex,
                       (std::string(shaders::kGroundFragment) + shaders::kLighting).c_str()};
  ShaderProgram sprites{shaders::kSpriteVertex, shaders::kSpriteFragment};
  VertexArray sphereArray, lineArray, meshArray, groundArray, spriteArray;
  GLsizei sphereIndexCount = 0;
  ShadowMap shadowMap;

  // Scratch buffers, kept to avoid reallocating every frame.
  std::vector<float> instanceData, lineVertices, meshVertices, groundVertices, spriteData;
  std::vector<GLuint> lineIndices, meshIndices;

  Impl() {
    std::vector<float> vertices;
    std::vector<GLuint> indices;
    buildUnitSphere(vertices, indices);
    sphereIndexCount = static_cast<GLsizei>(indices.size());
    glBindVertexArray(sphereArray.vao);
    upload(GL_ARRAY_BUFFER, sphereArray.vertices, vertices);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    upload(GL_ELEMENT_ARRAY_BUFFER, sphereArray.elements, indices);
    glBindBuffer(GL_ARRAY_BUFFER, sphereArray.instances);
    constexpr GLsizei kStride = 7 * sizeof(float);  // center, radius, colour
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, kStride, nullptr);
    glVertexAttribDivisor(1, 1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, kStride,
                          reinterpret_cast<const void*>(4 * sizeof(float)));
    glVertexAttribDivisor(2, 1);

    glBindVertexArray(lineArray.vao);
    glBindBuffer(GL_ARRAY_BUFFER, lineArray.vertices);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);

    glBindVertexArray(meshArray.vao);
    glBindBuffer(GL_ARRAY_BUFFER, meshArray.vertices);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));

    glBindVertexArray(groundArray.vao);
    glBindBuffer(GL_ARRAY_BUFFER, groundArray.vertices);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));

    // A sprite is a square of two triangles, instanced: centre, radius, colour, opacity.
    const std::vector<float> corners = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    glBindVertexArray(spriteArray.vao);
    upload(GL_ARRAY_BUFFER, spriteArray.vertices, corners);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, spriteArray.instances);
    for (GLuint attribute : {1u, 2u}) {
      glEnableVertexAttribArray(attribute);
      glVertexAttribPointer(attribute, 4, GL_FLOAT, GL_FALSE, 8 * sizeof(float),
                            reinterpret_cast<const void*>((attribute - 1) * 4 * sizeof(float)));
      glVertexAttribDivisor(attribute, 1);
    }
    glBindVertexArray(0);
  }

  void addSphere(const Vec3f& center, float radius, const Vec3f& color) {
    instanceData.insert(instanceData.end(), {center.x(), center.y(), center.z(), radius, color.x(),
                                             color.y(), color.z()});
  }

  void drawSpheres(const Scene& scene, const Eigen::Matrix4f& vp, const Vec3f& eye) {
    instanceData.clear();
    std::vector<std::uint8_t> onMesh(scene.points.size(), 0);
    if (!scene.showMeshParticles) {
      for (const auto& t : scene.triangles) {
        for (auto v : t)
          if (v < onMesh.size()) onMesh[v] = 1;
      }
    }
    for (std::size_t i = 0; i < scene.points.size(); ++i) {
      const bool pinned = i < scene.pinned.size() && scene.pinned[i];
      const bool highlighted = static_cast<int>(i) == scene.highlighted;
      if (i < scene.smokeAge.size() && scene.smokeAge[i] >= 0 && !highlighted) continue;
      // A cloth's own particles hide its shading: only its pins keep a marker.
      if (onMesh[i] && !pinned && !highlighted) continue;
      const Vec3f& color = static_cast<int>(i) == scene.highlighted ? kHighlightColor
                           : pinned                                 ? kPinnedColor
                                                                    : kParticleColor;
      addSphere(scene.points[i], scene.pointRadius, color);
    }
    for (const auto& a : scene.anchors)
      addSphere(a, scene.pointRadius * 0.5f, kPinnedColor);
    // A little smaller than it is: a cloth lying on it touches it at its vertices only, and
    // the ball would show through the middle of each of its flat triangles.
    for (const auto& s : scene.spheres)
      addSphere(s.center, s.radius * 0.98f, kSphereColliderColor);
    if (instanceData.empty()) return;
    spheres.use();
    setMatrix(spheres, vp);
    setVec3(spheres, "eye", eye);
    glBindVertexArray(sphereArray.vao);
    upload(GL_ARRAY_BUFFER, sphereArray.instances, instanceData);
    glDrawElementsInstanced(GL_TRIANGLES, sphereIndexCount, GL_UNSIGNED_INT, nullptr,
                            static_cast<GLsizei>(instanceData.size() / 7));
  }

  void drawLines(const Scene& scene, const Eigen::Matrix4f& vp) {
    if (scene.lines.empty()) return;
    lineVertices.clear();
    for (const auto* list : {&scene.points, &scene.anchors}) {
      for (const auto& p : *list)
        lineVertices.insert(lineVertices.end(), {p.x(), p.y(), p.z()});
    }
    const auto vertexCount = static_cast<GLuint>(lineVertices.size() / 3);
    lineIndices.clear();
    for (const auto& [a, b] : scene.lines) {
      if (a < vertexCount && b < vertexCount) lineIndices.insert(lineIndices.end(), {a, b});
    }
    lines.use();
    setMatrix(lines, vp);
    setVec3(lines, "color", kLineColor);
    glBindVertexArray(lineArray.vao);
    upload(GL_ARRAY_BUFFER, lineArray.vertices, lineVertices);
    upload(GL_ELEMENT_ARRAY_BUFFER, lineArray.elements, lineIndices);
    glDrawElements(GL_LINES, static_cast<GLsizei>(lineIndices.size()), GL_UNSIGNED_INT, nullptr);
  }

  /// Triangles over `positions` with smooth normals (face normals summed at each vertex).
  void drawMesh(const std::vector<Vec3f>& positions,
                const std::vector<std::array<std::uint32_t, 3>>& triangles,
                const Eigen::Matrix4f& vp, const Vec3f& eye, const Vec3f& front,
                const Vec3f& back) {
    std::vector<Vec3f> normals(positions.size(), Vec3f::Zero());
    meshIndices.clear();
    for (const auto& t : triangles) {
      if (t[0] >= positions.size() || t[1] >= positions.size() || t[2] >= positions.size())
        continue;
      const Vec3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
      for (auto v : t)
        normals[v] += n;
      meshIndices.insert(meshIndices.end(), {t[0], t[1], t[2]});
    }
    if (meshIndices.empty()) return;
    meshVertices.clear();
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const Vec3f n = normals[i].norm() > 0 ? normals[i].normalized() : Vec3f::UnitY();
      meshVertices.insert(meshVertices.end(), {positions[i].x(), positions[i].y(), positions[i].z(),
                                               n.x(), n.y(), n.z()});
    }
    mesh.use();
    setMatrix(mesh, vp);
    setVec3(mesh, "eye", eye);
    setVec3(mesh, "frontColor", front);
    setVec3(mesh, "backColor", back);
    glBindVertexArray(meshArray.vao);
    upload(GL_ARRAY_BUFFER, meshArray.vertices, meshVertices);
    upload(GL_ELEMENT_ARRAY_BUFFER, meshArray.elements, meshIndices);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(meshIndices.size()), GL_UNSIGNED_INT,
                   nullptr);
  }

  /// Each plane collider as a square around its point, darkened by the contact shadow of
  /// what stands or hovers above it.
  void drawGround(const Scene& scene, const Eigen::Matrix4f& vp, const Vec3f& eye) {
    for (const auto& plane : scene.planes) {
      shadowMap.render(shadowBlobs(scene, plane));
      const PlaneFrame frame(plane);
      const Vec3f u = frame.u * frame.half, v = frame.v * frame.half;
      groundVertices.clear();
      // Two triangles; the texture coordinates run from 0 to 1 across the square.
      for (const auto& [a, b] : {std::pair{-1, -1}, std::pair{1, -1}, std::pair{1, 1},
                                 std::pair{-1, -1}, std::pair{1, 1}, std::pair{-1, 1}}) {
        const Vec3f p = frame.center + static_cast<float>(a) * u + static_cast<float>(b) * v;
        groundVertices.insert(groundVertices.end(),
                              {p.x(), p.y(), p.z(), (a + 1) / 2.0f, (b + 1) / 2.0f});
      }
      ground.use();
      setMatrix(ground, vp);
      setVec3(ground, "eye", eye);
      setVec3(ground, "planeNormal", frame.normal);
      setVec3(ground, "baseColor", kPlaneColor);
      glUniform1i(ground.uniform("shadow"), 0);
      glUniform1f(ground.uniform("shadowDarkness"), kShadowDarkness);
      shadowMap.bindTexture();
      glBindVertexArray(groundArray.vao);
      upload(GL_ARRAY_BUFFER, groundArray.vertices, groundVertices);
      glDrawArrays(GL_TRIANGLES, 0, 6);
    }
  }

  /// Smoke last, over everything opaque: sorted back to front and blended "over" with
  /// premultiplied alpha, tested against the depth buffer but not writing it, so that a
  /// sprite never hides the one behind it and solid things in front still hide the smoke.
  void drawSmoke(const Scene& scene, const OrbitCamera& camera, const Eigen::Matrix4f& vp) {
    std::vector<Sprite> list = smokeSprites(scene);
    if (list.empty()) return;
    const Eigen::Matrix4f view = camera.view();
    sortBackToFront(list, view);
    spriteData.clear();
    for (const auto& sp : list) {
      spriteData.insert(spriteData.end(), {sp.center.x(), sp.center.y(), sp.center.z(), sp.radius,
                                           sp.color.x(), sp.color.y(), sp.color.z(), sp.opacity});
    }
    sprites.use();
    setMatrix(sprites, vp);
    setVec3(sprites, "cameraRight", view.block<1, 3>(0, 0).transpose());
    setVec3(sprites, "cameraUp", view.block<1, 3>(1, 0).transpose());
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glBindVertexArray(spriteArray.vao);
    upload(GL_ARRAY_BUFFER, spriteArray.instances, spriteData);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(list.size()));
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

void Renderer::draw(const Scene& scene, const OrbitCamera& camera, const Viewport& viewport) {
  const int width = viewport.width, height = viewport.height;
  glViewport(viewport.x, viewport.y, width, height);
  glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1);
  glDisable(GL_SCISSOR_TEST);  // clear all of it, whatever the last user of the context left
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);  // the mesh is two-sided
  const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
  const Eigen::Matrix4f vp = camera.projection(aspect) * camera.view();
  const Vec3f eye = camera.eye();
  glDisable(GL_BLEND);
  impl_->drawGround(scene, vp, eye);
  impl_->drawMesh(scene.points, scene.triangles, vp, eye, kClothFront, kClothBack);
  impl_->drawSpheres(scene, vp, eye);
  impl_->drawLines(scene, vp);
  impl_->drawSmoke(scene, camera, vp);
  glBindVertexArray(0);
}

}  // namespace phase::render
