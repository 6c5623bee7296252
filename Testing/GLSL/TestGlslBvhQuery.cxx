// SPDX-License-Identifier: BSD-3-Clause
// The GLSL BVH query (Rendering/glsl/vtkBVHVolumeQueryFS.glsl), run headless
// in an OSMesa core context (Mesa llvmpipe) with no VTK, returns the CPU
// reference traversal's intervals (Module/RayTraversal.cxx nextInterval) on
// thousands of rays over several BVHs: random masks at several region and
// grid sizes, both clusterings, a blob volume through the whole pipeline, a
// single-leaf BVH; axis-parallel rays from lattice points (on faces, edges,
// corners), rays grazing faces and edges, rays starting inside boxes,
// negative directions, t > 0 starts, short tmax.
//
// One fragment per query: the ray comes from two RGBA32F textures
// (origin, t) and (direction, tmax); the fragment writes
// (found, enter, exit, nodes visited) into an RGBA32F colour attachment.
// The fragment shader is "#version 330 core" + the .glsl file + main().
//
// The checks:
// - NextIntervalEqualsCpu: bvhNextInterval at t = tmin, at every exit of the
//   CPU's interval chain, and at random t, equals nextInterval (same hit or
//   miss, enter/exit within 1e-4 * max(1, |t|), same node count);
// - IntervalChainEqualsCpu: the shader itself iterates the chain as the ray
//   caster does (t = exit after each interval): same count, first enter,
//   last exit, total nodes visited;
// - WidenedBoundsEqualBruteForce: with in_bvhGridMax = dims - 1 and
//   in_bvhMargin = 0.01, the first-entered widened leaf of a brute-force
//   search over widened float bounds.
// - FirstLeavesEqualsCpu: bvhFirstLeaves then bvhMergeLeaves(gap), with the
//   file's BVH_K (16) and with "#define BVH_K 4" before it, gaps 0 and > 0,
//   at t = tmin and at every re-collect point (the last merged exit of a
//   full list), equal firstLeaves + mergeIntervals: same leaf count, full
//   flag, leaves in the same order (ties in array order), merged intervals,
//   node count. A separate program writes BVH_K + 1 texels per ray.
// - FirstLeavesWidenedEqualBruteForce: the same with the renderer's
//   widening (margins 0.01 and 1/64), against the first K widened leaves of
//   a brute-force loop stable-sorted by enter.
// - EmptyDummyBvhHasNoLeaves: the renderer's one-node array for "nothing
//   active" (lo = 0x7FFFFFFF > hi = 0 on every axis, skip 1) yields no leaf
//   and no interval for any ray, with and without widening, even where
//   dims = 1 puts the hi face on the grid's boundary.
//
// BVHV_GLSL_QUERY_FS=/path/to/file.glsl in the environment runs another copy
// of the shader (used to check that broken shaders fail this test).
#define GL_GLEXT_PROTOTYPES 1 // declarations only: decltype below, nothing links
#include <GL/osmesa.h>
#include <GL/glext.h>

#include "Bvh.h"
#include "Clustering.h"
#include "EmptySpaceSkipper.h"
#include "LinearBvh.h"
#include "RayTraversal.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace bvhv;

namespace
{

// ---------------------------------------------------------------- GL loader
// Every entry point through OSMesaGetProcAddress (libOSMesa carries its own
// dispatch; nothing links libGL).
#define BVHV_GL_FUNCTIONS(X)                                                                       \
  X(GetString)                                                                                     \
  X(GetError)                                                                                      \
  X(GetIntegerv)                                                                                   \
  X(Viewport)                                                                                      \
  X(Disable)                                                                                       \
  X(PixelStorei)                                                                                   \
  X(ReadPixels)                                                                                    \
  X(Finish)                                                                                        \
  X(DrawArrays)                                                                                    \
  X(GenTextures)                                                                                   \
  X(DeleteTextures)                                                                                \
  X(BindTexture)                                                                                   \
  X(TexImage2D)                                                                                    \
  X(TexParameteri)                                                                                 \
  X(ActiveTexture)                                                                                 \
  X(GenFramebuffers)                                                                               \
  X(DeleteFramebuffers)                                                                            \
  X(BindFramebuffer)                                                                               \
  X(FramebufferTexture2D)                                                                          \
  X(CheckFramebufferStatus)                                                                        \
  X(DrawBuffers)                                                                                   \
  X(ReadBuffer)                                                                                    \
  X(GenVertexArrays)                                                                               \
  X(DeleteVertexArrays)                                                                            \
  X(BindVertexArray)                                                                               \
  X(CreateShader)                                                                                  \
  X(ShaderSource)                                                                                  \
  X(CompileShader)                                                                                 \
  X(GetShaderiv)                                                                                   \
  X(GetShaderInfoLog)                                                                              \
  X(DeleteShader)                                                                                  \
  X(CreateProgram)                                                                                 \
  X(AttachShader)                                                                                  \
  X(LinkProgram)                                                                                   \
  X(GetProgramiv)                                                                                  \
  X(GetProgramInfoLog)                                                                             \
  X(DeleteProgram)                                                                                 \
  X(UseProgram)                                                                                    \
  X(GetUniformLocation)                                                                            \
  X(Uniform1i)                                                                                     \
  X(Uniform1f)                                                                                     \
  X(Uniform3f)

struct GlApi
{
#define BVHV_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
  BVHV_GL_FUNCTIONS(BVHV_GL_MEMBER)
#undef BVHV_GL_MEMBER

  /// Empty on success, else the names that did not resolve.
  std::string load()
  {
    std::string missing;
#define BVHV_GL_LOAD(name)                                                                         \
  name = reinterpret_cast<decltype(name)>(OSMesaGetProcAddress("gl" #name));                       \
  if (!name)                                                                                       \
    missing += " gl" #name;
    BVHV_GL_FUNCTIONS(BVHV_GL_LOAD)
#undef BVHV_GL_LOAD
    return missing;
  }
};

GlApi gl;

std::string readFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw std::runtime_error("cannot read " + path);
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string queryShaderPath()
{
  if (const char* p = std::getenv("BVHV_GLSL_QUERY_FS"))
  {
    return p;
  }
  return std::string(BVHV_GLSL_DIR) + "/vtkBVHVolumeQueryFS.glsl";
}

const char* kVertexShader = R"(#version 330 core
// One triangle covering the viewport.
void main()
{
  vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

// mode 0: one bvhNextInterval query per fragment;
// mode 1: the ray caster's loop over the whole chain from t.
const char* kFragmentMain = R"(
uniform sampler2D in_rayOriginT; // origin.xyz, t
uniform sampler2D in_rayDirTmax; // direction.xyz, tmax
uniform int in_mode;
out vec4 fragOut;
void main()
{
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 a = texelFetch(in_rayOriginT, p, 0);
  vec4 b = texelFetch(in_rayDirTmax, p, 0);
  vec2 iv;
  if (in_mode == 0)
  {
    bool found = bvhNextInterval(a.xyz, b.xyz, a.w, b.w, iv);
    fragOut = vec4(found ? 1.0 : 0.0, iv.x, iv.y, float(g_bvhNodesVisited));
    return;
  }
  float t = a.w;
  float first = 0.0;
  float last = 0.0;
  int n = 0;
  while (t < b.w && n < 100000 && bvhNextInterval(a.xyz, b.xyz, t, b.w, iv))
  {
    if (n == 0)
    {
      first = iv.x;
    }
    last = iv.y;
    ++n;
    t = iv.y;
  }
  fragOut = vec4(float(n), first, last, float(g_bvhNodesVisited));
}
)";

// bvhFirstLeaves, then bvhMergeLeaves(in_mergeGap), BVH_K + 1 texels per
// ray: ray (x, y) of the ray textures writes rows y * (BVH_K + 1) + s,
//   s = 0: (leaves found, merged count, nodes visited, BVH_K),
//   s = 1 + j: (leaf j's enter, exit, merged interval j's enter, exit),
// zero past the counts. Its own program: in the same shader as the modes
// above it makes llvmpipe run those several times slower.
const char* kLeavesMain = R"(
uniform sampler2D in_rayOriginT; // origin.xyz, t
uniform sampler2D in_rayDirTmax; // direction.xyz, tmax
uniform float in_mergeGap;
out vec4 fragOut;
void main()
{
  ivec2 p = ivec2(gl_FragCoord.xy);
  int slots = BVH_K + 1;
  ivec2 q = ivec2(p.x, p.y / slots);
  int slot = p.y - q.y * slots;
  vec4 a = texelFetch(in_rayOriginT, q, 0);
  vec4 b = texelFetch(in_rayDirTmax, q, 0);
  bvhFirstLeaves(a.xyz, b.xyz, a.w, b.w);
  int found = g_bvhLeafCount;
  int nodes = g_bvhNodesVisited;
  vec2 leaf = slot > 0 && slot - 1 < found ? g_bvhLeaves[slot - 1] : vec2(0.0);
  int merged = bvhMergeLeaves(in_mergeGap);
  vec2 iv = slot > 0 && slot - 1 < merged ? g_bvhLeaves[slot - 1] : vec2(0.0);
  fragOut = slot == 0 ? vec4(float(found), float(merged), float(nodes), float(BVH_K))
                      : vec4(leaf, iv);
}
)";

GLuint compile(GLenum type, const std::string& src, std::string& log)
{
  const GLuint s = gl.CreateShader(type);
  const char* p = src.c_str();
  gl.ShaderSource(s, 1, &p, nullptr);
  gl.CompileShader(s);
  GLint ok = 0, len = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  gl.GetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
  if (len > 1)
  {
    std::string l(static_cast<std::size_t>(len), '\0');
    GLsizei written = 0;
    gl.GetShaderInfoLog(s, len, &written, &l[0]);
    log += l.substr(0, static_cast<std::size_t>(written));
  }
  if (!ok)
  {
    gl.DeleteShader(s);
    return 0;
  }
  return s;
}

/// The headless context, the program, and the per-batch textures.
class GlslRunner
{
public:
  std::string error; // empty when usable
  std::string renderer;
  int maxTexture = 0;

