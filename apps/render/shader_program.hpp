#pragma once
// A linked GLSL program from vertex and fragment source; throws std::runtime_error with the
// compiler's log when either stage fails.
#include <string>

#include "gl.hpp"

namespace phase::render {

class ShaderProgram {
 public:
  ShaderProgram(const char* vertexSource, const char* fragmentSource);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const { glUseProgram(id_); }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

}  // namespace phase::render
