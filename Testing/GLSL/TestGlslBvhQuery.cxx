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
// Three checks:
// - NextIntervalEqualsCpu: bvhNextInterval at t = tmin, at every exit of the
//   CPU's interval chain, and at random t, equals nextInterval (same hit or
//   miss, enter/exit within 1e-4 * max(1, |t|), same node count);
// - IntervalChainEqualsCpu: the shader itself iterates the chain as the ray
//   caster does (t = exit after each interval): same count, first enter,
//   last exit, total nodes visited;
// - WidenedBoundsEqualBruteForce: with in_bvhGridMax = dims - 1 and
//   in_bvhMargin = 0.01, the first-entered widened leaf of a brute-force
//   search over widened float bounds.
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
    std::string log;
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader, log);
    const GLuint fs =
      compile(GL_FRAGMENT_SHADER, std::string("#version 330 core\n") + src + kFragmentMain, log);
    if (!vs || !fs)
    {
      this->error = "shader compile failed (" + queryShaderPath() + "):\n" + log;
      return;
    }
    this->Program = gl.CreateProgram();
    gl.AttachShader(this->Program, vs);
    gl.AttachShader(this->Program, fs);
    gl.LinkProgram(this->Program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0, len = 0;
    gl.GetProgramiv(this->Program, GL_LINK_STATUS, &ok);
    gl.GetProgramiv(this->Program, GL_INFO_LOG_LENGTH, &len);
    if (!ok)
    {
      std::string l(static_cast<std::size_t>(std::max(len, 1)), '\0');
      GLsizei written = 0;
      gl.GetProgramInfoLog(this->Program, len, &written, &l[0]);
      this->error = "program link failed:\n" + l.substr(0, static_cast<std::size_t>(written));
      return;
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
      gl.DeleteProgram(this->Program);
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
    std::vector<Answer> out(queries.size());
    const int w = 512;
    const int maxRows = 256;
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
      upload(this->Tex[1], w, h, a.data(), GL_RGBA32F);
      upload(this->Tex[2], w, h, b.data(), GL_RGBA32F);
      upload(this->Tex[3], w, h, nullptr, GL_RGBA32F);
      gl.BindFramebuffer(GL_FRAMEBUFFER, this->Fbo);
      gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, this->Tex[3], 0);
      const GLenum buf = GL_COLOR_ATTACHMENT0;
      gl.DrawBuffers(1, &buf);
      if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      {
        throw std::runtime_error("RGBA32F framebuffer incomplete");
      }
      gl.Viewport(0, 0, w, h);
      gl.UseProgram(this->Program);
      bindSampler("in_bvhNodes", 0, this->Tex[0]);
      bindSampler("in_rayOriginT", 1, this->Tex[1]);
      bindSampler("in_rayDirTmax", 2, this->Tex[2]);
      gl.Uniform1i(gl.GetUniformLocation(this->Program, "in_bvhTexWidth"), this->TexWidth);
      gl.Uniform3f(gl.GetUniformLocation(this->Program, "in_bvhGridMax"), gridMax.x, gridMax.y,
        gridMax.z);
      gl.Uniform1f(gl.GetUniformLocation(this->Program, "in_bvhMargin"), margin);
      gl.Uniform1i(gl.GetUniformLocation(this->Program, "in_mode"), mode);
      gl.BindVertexArray(this->Vao);
      gl.DrawArrays(GL_TRIANGLES, 0, 3);
      gl.Finish();
      std::vector<Answer> px(std::size_t(w) * h);
      gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
      gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
      gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, px.data());
      gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
      if (const GLenum e = gl.GetError())
      {
        throw std::runtime_error("GL error " + std::to_string(e));
      }
      std::copy_n(px.begin(), n, out.begin() + static_cast<std::ptrdiff_t>(begin));
    }
    return out;
  }

private:
  OSMesaContext Ctx = nullptr;
  std::vector<unsigned char> Buffer;
  GLuint Program = 0;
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
  void bindSampler(const char* name, int unit, GLuint tex)
  {
    gl.ActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    gl.BindTexture(GL_TEXTURE_2D, tex);
    gl.Uniform1i(gl.GetUniformLocation(this->Program, name), unit);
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
      // the shader's widening, in float (no grid below 1e30: no edge faces)
      l.lo[a] = n.lo[a] == 0u && gridMax[a] < 1e30f ? -1.0f - margin : float(n.lo[a]) - margin;
      l.hi[a] = float(n.hi[a]) >= gridMax[a] ? gridMax[a] + (1.0f + margin) : float(n.hi[a]) + margin;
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