  GlslRunner()
  {
    const int attribs[] = { OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS,
      0, OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
      OSMESA_CONTEXT_MINOR_VERSION, 3, 0 };
    this->Ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!this->Ctx)
    {
      this->error = "OSMesaCreateContextAttribs(core 3.3) failed";
      return;
    }
    this->Buffer.assign(16 * 16 * 4, 0);
    if (!OSMesaMakeCurrent(this->Ctx, this->Buffer.data(), GL_UNSIGNED_BYTE, 16, 16))
    {
      this->error = "OSMesaMakeCurrent failed";
      return;
    }
    const std::string missing = gl.load();
    if (!missing.empty())
    {
      this->error = "OSMesaGetProcAddress found no" + missing;
      return;
    }
    this->renderer = std::string(reinterpret_cast<const char*>(gl.GetString(GL_RENDERER))) +
      " / " + reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
    gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &this->maxTexture);

    std::string src;
    try
    {
      src = readFile(queryShaderPath());
    }
    catch (const std::exception& e)
    {
      this->error = e.what();
      return;
    }
    // Program 0: modes 0 and 1; program 1: the leaves, the file as the
    // renderer includes it (BVH_K = 16 by default); program 2: the same
    // with "#define BVH_K 4" before it.
    const char* prefixes[kPrograms] = { "", "", "#define BVH_K 4\n" };
    const char* mains[kPrograms] = { kFragmentMain, kLeavesMain, kLeavesMain };
    for (int k = 0; k < kPrograms; ++k)
    {
      std::string log;
      const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader, log);
      const GLuint fs = compile(GL_FRAGMENT_SHADER,
        std::string("#version 330 core\n") + prefixes[k] + src + mains[k], log);
      if (!vs || !fs)
      {
        this->error = "shader compile failed (" + queryShaderPath() + ", prefix '" +
          prefixes[k] + "'):\n" + log;
        return;
      }
      GLuint& program = this->Programs[k];
      program = gl.CreateProgram();
      gl.AttachShader(program, vs);
      gl.AttachShader(program, fs);
      gl.LinkProgram(program);
      gl.DeleteShader(vs);
      gl.DeleteShader(fs);
      GLint ok = 0, len = 0;
      gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
      gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
      if (!ok)
      {
        std::string l(static_cast<std::size_t>(std::max(len, 1)), '\0');
        GLsizei written = 0;
        gl.GetProgramInfoLog(program, len, &written, &l[0]);
        this->error = "program link failed:\n" + l.substr(0, static_cast<std::size_t>(written));
        return;
      }
    }
    gl.GenVertexArrays(1, &this->Vao);
    gl.GenTextures(4, this->Tex);
    gl.GenFramebuffers(1, &this->Fbo);
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_DITHER);
    if (const GLenum e = gl.GetError())
    {
      this->error = "GL error " + std::to_string(e) + " during setup";
    }
  }

  ~GlslRunner()
  {
    if (this->Ctx && this->Vao) // set up completely
    {
      gl.DeleteFramebuffers(1, &this->Fbo);
      gl.DeleteTextures(4, this->Tex);
      gl.DeleteVertexArrays(1, &this->Vao);
      for (GLuint program : this->Programs)
        gl.DeleteProgram(program);
    }
    if (this->Ctx)
    {
      OSMesaDestroyContext(this->Ctx);
    }
  }

  /// Uploads the node array, `width` texels per row (two texels per node).
  void setBvh(const LinearBvh& bvh, int width)
  {
    const std::size_t texels = bvh.nodes.size() * 2;
    const int height = static_cast<int>((texels + width - 1) / width);
    if (width > this->maxTexture || height > this->maxTexture)
    {
      throw std::runtime_error("node texture too large");
    }
    std::vector<std::uint32_t> data(static_cast<std::size_t>(width) * height * 4, 0u);
    std::copy_n(reinterpret_cast<const std::uint32_t*>(bvh.nodes.data()), texels * 4, data.data());
    gl.BindTexture(GL_TEXTURE_2D, this->Tex[0]);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32UI, width, height, 0, GL_RGBA_INTEGER,
      GL_UNSIGNED_INT, data.data());
    nearest();
    this->TexWidth = width;
  }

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

  /// Runs every query; `gridMax`, `margin` are the widening uniforms.
  std::vector<Answer> run(
    const std::vector<Query>& queries, int mode, glm::vec3 gridMax, float margin)
  {
    const std::vector<glm::vec4> px = this->draw(queries, 0, 1, mode, gridMax, margin, 0.0f);
    std::vector<Answer> out(queries.size());
    for (std::size_t i = 0; i < queries.size(); ++i)
      out[i] = { px[i].x, px[i].y, px[i].z, px[i].w };
    return out;
  }

  struct LeavesAnswer
  {
    int found = 0;  // g_bvhLeafCount after bvhFirstLeaves
    int merged = 0; // bvhMergeLeaves' result
    float nodes = 0.0f;
    int k = 0; // the program's BVH_K
    std::vector<Interval> leaves, intervals;
  };

  /// bvhFirstLeaves + bvhMergeLeaves(gap) per query, with BVH_K = `k`
  /// (16: the file's default, or 4).
  std::vector<LeavesAnswer> runLeaves(const std::vector<Query>& queries, int k,
    glm::vec3 gridMax, float margin, float gap)
  {
    if (k != 16 && k != 4)
      throw std::runtime_error("runLeaves: k must be 16 or 4");
    const int slots = k + 1;
    const std::vector<glm::vec4> px =
      this->draw(queries, k == 16 ? 1 : 2, slots, 2, gridMax, margin, gap);
    std::vector<LeavesAnswer> out(queries.size());
    for (std::size_t i = 0; i < queries.size(); ++i)
    {
      const glm::vec4* col = &px[i * static_cast<std::size_t>(slots)];
      LeavesAnswer& a = out[i];
      a.found = static_cast<int>(col[0].x);
      a.merged = static_cast<int>(col[0].y);
      a.nodes = col[0].z;
      a.k = static_cast<int>(col[0].w);
      for (int j = 0; j < std::min(a.found, k); ++j)
        a.leaves.push_back({ col[1 + j].x, col[1 + j].y });
      for (int j = 0; j < std::min(a.merged, k); ++j)
        a.intervals.push_back({ col[1 + j].z, col[1 + j].w });
    }
    return out;
  }

