// SPDX-License-Identifier: BSD-3-Clause
/// @file GlslRunner.h
/// @brief The GLSL BVH query (Rendering/glsl/vtkBVHVolumeQueryFS.glsl) in a
/// headless OSMesa core context (Mesa llvmpipe), no VTK: one fragment per
/// query.
///
/// The ray comes from two RGBA32F textures (origin, t) and (direction,
/// tmax); the fragment writes (found, enter, exit, nodes visited) into an
/// RGBA32F colour attachment. The fragment shader is "#version 330 core" +
/// the .glsl file + main(). Every GL entry point comes through
/// OSMesaGetProcAddress (libOSMesa carries its own dispatch; nothing links
/// libGL).
#pragma once

#include <GL/osmesa.h>

#include "LinearBvh.h"
#include "RayTraversal.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace bvhv::glsl
{

/// BVHV_GLSL_QUERY_FS from the environment, else the source tree's
/// vtkBVHVolumeQueryFS.glsl.
std::string queryShaderPath();

/// The headless context, the program, and the per-batch textures.
class GlslRunner
{
public:
  std::string error; // empty when usable
  std::string renderer;
  int maxTexture = 0;

  GlslRunner();
  ~GlslRunner();

  /// Uploads the node array, `width` texels per row: two texels per node,
  /// and the one-texel layout (packCompactNodes) for layouts 1 and 2; layout
  /// 3's texels (widenedFloatNodes) are uploaded per draw, for its widening.
  void setBvh(const LinearBvh& bvh, int width);

  struct Query
  {
    glm::vec3 origin;
    float t;
    glm::vec3 direction;
    float tmax;
  };
  struct Answer
  {
    float found; // mode 1: interval count
    float enter; // mode 1: first enter
    float exit;  // mode 1: last exit
    float nodes;
  };

  /// Runs every query; `gridMax`, `margin` are the widening uniforms;
  /// `layout` is BVH_NODE_LAYOUT (0, 1 or 3; the stack walk has no layout 2).
  std::vector<Answer> run(const std::vector<Query>& queries, int mode, glm::vec3 gridMax,
    float margin, int layout = 0);

  struct LeavesAnswer
  {
    int found = 0;  // g_bvhLeafCount after bvhFirstLeaves
    int merged = 0; // bvhMergeLeaves' result
    float nodes = 0.0f;
    int k = 0; // the program's BVH_K
    std::vector<Interval> leaves, intervals;
  };

  /// bvhFirstLeaves + bvhMergeLeaves(gap) per query, with BVH_K = `k`
  /// (16: the file's default, or 4) and BVH_NODE_LAYOUT = `layout` (0; 1
  /// and 3 with K 16; 2).
  std::vector<LeavesAnswer> runLeaves(const std::vector<Query>& queries, int k,
    glm::vec3 gridMax, float margin, float gap, int layout = 0);

  struct Jump
  {
    glm::vec3 p;
    glm::vec3 d;
    std::uint32_t n; // at most 2^24
  };

  struct JumpAnswer
  {
    glm::vec3 runs;      // bvhAdvanceExact(p, d, n)
    glm::vec3 additions; // n additions p += d in the same shader (n <= 4096; else NaN)
  };

  /// Per jump: bvhAdvanceExact (BVH_JUMP_MODE 3, GLSL 1.50 with
  /// GL_ARB_shader_bit_encoding, as the renderer builds it) and the plain
  /// additions, both on this GL.
  std::vector<JumpAnswer> runJumps(const std::vector<Jump>& jumps);

private:
  /// One draw per batch of queries: query i of a batch is texel (i % w, i / w)
  /// of the ray textures and writes `slots` texels (rows) of the RGBA32F
  /// target; returns them per query, slot by slot.
  std::vector<glm::vec4> draw(const std::vector<Query>& queries, int program, int slots,
    int mode, glm::vec3 gridMax, float margin, float gap);

  static constexpr int kPrograms = 10;
  static constexpr int kJumpProgram = 7;
  static constexpr int kWideProgram = 8; // layout 3, the leaves; 9: the stack walk
  OSMesaContext Ctx = nullptr;
  std::vector<unsigned char> Buffer;
  GLuint Programs[kPrograms] = {};
  GLuint Vao = 0;
  // nodes, ray a, ray b, result, one-texel nodes, layout 3's nodes
  GLuint Tex[6] = { 0, 0, 0, 0, 0, 0 };
  std::vector<GpuBvhNode> Nodes; // setBvh's, for layout 3's per-draw widening
  GLuint Fbo = 0;
  int TexWidth = 1;

  /// Layout 3's texels (Tex[5]) for this draw's widening.
  void uploadWide(glm::vec3 gridMax, float margin);
  static void nearest();
  static void upload(GLuint tex, int w, int h, const void* data, GLenum fmt);
  static void bindSampler(GLuint prog, const char* name, int unit, GLuint tex);
};

} // namespace bvhv::glsl