private:
  /// One draw per batch of queries: query i of a batch is texel (i % w, i / w)
  /// of the ray textures and writes `slots` texels (rows) of the RGBA32F
  /// target; returns them per query, slot by slot.
  std::vector<glm::vec4> draw(const std::vector<Query>& queries, int program, int slots,
    int mode, glm::vec3 gridMax, float margin, float gap)
  {
    std::vector<glm::vec4> out(queries.size() * static_cast<std::size_t>(slots));
    const int w = 512;
    const int maxRows = std::max(1, std::min(256, this->maxTexture / slots));
    const GLuint prog = this->Programs[program];
    for (std::size_t begin = 0; begin < queries.size(); begin += std::size_t(w) * maxRows)
    {
      const std::size_t n = std::min(queries.size() - begin, std::size_t(w) * maxRows);
      const int h = static_cast<int>((n + w - 1) / w);
      std::vector<glm::vec4> a(std::size_t(w) * h, glm::vec4(0.0f));
      // padding: a ray that misses everything (t > tmax)
      std::vector<glm::vec4> b(std::size_t(w) * h, glm::vec4(0.0f, 0.0f, 1.0f, -1.0f));
      for (std::size_t i = 0; i < n; ++i)
      {
        const Query& q = queries[begin + i];
        a[i] = glm::vec4(q.origin, q.t);
        b[i] = glm::vec4(q.direction, q.tmax);
      }
      const int outH = h * slots;
      upload(this->Tex[1], w, h, a.data(), GL_RGBA32F);
      upload(this->Tex[2], w, h, b.data(), GL_RGBA32F);
      upload(this->Tex[3], w, outH, nullptr, GL_RGBA32F);
      gl.BindFramebuffer(GL_FRAMEBUFFER, this->Fbo);
      gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, this->Tex[3], 0);
      const GLenum buf = GL_COLOR_ATTACHMENT0;
      gl.DrawBuffers(1, &buf);
      if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      {
        throw std::runtime_error("RGBA32F framebuffer incomplete");
      }
      gl.Viewport(0, 0, w, outH);
      gl.UseProgram(prog);
      bindSampler(prog, "in_bvhNodes", 0, this->Tex[0]);
      bindSampler(prog, "in_rayOriginT", 1, this->Tex[1]);
      bindSampler(prog, "in_rayDirTmax", 2, this->Tex[2]);
      gl.Uniform1i(gl.GetUniformLocation(prog, "in_bvhTexWidth"), this->TexWidth);
      gl.Uniform3f(gl.GetUniformLocation(prog, "in_bvhGridMax"), gridMax.x, gridMax.y, gridMax.z);
      gl.Uniform1f(gl.GetUniformLocation(prog, "in_bvhMargin"), margin);
      if (program == 0)
        gl.Uniform1i(gl.GetUniformLocation(prog, "in_mode"), mode);
      else
        gl.Uniform1f(gl.GetUniformLocation(prog, "in_mergeGap"), gap);
      gl.BindVertexArray(this->Vao);
      gl.DrawArrays(GL_TRIANGLES, 0, 3);
      gl.Finish();
      std::vector<glm::vec4> px(std::size_t(w) * outH);
      gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
      gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
      gl.ReadPixels(0, 0, w, outH, GL_RGBA, GL_FLOAT, px.data());
      gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
      if (const GLenum e = gl.GetError())
      {
        throw std::runtime_error("GL error " + std::to_string(e));
      }
      for (std::size_t i = 0; i < n; ++i)
      {
        const std::size_t x = i % std::size_t(w), y = i / std::size_t(w);
        for (int sl = 0; sl < slots; ++sl)
          out[(begin + i) * static_cast<std::size_t>(slots) + static_cast<std::size_t>(sl)] =
            px[(y * static_cast<std::size_t>(slots) + static_cast<std::size_t>(sl)) * w + x];
      }
    }
    return out;
  }

  static constexpr int kPrograms = 3;
  OSMesaContext Ctx = nullptr;
  std::vector<unsigned char> Buffer;
  GLuint Programs[kPrograms] = { 0, 0, 0 };
  GLuint Vao = 0;
  GLuint Tex[4] = { 0, 0, 0, 0 }; // nodes, ray a, ray b, result
  GLuint Fbo = 0;
  int TexWidth = 1;

  static void nearest()
  {
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  static void upload(GLuint tex, int w, int h, const void* data, GLenum fmt)
  {
    gl.BindTexture(GL_TEXTURE_2D, tex);
    gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(fmt), w, h, 0, GL_RGBA, GL_FLOAT, data);
    nearest();
  }
  static void bindSampler(GLuint prog, const char* name, int unit, GLuint tex)
  {
    gl.ActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    gl.BindTexture(GL_TEXTURE_2D, tex);
    gl.Uniform1i(gl.GetUniformLocation(prog, name), unit);
  }
};

// ---------------------------------------------------------------- BVH cases
struct BvhCase
{
  std::string name;
  glm::ivec3 dims;
  std::vector<VoxelBox> boxes;
  LinearBvh bvh;
  int texWidth = 1024;
};

/// Disjoint region boxes of a random mask, through the real clustering
/// (as Testing/Core/TestBvh.cxx builds them).
BvhCase randomMaskCase(const std::string& name, std::mt19937& rng, glm::ivec3 regions,
  glm::ivec3 size, glm::ivec3 dims, double density, const ClusteringConfig& clustering,
  int texWidth)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ActivityMask m(regions);
  for (std::size_t i = 0; i < m.size(); ++i)
    m.set(i, u(rng) < density);
  BvhCase c;
  c.name = name;
  c.dims = dims;
  for (const RegionBox& b : clusterRegions(m, clustering))
    c.boxes.push_back(voxelBounds(b, size, dims));
  c.bvh = linearize(buildBvh(c.boxes));
  c.texWidth = texWidth;
  return c;
}

/// A blob volume through the whole pipeline (region grid, activity under a
/// random transfer function with zero gaps, clustering, BVH).
BvhCase blobCase(const std::string& name, std::mt19937& rng, glm::ivec3 dims,
  glm::ivec3 regionSize, const ClusteringConfig& clustering, int texWidth)
{
  const std::vector<float> v = test::blobVolume(dims, rng, 8);
  RegionGridConfig cfg;
  cfg.regionSize = regionSize;
  EmptySpaceSkipper ess;
  ess.setRegionGrid(RegionGrid::build(test::floatView(v, dims), cfg));
  BvhCase c;
  c.name = name;
  c.dims = dims;
  for (int attempt = 0; attempt < 20; ++attempt)
  {
    ActivityParams p;
    p.transfers.push_back(
      { 0, samplePiecewiseLinear(test::randomTransfer(0.0, 260.0, rng), 0.0, 260.0, 1024) });
    ess.update(p, clustering);
    // want a mix: neither (almost) nothing nor everything active
    const std::size_t n = ess.regionGrid().regionCount();
    if (ess.activeRegions() > n / 10 && ess.activeRegions() < n * 8 / 10)
      break;
  }
  c.boxes = ess.voxelBoxes();
  c.bvh = ess.bvh();
  c.texWidth = texWidth;
  return c;
}

std::vector<BvhCase> makeCases()
{
  std::mt19937 rng(4242);
  ClusteringConfig greedy;
  ClusteringConfig greedyLoose;
  greedyLoose.maxEmptyFraction = 0.3;
  ClusteringConfig sat;
  sat.method = ClusteringMethod::SatCubes;
  std::vector<BvhCase> cases;
  cases.push_back(randomMaskCase("mask 10x12x9 of 3x5x7", rng, { 10, 12, 9 }, { 3, 5, 7 },
    glm::ivec3(10, 12, 9) * glm::ivec3(3, 5, 7), 0.3, greedy, 1024));
  cases.push_back(randomMaskCase("mask 16^3 of 8^3 ragged, SAT cubes", rng, { 16, 16, 16 },
    glm::ivec3(8), glm::ivec3(16 * 8 - 2), 0.5, sat, 37)); // odd width: nodes straddle rows
  cases.push_back(randomMaskCase("mask 30x7x20 of 4x16x2, 30% empty", rng, { 30, 7, 20 },
    { 4, 16, 2 }, glm::ivec3(30 * 4, 7 * 16, 20 * 2 - 1), 0.15, greedyLoose, 2));
  cases.push_back(randomMaskCase("mask 24x24x24 of 1^3", rng, { 24, 24, 24 }, glm::ivec3(1),
    glm::ivec3(25), 0.2, greedy, 4096));
  {
    BvhCase one;
    one.name = "single box";
    one.dims = glm::ivec3(40, 30, 20);
    one.boxes = { VoxelBox{ glm::ivec3(8, 0, 5), glm::ivec3(24, 29, 12) } };
    one.bvh = linearize(buildBvh(one.boxes));
    cases.push_back(one);
  }
  cases.push_back(blobCase("blobs 64x48x40, regions 8", rng, { 64, 48, 40 }, glm::ivec3(8), greedy, 1024));
  cases.push_back(blobCase("blobs 97x80x71, regions 16x8x4, SAT", rng, { 97, 80, 71 },
    { 16, 8, 4 }, sat, 1000));
  return cases;
}

// ---------------------------------------------------------------- rays
struct RayCase
{
  Ray ray;
  float tmin;
  float tmax;
};

RayCase makeRay(int r, std::mt19937& rng, const BvhCase& c)
{
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 ext = glm::vec3(c.dims - 1);
  const float diag = glm::length(ext);
  auto rnd3 = [&]() { return glm::vec3(u(rng), u(rng), u(rng)); };
  auto randomDir = [&]() {
    glm::vec3 d = rnd3() * 2.0f - 1.0f;
    return glm::length(d) > 1e-3f ? glm::normalize(d) : glm::vec3(0.0f, 0.0f, -1.0f);
  };
  auto sign = [&]() { return u(rng) < 0.5f ? -1.0f : 1.0f; };
  auto lattice = [&](float pad) {
    return glm::floor(rnd3() * (ext + 2.0f * pad + 1.0f) - pad);
  };
  auto pickBox = [&]() -> const VoxelBox& {
    return c.boxes[std::uniform_int_distribution<std::size_t>(0, c.boxes.size() - 1)(rng)];
  };
  auto boxCoord = [&](const VoxelBox& b, int a) {
    // on the box's lo or hi plane, or strictly inside, or an integer inside
    const float k = u(rng);
    if (k < 0.3f)
      return float(b.lo[a]);
    if (k < 0.6f)
      return float(b.hi[a]);
    if (k < 0.8f)
      return std::floor(glm::mix(float(b.lo[a]), float(b.hi[a]) + 1.0f, u(rng)));
    return glm::mix(float(b.lo[a]), float(b.hi[a]), u(rng));
  };
  RayCase rc{ Ray{}, 0.0f, 1e4f };
  Ray& ray = rc.ray;
  const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
  switch (r % 10)
  {
    case 0: // general ray from anywhere around the volume
      ray.origin = rnd3() * ext * 3.0f - ext;
      ray.direction = randomDir();
      break;
    case 1: // axis-parallel from a lattice point (on faces, edges, corners)
      ray.origin = lattice(3.0f);
      ray.direction = glm::vec3(0.0f);
      ray.direction[axis] = sign() * (u(rng) < 0.5f ? 1.0f : 2.5f);
      break;
    case 2: // diagonal through lattice corners
      ray.origin = lattice(2.0f);
      ray.direction = glm::normalize(glm::vec3(sign(), sign(), sign()));
      break;
    case 3: // one zero component, origin on a lattice plane
      ray.origin = lattice(2.0f);
      ray.direction = randomDir();
      ray.direction[axis] = 0.0f;
      break;
    case 4: // starting inside a box (or on its boundary)
    {
      const VoxelBox& b = pickBox();
      ray.origin = glm::mix(glm::vec3(b.lo), glm::vec3(b.hi), rnd3());
      ray.direction = randomDir();
      break;
    }
    case 5: // grazing: in a box's face plane, moving within that plane
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = boxCoord(b, a);
      ray.origin[axis] = u(rng) < 0.5f ? float(b.lo[axis]) : float(b.hi[axis]);
      ray.direction = randomDir();
      ray.direction[axis] = 0.0f;
      ray.origin -= 10.0f * ray.direction; // start a little outside
      break;
    }
    case 6: // along a box edge (two coordinates on the box's planes)
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = u(rng) < 0.5f ? float(b.lo[a]) : float(b.hi[a]);
      ray.origin[axis] = sign() < 0.0f ? float(b.lo[axis]) - 4.0f : float(b.hi[axis]) + 4.0f;
      ray.direction = glm::vec3(0.0f);
      ray.direction[axis] = ray.origin[axis] < float(b.lo[axis]) ? 1.0f : -1.0f;
      if (u(rng) < 0.3f)
        ray.direction = -ray.direction; // moving away
      break;
    }
    case 7: // origin exactly on a box face, moving across it
    {
      const VoxelBox& b = pickBox();
      for (int a = 0; a < 3; ++a)
        ray.origin[a] = boxCoord(b, a);
      ray.origin[axis] = u(rng) < 0.5f ? float(b.lo[axis]) : float(b.hi[axis]);
      ray.direction = u(rng) < 0.5f ? glm::vec3(0.0f) : randomDir();
      ray.direction[axis] = sign();
      break;
    }
    case 8: // on the grid's outer faces, axis-parallel or within the face
      ray.origin = lattice(0.0f);
      ray.origin[axis] = u(rng) < 0.5f ? 0.0f : ext[axis];
      ray.direction = randomDir();
      if (u(rng) < 0.5f)
        ray.direction[axis] = 0.0f;
      else
        ray.direction[(axis + 1) % 3] = 0.0f;
      break;
    default: // inside the volume, negative-heavy direction
      ray.origin = rnd3() * ext;
      ray.direction = -glm::abs(randomDir());
      ray.direction[axis] = -ray.direction[axis];
      break;
  }
  if (ray.direction == glm::vec3(0.0f))
    ray.direction = glm::vec3(0.0f, 0.0f, 1.0f);
  switch ((r / 10) % 6)
  {
    case 0: rc.tmin = 0.0f; break;
    case 1: rc.tmin = -1e4f; break;
    case 2: rc.tmin = u(rng) * diag; break; // t > 0 start
    case 3: rc.tmin = std::floor(u(rng) * diag); break; // integer t: often on a face
    case 4: rc.tmin = 0.0f; rc.tmax = u(rng) * diag; break; // short tmax
    default: rc.tmin = 0.5f * u(rng); rc.tmax = 2.0f * diag; break;
  }
  return rc;
}

float tolerance(float v)
{
  return 1e-4f * std::max(1.0f, std::fabs(v));
}

std::string describe(const RayCase& rc, float t)
{
  char s[256];
  std::snprintf(s, sizeof(s), "o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g) t=%.9g tmax=%.9g",
    rc.ray.origin.x, rc.ray.origin.y, rc.ray.origin.z, rc.ray.direction.x, rc.ray.direction.y,
    rc.ray.direction.z, t, rc.tmax);
  return s;
}

struct Stats
{
  long rays = 0;
  long queries = 0;
  long hits = 0;
  long mismatches = 0;
  long nodeCountDiffs = 0;
  long ties = 0; // exit differs but equals the exit of another leaf entered at the same t
  double maxEnter = 0.0;
  double maxExit = 0.0;
  unsigned long long gpuNodes = 0;
  double gpuSeconds = 0.0;

  void print(const char* what) const
  {
    std::printf("[%s] rays tested %ld, queries %ld (%ld hits), mismatches %ld, "
                "max |enter diff| %.3g, max |exit diff| %.3g, node-count diffs %ld, "
                "tie-broken exits %ld, %.1f nodes/query, GPU %.2f s\n",
      what, this->rays, this->queries, this->hits, this->mismatches, this->maxEnter,
      this->maxExit, this->nodeCountDiffs, this->ties,
      double(this->gpuNodes) / double(std::max(1L, this->queries)), this->gpuSeconds);
  }
};

/// The shader's BVH_OUTSIDE: where boundary faces of widened nodes move.
constexpr float kBvhOutside = 1.0e6f;

/// Leaves (widened or not) for the brute-force cross-checks.
struct Leaf
{
  glm::vec3 lo, hi;
};

std::vector<Leaf> leaves(const LinearBvh& bvh, glm::vec3 gridMax, float margin)
{
  std::vector<Leaf> out;
  for (const GpuBvhNode& n : bvh.nodes)
  {
    if (n.link != kLeafLink)
      continue;
    Leaf l;
    for (int a = 0; a < 3; ++a)
    {
      // the shader's widening, in float: faces on the grid's boundary move
      // out to +-BVH_OUTSIDE, the others by the margin (no grid below 1e30:
      // no boundary faces)
      l.lo[a] = n.lo[a] == 0u && gridMax[a] < 1e30f ? -kBvhOutside : float(n.lo[a]) - margin;
      l.hi[a] = float(n.hi[a]) >= gridMax[a] ? kBvhOutside : float(n.hi[a]) + margin;
    }
    out.push_back(l);
  }
  return out;
}

/// Some leaf whose clipped interval is non-empty, entered within tolerance
/// of `enter`, has an exit within tolerance of `exit`.
bool leafExplains(
  const std::vector<Leaf>& ls, const RayCase& rc, float t, float enter, float exit)
{
  for (const Leaf& l : ls)
  {
    Interval iv;
    if (intersectBox(rc.ray, l.lo, l.hi, t, rc.tmax, iv) &&
      std::fabs(iv.enter - enter) <= tolerance(enter) && std::fabs(iv.exit - exit) <= tolerance(exit))
      return true;
  }
  return false;
}

class GlslBvhQuery : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    Runner = std::make_unique<GlslRunner>();
    if (Runner->error.empty())
      std::printf("GL: %s (max texture %d); shader %s\n", Runner->renderer.c_str(),
        Runner->maxTexture, queryShaderPath().c_str());
    Cases = makeCases();
  }
  static void TearDownTestSuite()
  {
    Runner.reset();
    Cases.clear();
  }
  void SetUp() override
  {
    // No silent skip: a missing context or a shader that does not compile fails.
    ASSERT_TRUE(Runner->error.empty()) << Runner->error;
  }

  static std::unique_ptr<GlslRunner> Runner;
  static std::vector<BvhCase> Cases;
  static constexpr int kRaysPerCase = 2000;
};

std::unique_ptr<GlslRunner> GlslBvhQuery::Runner;
std::vector<BvhCase> GlslBvhQuery::Cases;

const glm::vec3 kNoGridMax(1e30f);

} // namespace

TEST_F(GlslBvhQuery, NextIntervalEqualsCpu)
{
  Stats all;
  for (const BvhCase& c : Cases)
  {
    ASSERT_FALSE(c.bvh.empty()) << c.name;
    Runner->setBvh(c.bvh, c.texWidth);
    const std::vector<Leaf> ls = leaves(c.bvh, kNoGridMax, 0.0f);
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<RayCase> rays;
    std::vector<GlslRunner::Query> queries;
    std::vector<std::size_t> rayOf;
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      rays.push_back(rc);
      // t = tmin, then every exit of the CPU's chain, then a few random t.
      std::vector<float> ts{ rc.tmin };
      float t = rc.tmin;
      Interval iv{ 0.0f, 0.0f };
      while (t < rc.tmax && ts.size() < 400 && nextInterval(c.bvh, rc.ray, t, rc.tmax, iv))
      {
        t = iv.exit;
        ts.push_back(t);
      }
      const float hiT = std::min(rc.tmax, std::max(rc.tmin, t) + 5.0f);
      for (int k = 0; k < 3; ++k)
        ts.push_back(glm::mix(rc.tmin < -100.0f ? -100.0f : rc.tmin, hiT, u(rng)));
      for (float tq : ts)
      {
        queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
        rayOf.push_back(rays.size() - 1);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto gpu = Runner->run(queries, 0, kNoGridMax, 0.0f);
    all.gpuSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Stats s;
    for (std::size_t q = 0; q < queries.size(); ++q)
    {
      const RayCase& rc = rays[rayOf[q]];
      const float t = queries[q].t;
      Interval ref{ 0.0f, 0.0f };
      TraversalCounters counters;
      const bool found = nextInterval(c.bvh, rc.ray, t, rc.tmax, ref, &counters);
      const GlslRunner::Answer& g = gpu[q];
      ++s.queries;
      s.gpuNodes += static_cast<unsigned long long>(g.nodes);
      if (double(g.nodes) != double(counters.nodesVisited))
        ++s.nodeCountDiffs;
      bool bad = (g.found != 0.0f) != found;
      if (!bad && found)
      {
        ++s.hits;
        const double de = std::fabs(double(g.enter) - ref.enter);
        const double dx = std::fabs(double(g.exit) - ref.exit);
        s.maxEnter = std::max(s.maxEnter, de);
        bad = de > tolerance(ref.enter);
        if (!bad && dx > tolerance(ref.exit))
        {
          // Another leaf entered at the same t (the shader broke the tie
          // differently after a rounding difference) is still a right answer.
          if (leafExplains(ls, rc, t, g.enter, g.exit))
            ++s.ties;
          else
            bad = true;
        }
        else
          s.maxExit = std::max(s.maxExit, dx);
      }
      if (bad)
      {
        if (++s.mismatches <= 10)
          ADD_FAILURE() << c.name << ": " << describe(rc, t) << "\n  CPU found=" << found
                        << " [" << ref.enter << ", " << ref.exit << "] nodes "
                        << counters.nodesVisited << "\n  GLSL found=" << g.found << " ["
                        << g.enter << ", " << g.exit << "] nodes " << g.nodes;
      }
    }
    s.rays = static_cast<long>(rays.size());
    std::printf("  %-40s %5zu nodes: %ld queries, %ld hits, %ld mismatches, %ld node-count diffs\n",
      c.name.c_str(), c.bvh.nodes.size(), s.queries, s.hits, s.mismatches, s.nodeCountDiffs);
    all.rays += s.rays;
    all.queries += s.queries;
    all.hits += s.hits;
    all.mismatches += s.mismatches;
    all.nodeCountDiffs += s.nodeCountDiffs;
    all.ties += s.ties;
    all.gpuNodes += s.gpuNodes;
    all.maxEnter = std::max(all.maxEnter, s.maxEnter);
    all.maxExit = std::max(all.maxExit, s.maxExit);
  }
  all.print("nextInterval");
  EXPECT_EQ(all.mismatches, 0);
  // The traversal is the CPU's step for step (same pruning, same push order),
  // and llvmpipe's float division is exact, so every query visits the same
  // nodes: this catches changes that keep the answer but not the traversal.
  EXPECT_EQ(all.nodeCountDiffs, 0);
  EXPECT_EQ(all.ties, 0);
  EXPECT_GT(all.hits, all.queries / 2); // the rays do hit boxes
  EXPECT_GE(all.rays, 5000);
}

TEST_F(GlslBvhQuery, IntervalChainEqualsCpu)
{
  Stats all;
  long intervals = 0;
  for (const BvhCase& c : Cases)
  {
    Runner->setBvh(c.bvh, c.texWidth);
    std::mt19937 rng(7);
    std::vector<RayCase> rays;
    std::vector<GlslRunner::Query> queries;
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      rays.push_back(makeRay(r, rng, c));
      queries.push_back({ rays.back().ray.origin, rays.back().tmin, rays.back().ray.direction,
        rays.back().tmax });
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto gpu = Runner->run(queries, 1, kNoGridMax, 0.0f);
    all.gpuSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t i = 0; i < rays.size(); ++i)
    {
      const RayCase& rc = rays[i];
      // the same loop on the CPU
      float t = rc.tmin, first = 0.0f, last = 0.0f;
      int n = 0;
      Interval iv{ 0.0f, 0.0f };
      TraversalCounters counters;
      while (t < rc.tmax && nextInterval(c.bvh, rc.ray, t, rc.tmax, iv, &counters))
      {
        if (n == 0)
          first = iv.enter;
        last = iv.exit;
        ++n;
        t = iv.exit;
      }
      // activeIntervals merges the same chain; its ends are the chain's ends
      const auto merged = activeIntervals(c.bvh, rc.ray, rc.tmin, rc.tmax);
      ASSERT_EQ(merged.empty(), n == 0);
      if (n)
      {
        ASSERT_EQ(merged.front().enter, first);
        ASSERT_EQ(merged.back().exit, last);
      }
      const GlslRunner::Answer& g = gpu[i];
      ++all.queries;
      ++all.rays;
      intervals += n;
      all.gpuNodes += static_cast<unsigned long long>(g.nodes);
      if (double(g.nodes) != double(counters.nodesVisited))
        ++all.nodeCountDiffs;
      bool bad = g.found != float(n);
      if (!bad && n)
      {
        ++all.hits;
        const double de = std::fabs(double(g.enter) - first);
        const double dx = std::fabs(double(g.exit) - last);
        all.maxEnter = std::max(all.maxEnter, de);
        all.maxExit = std::max(all.maxExit, dx);
        bad = de > tolerance(first) || dx > tolerance(last);
      }
      if (bad && ++all.mismatches <= 10)
        ADD_FAILURE() << c.name << ": " << describe(rc, rc.tmin) << "\n  CPU " << n
                      << " intervals, first enter " << first << ", last exit " << last
                      << "\n  GLSL " << g.found << " intervals, first enter " << g.enter
                      << ", last exit " << g.exit;
    }
  }
  all.print("interval chain");
  std::printf("  %ld intervals in all\n", intervals);
  EXPECT_EQ(all.mismatches, 0);
  EXPECT_EQ(all.nodeCountDiffs, 0);
  EXPECT_GT(intervals, all.rays);
}

TEST_F(GlslBvhQuery, WidenedBoundsEqualBruteForce)
{
  const float margin = 0.01f;
  Stats all;
  for (const BvhCase& c : Cases)
  {
    const glm::vec3 gridMax = glm::vec3(c.dims - 1);
    Runner->setBvh(c.bvh, c.texWidth);
    const std::vector<Leaf> ls = leaves(c.bvh, gridMax, margin);
    auto bruteNext = [&](const RayCase& rc, float t, Interval& best) {
      bool found = false;
      for (const Leaf& l : ls)
      {
        Interval iv{ 0.0f, 0.0f };
        if (intersectBox(rc.ray, l.lo, l.hi, t, rc.tmax, iv) && (!found || iv.enter < best.enter))
        {
          best = iv;
          found = true;
        }
      }
      return found;
    };
    std::mt19937 rng(31);
    std::vector<RayCase> rays;
    std::vector<GlslRunner::Query> queries;
    std::vector<std::size_t> rayOf;
    const int nRays = kRaysPerCase / 2;
    for (int r = 0; r < nRays; ++r)
    {
      RayCase rc = makeRay(r, rng, c);
      if (r % 5 == 0)
      {
        // just outside a grid face, where widening differs most
        const int a = r % 3;
        rc.ray.origin[a] = (r / 5) % 2 ? -1.0f - 0.5f * margin : gridMax[a] + 1.0f + 0.5f * margin;
      }
      rays.push_back(rc);
      std::vector<float> ts{ rc.tmin };
      float t = rc.tmin;
      Interval iv{ 0.0f, 0.0f };
      while (t < rc.tmax && ts.size() < 200 && bruteNext(rc, t, iv))
      {
        t = iv.exit;
        ts.push_back(t);
      }
      for (float tq : ts)
      {
        queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
        rayOf.push_back(rays.size() - 1);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto gpu = Runner->run(queries, 0, gridMax, margin);
    all.gpuSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t q = 0; q < queries.size(); ++q)
    {
      const RayCase& rc = rays[rayOf[q]];
      const float t = queries[q].t;
      Interval ref{ 0.0f, 0.0f };
      const bool found = bruteNext(rc, t, ref);
      const GlslRunner::Answer& g = gpu[q];
      ++all.queries;
      all.gpuNodes += static_cast<unsigned long long>(g.nodes);
      bool bad = (g.found != 0.0f) != found;
      if (!bad && found)
      {
        ++all.hits;
        const double de = std::fabs(double(g.enter) - ref.enter);
        all.maxEnter = std::max(all.maxEnter, de);
        bad = de > tolerance(ref.enter);
        const double dx = std::fabs(double(g.exit) - ref.exit);
        if (!bad && dx > tolerance(ref.exit))
        {
          // ties on enter: any leaf entered then is the traversal's pick
          if (leafExplains(ls, rc, t, g.enter, g.exit))
            ++all.ties;
          else
            bad = true;
        }
        else
          all.maxExit = std::max(all.maxExit, dx);
      }
      if (bad && ++all.mismatches <= 10)
        ADD_FAILURE() << c.name << " (widened): " << describe(rc, t) << "\n  brute force found="
                      << found << " [" << ref.enter << ", " << ref.exit << "]\n  GLSL found="
                      << g.found << " [" << g.enter << ", " << g.exit << "]";
    }
    all.rays += static_cast<long>(rays.size());
  }
  all.print("widened");
  EXPECT_EQ(all.mismatches, 0);
  EXPECT_GT(all.hits, all.queries / 2);
}

namespace
{

struct LeafStats
{
  long rays = 0;
  long queries = 0;
  long full = 0;
  long leaves = 0;
  long intervals = 0;
  long mismatches = 0;
  long nodeCountDiffs = 0;
  long ties = 0; // a leaf's exit differs but equals another leaf's entered at the same t
  double maxDiff = 0.0;
  unsigned long long gpuNodes = 0;
  double gpuSeconds = 0.0;

  void add(const LeafStats& o)
  {
    rays += o.rays;
    queries += o.queries;
    full += o.full;
    leaves += o.leaves;
    intervals += o.intervals;
    mismatches += o.mismatches;
    nodeCountDiffs += o.nodeCountDiffs;
    ties += o.ties;
    maxDiff = std::max(maxDiff, o.maxDiff);
    gpuNodes += o.gpuNodes;
    gpuSeconds += o.gpuSeconds;
  }
  void print(const std::string& what) const
  {
    std::printf("[%s] rays %ld, queries %ld (%ld full), leaves %ld, merged intervals %ld, "
                "mismatches %ld, max |diff| %.3g, node-count diffs %ld, tie-broken exits %ld, "
                "%.1f nodes/query, GPU %.2f s\n",
      what.c_str(), rays, queries, full, leaves, intervals, mismatches, maxDiff, nodeCountDiffs,
      ties, double(gpuNodes) / double(std::max(1L, queries)), gpuSeconds);
  }
};

std::string showIntervals(const std::vector<Interval>& v)
{
  std::ostringstream s;
  s.precision(9);
  for (const Interval& iv : v)
    s << " [" << iv.enter << ", " << iv.exit << "]";
  return s.str();
}

/// Compares one GLSL answer with the expected leaves (sorted, ties in array
/// order), their merge, the full flag and (when `nodes` >= 0) the node count;
/// returns an empty string or what differs. `ls` explains tie-broken exits.
std::string compareLeaves(const GlslRunner::LeavesAnswer& g, int k,
  const std::vector<Interval>& leaves, bool full, const std::vector<Interval>& merged,
  long long nodes, const std::vector<Leaf>& ls, const RayCase& rc, float t, LeafStats& s)
{
  std::ostringstream why;
  if (g.k != k)
    why << " BVH_K " << g.k << " != " << k << ";";
  if (g.found != static_cast<int>(leaves.size()))
    why << " leaf count " << g.found << " != " << leaves.size() << ";";
  if ((g.found == k) != full)
    why << " full flag " << (g.found == k) << " != " << full << ";";
  if (g.merged != static_cast<int>(merged.size()))
    why << " merged count " << g.merged << " != " << merged.size() << ";";
  if (nodes >= 0 && double(g.nodes) != double(nodes))
    ++s.nodeCountDiffs;
  if (!why.str().empty())
    return why.str();
  for (std::size_t j = 0; j < leaves.size(); ++j)
  {
    const double de = std::fabs(double(g.leaves[j].enter) - leaves[j].enter);
    const double dx = std::fabs(double(g.leaves[j].exit) - leaves[j].exit);
    if (de > tolerance(leaves[j].enter))
    {
      why << " leaf " << j << " enter;";
      continue;
    }
    s.maxDiff = std::max(s.maxDiff, de);
    if (dx > tolerance(leaves[j].exit))
    {
      if (leafExplains(ls, rc, t, g.leaves[j].enter, g.leaves[j].exit))
        ++s.ties;
      else
        why << " leaf " << j << " exit;";
    }
    else
      s.maxDiff = std::max(s.maxDiff, dx);
  }
  for (std::size_t j = 0; j < merged.size(); ++j)
  {
    const double de = std::fabs(double(g.intervals[j].enter) - merged[j].enter);
    const double dx = std::fabs(double(g.intervals[j].exit) - merged[j].exit);
    if (de > tolerance(merged[j].enter) || dx > tolerance(merged[j].exit))
      why << " merged interval " << j << ";";
    else
      s.maxDiff = std::max(s.maxDiff, std::max(de, dx));
  }
  return why.str();
}

} // namespace

TEST_F(GlslBvhQuery, FirstLeavesEqualsCpu)
{
  struct Variant
  {
    int k;
    float gap;
  };
  LeafStats total;
  long multiCollect = 0;
  for (const Variant v : { Variant{ 16, 0.0f }, Variant{ 16, 1.5f }, Variant{ 4, 0.0f },
         Variant{ 4, 0.75f } })
  {
    LeafStats all;
    for (const BvhCase& c : Cases)
    {
      Runner->setBvh(c.bvh, c.texWidth);
      const std::vector<Leaf> ls = leaves(c.bvh, kNoGridMax, 0.0f);
      std::mt19937 rng(55 + v.k);
      std::vector<RayCase> rays;
      std::vector<GlslRunner::Query> queries;
      std::vector<std::size_t> rayOf;
      for (int r = 0; r < kRaysPerCase; ++r)
      {
        const RayCase rc = makeRay(r, rng, c);
        rays.push_back(rc);
        // t = tmin, then the renderer's re-collect points: the last merged
        // exit of every full list
        std::vector<float> ts{ rc.tmin };
        float t = rc.tmin;
        std::vector<Interval> got;
        while (ts.size() < 50 && firstLeaves(c.bvh, rc.ray, t, rc.tmax, v.k, got))
        {
          mergeIntervals(got, v.gap);
          t = got.back().exit;
          if (!(t < rc.tmax))
            break;
          ts.push_back(t);
        }
        multiCollect += ts.size() > 1;
        for (float tq : ts)
        {
          queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
          rayOf.push_back(rays.size() - 1);
        }
      }
      const auto t0 = std::chrono::steady_clock::now();
      const auto gpu = Runner->runLeaves(queries, v.k, kNoGridMax, 0.0f, v.gap);
      LeafStats s;
      s.gpuSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (std::size_t q = 0; q < queries.size(); ++q)
      {
        const RayCase& rc = rays[rayOf[q]];
        const float t = queries[q].t;
        std::vector<Interval> cpuLeaves;
        TraversalCounters counters;
        const bool full = firstLeaves(c.bvh, rc.ray, t, rc.tmax, v.k, cpuLeaves, &counters);
        std::vector<Interval> merged = cpuLeaves;
        mergeIntervals(merged, v.gap);
        ++s.queries;
        s.full += full;
        s.leaves += static_cast<long>(cpuLeaves.size());
        s.intervals += static_cast<long>(merged.size());
        s.gpuNodes += static_cast<unsigned long long>(gpu[q].nodes);
        const std::string why = compareLeaves(gpu[q], v.k, cpuLeaves, full, merged,
          static_cast<long long>(counters.nodesVisited), ls, rc, t, s);
        if (!why.empty() && ++s.mismatches <= 10)
          ADD_FAILURE() << c.name << " K=" << v.k << " gap=" << v.gap << ": " << describe(rc, t)
                        << "\n  " << why << "\n  CPU  " << cpuLeaves.size() << " leaves"
                        << (full ? " (full)" : "") << ":" << showIntervals(cpuLeaves)
                        << "\n       merged:" << showIntervals(merged) << "\n       nodes "
                        << counters.nodesVisited << "\n  GLSL " << gpu[q].found
                        << " leaves:" << showIntervals(gpu[q].leaves)
                        << "\n       merged:" << showIntervals(gpu[q].intervals)
                        << "\n       nodes " << gpu[q].nodes;
      }
      s.rays = static_cast<long>(rays.size());
      all.add(s);
    }
    char what[64];
    std::snprintf(what, sizeof(what), "first leaves K=%d gap=%g", v.k, double(v.gap));
    all.print(what);
    EXPECT_EQ(all.mismatches, 0) << what;
    // the walk is the CPU's step for step, as in NextIntervalEqualsCpu
    EXPECT_EQ(all.nodeCountDiffs, 0) << what;
    EXPECT_EQ(all.ties, 0) << what;
    // full lists (re-collects) do occur
    EXPECT_GT(all.full, all.queries / (v.k == 16 ? 100 : 20)) << what;
    EXPECT_GT(all.leaves, all.queries) << what;
    if (v.gap > 0.0f)
    {
      EXPECT_LT(all.intervals, all.leaves) << what;
    }
    total.add(all);
  }
  std::printf("  %ld rays re-collected at least once\n", multiCollect);
  EXPECT_GT(multiCollect, 0);
  EXPECT_GE(total.rays, 4 * 5000);
}

TEST_F(GlslBvhQuery, FirstLeavesWidenedEqualBruteForce)
{
  // The renderer's widening (in_bvhGridMax = dims - 1, in_bvhMargin > 0):
  // the first K widened leaves of a brute-force loop over the leaves in
  // array order, stable-sorted by enter.
  LeafStats total;
  for (const int k : { 16, 4 })
  {
    for (const float margin : { 0.01f, 1.0f / 64.0f })
    {
      LeafStats all;
      for (const BvhCase& c : Cases)
      {
        const glm::vec3 gridMax = glm::vec3(c.dims - 1);
        Runner->setBvh(c.bvh, c.texWidth);
        const std::vector<Leaf> ls = leaves(c.bvh, gridMax, margin);
        auto brute = [&](const RayCase& rc, float t) {
          std::vector<Interval> out;
          for (const Leaf& l : ls)
          {
            Interval iv{ 0.0f, 0.0f };
            if (intersectBox(rc.ray, l.lo, l.hi, t, rc.tmax, iv))
              out.push_back(iv);
          }
          std::stable_sort(out.begin(), out.end(),
            [](const Interval& a, const Interval& b) { return a.enter < b.enter; });
          return out;
        };
        std::mt19937 rng(77 + k);
        std::vector<RayCase> rays;
        std::vector<GlslRunner::Query> queries;
        std::vector<std::size_t> rayOf;
        for (int r = 0; r < kRaysPerCase / 2; ++r)
        {
          RayCase rc = makeRay(r, rng, c);
          if (r % 5 == 0)
          {
            const int a = r % 3; // just outside a grid face
            rc.ray.origin[a] =
              (r / 5) % 2 ? -1.0f - 0.5f * margin : gridMax[a] + 1.0f + 0.5f * margin;
          }
          rays.push_back(rc);
          std::vector<float> ts{ rc.tmin };
          float t = rc.tmin;
          for (;;)
          {
            std::vector<Interval> b = brute(rc, t);
            if (static_cast<int>(b.size()) < k || ts.size() >= 30)
              break;
            b.resize(static_cast<std::size_t>(k));
            mergeIntervals(b, 0.0f);
            t = b.back().exit;
            if (!(t < rc.tmax))
              break;
            ts.push_back(t);
          }
          for (float tq : ts)
          {
            queries.push_back({ rc.ray.origin, tq, rc.ray.direction, rc.tmax });
            rayOf.push_back(rays.size() - 1);
          }
        }
        const auto t0 = std::chrono::steady_clock::now();
        const auto gpu = Runner->runLeaves(queries, k, gridMax, margin, 0.0f);
        LeafStats s;
        s.gpuSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (std::size_t q = 0; q < queries.size(); ++q)
        {
          const RayCase& rc = rays[rayOf[q]];
          const float t = queries[q].t;
          std::vector<Interval> ref = brute(rc, t);
          const bool full = static_cast<int>(ref.size()) >= k;
          if (full)
            ref.resize(static_cast<std::size_t>(k));
          std::vector<Interval> merged = ref;
          mergeIntervals(merged, 0.0f);
          ++s.queries;
          s.full += full;
          s.leaves += static_cast<long>(ref.size());
          s.intervals += static_cast<long>(merged.size());
          s.gpuNodes += static_cast<unsigned long long>(gpu[q].nodes);
          const std::string why = compareLeaves(gpu[q], k, ref, full, merged, -1, ls, rc, t, s);
          if (!why.empty() && ++s.mismatches <= 10)
            ADD_FAILURE() << c.name << " (widened, margin " << margin << ") K=" << k << ": "
                          << describe(rc, t) << "\n  " << why << "\n  brute force "
                          << ref.size() << ":" << showIntervals(ref) << "\n  GLSL "
                          << gpu[q].found << ":" << showIntervals(gpu[q].leaves);
        }
        s.rays = static_cast<long>(rays.size());
        all.add(s);
      }
      char what[80];
      std::snprintf(what, sizeof(what), "first leaves widened K=%d margin=%g", k, double(margin));
      all.print(what);
      EXPECT_EQ(all.mismatches, 0) << what;
      EXPECT_GT(all.full, all.queries / (k == 16 ? 100 : 20)) << what;
      // ties in array order, as the brute force's stable sort
      EXPECT_EQ(all.ties, 0) << what;
      total.add(all);
    }
  }
  EXPECT_GT(total.leaves, total.queries);
}

TEST_F(GlslBvhQuery, EmptyDummyBvhHasNoLeaves)
{
  // What the renderer uploads when nothing is active: one leaf with lo > hi
  // on every axis, skip = node count = 1, in a texture of whole rows.
  LinearBvh dummy;
  GpuBvhNode none{};
  none.lo[0] = none.lo[1] = none.lo[2] = 0x7FFFFFFFu;
  none.link = kLeafLink;
  none.hi[0] = none.hi[1] = none.hi[2] = 0u;
  none.payload = 1u;
  dummy.nodes.push_back(none);
  dummy.leafBox.push_back(-1);
  long rays = 0, bad = 0;
  for (const glm::ivec3 dims : { glm::ivec3(1, 40, 30), glm::ivec3(50, 1, 1), glm::ivec3(1),
         glm::ivec3(33, 20, 1), glm::ivec3(64, 64, 64) })
  {
    BvhCase c; // for the ray generator: boxes span the grid
    c.name = "dummy";
    c.dims = dims;
    c.boxes = { VoxelBox{ glm::ivec3(0), dims - 1 } };
    c.bvh = dummy;
    Runner->setBvh(dummy, 2);
    std::mt19937 rng(3);
    std::vector<GlslRunner::Query> queries;
    for (int r = 0; r < kRaysPerCase; ++r)
    {
      const RayCase rc = makeRay(r, rng, c);
      queries.push_back({ rc.ray.origin, rc.tmin, rc.ray.direction, rc.tmax });
      // the renderer's call: from t = 0, origin in (or at the edge of) the grid
      queries.push_back({ rc.ray.origin, 0.0f, rc.ray.direction, 1e4f });
    }
    struct Widening
    {
      glm::vec3 gridMax;
      float margin;
    };
    for (const Widening w : { Widening{ kNoGridMax, 0.0f }, Widening{ glm::vec3(dims - 1), 0.0f },
           Widening{ glm::vec3(dims - 1), 1.0f / 64.0f }, Widening{ glm::vec3(dims - 1), 0.01f } })
    {
      for (const int k : { 16, 4 })
      {
        const auto gpu = Runner->runLeaves(queries, k, w.gridMax, w.margin, 0.0f);
        for (std::size_t q = 0; q < queries.size(); ++q)
        {
          ++rays;
          if (gpu[q].found != 0 || gpu[q].merged != 0 || gpu[q].nodes != 1.0f || gpu[q].k != k)
          {
            if (++bad <= 10)
            {
              RayCase rc{ Ray{ queries[q].origin, queries[q].direction }, queries[q].t,
                queries[q].tmax };
              ADD_FAILURE() << "dummy BVH, dims " << dims.x << "x" << dims.y << "x" << dims.z
                            << ", gridMax " << w.gridMax.x << ", margin " << w.margin
                            << ", K=" << k << ": " << describe(rc, rc.tmin) << "\n  GLSL "
                            << gpu[q].found << " leaves:" << showIntervals(gpu[q].leaves)
                            << ", nodes " << gpu[q].nodes;
            }
          }
        }
      }
      // and the single-interval query on the same array
      const auto next = Runner->run(queries, 0, w.gridMax, w.margin);
      for (std::size_t q = 0; q < queries.size(); ++q)
      {
        ++rays;
        if (next[q].found != 0.0f && ++bad <= 10)
          ADD_FAILURE() << "dummy BVH, bvhNextInterval found [" << next[q].enter << ", "
                        << next[q].exit << "]";
      }
    }
  }
  std::printf("[empty dummy] %ld queries, %ld with a leaf\n", rays, bad);
  EXPECT_EQ(bad, 0);
}
