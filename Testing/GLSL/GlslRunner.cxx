// SPDX-License-Identifier: BSD-3-Clause
// GlslRunner: the OSMesa context, the three query programs (shader sources
// below) and the per-batch draws.
#define GL_GLEXT_PROTOTYPES 1 // declarations only: decltype below, nothing links
#include "GlslRunner.h"

#include <GL/glext.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bvhv::glsl
{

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

// bvhAdvanceExact (BVH_JUMP_MODE 3): (p.xyz, n) and (d.xyz, -) in; two
// texels per jump out: row 2y = p after bvhAdvanceExact, row 2y + 1 = p
// after n additions in this shader (the stock loop's arithmetic on this
// GL, denormals flushed or not), for n <= 4096 only (llvmpipe ends long
// loops early: gallivm's LP_MAX_TGSI_LOOP_ITERATIONS), else NaN. Compiled
// as the renderer compiles it: GLSL 1.50 with GL_ARB_shader_bit_encoding.
const char* kJumpMain = R"(
uniform sampler2D in_rayOriginT; // p.xyz, n
uniform sampler2D in_rayDirTmax; // d.xyz
out vec4 fragOut;
void main()
{
  ivec2 px = ivec2(gl_FragCoord.xy);
  ivec2 q = ivec2(px.x, px.y / 2);
  vec4 a = texelFetch(in_rayOriginT, q, 0);
  vec3 d = texelFetch(in_rayDirTmax, q, 0).xyz;
  vec3 p = a.xyz;
  int n = int(a.w);
  if (px.y % 2 == 0)
  {
    bvhAdvanceExact(p, d, n);
  }
  else if (n <= 4096)
  {
    for (int i = 0; i < n; ++i)
    {
      p += d;
    }
  }
  else
  {
    p = vec3(uintBitsToFloat(0x7FC00000u));
  }
  fragOut = vec4(p, 0.0);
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

} // namespace

std::string queryShaderPath()
{
  if (const char* p = std::getenv("BVHV_GLSL_QUERY_FS"))
  {
    return p;
  }
  return std::string(BVHV_GLSL_DIR) + "/vtkBVHVolumeQueryFS.glsl";
}

GlslRunner::GlslRunner()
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
  // with "#define BVH_K 4" before it. Programs 3-6: the same with the
  // one-texel node layouts (BVH_NODE_LAYOUT 1, 2), which read Tex[4].
  // Program 7: the jumps. Programs 8 (leaves) and 9 (modes 0 and 1): layout
  // 3, which reads Tex[5].
  const char* prefixes[kPrograms] = { "", "", "#define BVH_K 4\n",
    "#define BVH_NODE_LAYOUT 1\n", "#define BVH_NODE_LAYOUT 1\n", "#define BVH_NODE_LAYOUT 2\n",
    "#define BVH_K 4\n#define BVH_NODE_LAYOUT 2\n",
    "#define BVH_JUMP_MODE 3\n#define BVH_EXACT_POSITIONS 1\n", "#define BVH_NODE_LAYOUT 3\n",
    "#define BVH_NODE_LAYOUT 3\n" };
  const char* mains[kPrograms] = { kFragmentMain, kLeavesMain, kLeavesMain, kFragmentMain,
    kLeavesMain, kLeavesMain, kLeavesMain, kJumpMain, kLeavesMain, kFragmentMain };
  for (int k = 0; k < kPrograms; ++k)
  {
    std::string log;
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader, log);
    const GLuint fs = compile(GL_FRAGMENT_SHADER,
      std::string(k == kJumpProgram
                    ? "#version 150\n#extension GL_ARB_shader_bit_encoding : enable\n"
                    : "#version 330 core\n") +
        prefixes[k] + src + mains[k],
      log);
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
  gl.GenTextures(6, this->Tex);
  gl.GenFramebuffers(1, &this->Fbo);
  gl.Disable(GL_DEPTH_TEST);
  gl.Disable(GL_BLEND);
  gl.Disable(GL_DITHER);
  if (const GLenum e = gl.GetError())
  {
    this->error = "GL error " + std::to_string(e) + " during setup";
  }
}

GlslRunner::~GlslRunner()
{
  if (this->Ctx && this->Vao) // set up completely
  {
    gl.DeleteFramebuffers(1, &this->Fbo);
    gl.DeleteTextures(6, this->Tex);
    gl.DeleteVertexArrays(1, &this->Vao);
    for (GLuint program : this->Programs)
      gl.DeleteProgram(program);
  }
  if (this->Ctx)
  {
    OSMesaDestroyContext(this->Ctx);
  }
}

void GlslRunner::setBvh(const LinearBvh& bvh, int width)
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
  // The one-texel layout, for programs 3-6 (the renderer's placeholder
  // saturates as it does there).
  const std::vector<CompactBvhNode> compact = packCompactNodes(bvh.nodes);
  const int cHeight = std::max(1, static_cast<int>((compact.size() + width - 1) / width));
  std::vector<std::uint32_t> cdata(static_cast<std::size_t>(width) * cHeight * 4, 0u);
  std::copy_n(reinterpret_cast<const std::uint32_t*>(compact.data()), compact.size() * 4,
    cdata.data());
  gl.BindTexture(GL_TEXTURE_2D, this->Tex[4]);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32UI, width, cHeight, 0, GL_RGBA_INTEGER,
    GL_UNSIGNED_INT, cdata.data());
  nearest();
  this->TexWidth = width;
  this->Nodes = bvh.nodes;
}

std::vector<GlslRunner::Answer> GlslRunner::run(
  const std::vector<Query>& queries, int mode, glm::vec3 gridMax, float margin, int layout)
{
  if (layout != 0 && layout != 1 && layout != 3)
    throw std::runtime_error("run: layout must be 0, 1 or 3");
  const std::vector<glm::vec4> px = this->draw(
    queries, layout == 0 ? 0 : (layout == 1 ? 3 : kWideProgram + 1), 1, mode, gridMax, margin, 0.0f);
  std::vector<Answer> out(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i)
    out[i] = { px[i].x, px[i].y, px[i].z, px[i].w };
  return out;
}

std::vector<GlslRunner::LeavesAnswer> GlslRunner::runLeaves(
  const std::vector<Query>& queries, int k, glm::vec3 gridMax, float margin, float gap,
  int layout)
{
  if (k != 16 && k != 4)
    throw std::runtime_error("runLeaves: k must be 16 or 4");
  if (layout < 0 || layout > 3 || ((layout == 1 || layout == 3) && k != 16))
    throw std::runtime_error("runLeaves: layouts 0, 1 (K 16), 2 and 3 (K 16)");
  const int program = layout == 3
    ? kWideProgram
    : (layout == 0 ? (k == 16 ? 1 : 2) : (layout == 1 ? 4 : (k == 16 ? 5 : 6)));
  const int slots = k + 1;
  const std::vector<glm::vec4> px = this->draw(queries, program, slots, 2, gridMax, margin, gap);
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

std::vector<GlslRunner::JumpAnswer> GlslRunner::runJumps(const std::vector<Jump>& jumps)
{
  std::vector<Query> q(jumps.size());
  for (std::size_t i = 0; i < jumps.size(); ++i)
  {
    if (jumps[i].n > (1u << 24))
      throw std::runtime_error("runJumps: n must be exact in a float");
    q[i] = { jumps[i].p, float(jumps[i].n), jumps[i].d, 0.0f };
  }
  const std::vector<glm::vec4> px = this->draw(q, kJumpProgram, 2, 0, glm::vec3(1e30f), 0.0f, 0.0f);
  std::vector<JumpAnswer> out(jumps.size());
  for (std::size_t i = 0; i < jumps.size(); ++i)
    out[i] = { glm::vec3(px[2 * i]), glm::vec3(px[2 * i + 1]) };
  return out;
}

std::vector<glm::vec4> GlslRunner::draw(const std::vector<Query>& queries, int program, int slots,
  int mode, glm::vec3 gridMax, float margin, float gap)
{
  std::vector<glm::vec4> out(queries.size() * static_cast<std::size_t>(slots));
  const int w = 512;
  const int maxRows = std::max(1, std::min(256, this->maxTexture / slots));
  const GLuint prog = this->Programs[program];
  const bool wide = program == kWideProgram || program == kWideProgram + 1;
  if (wide)
  {
    this->uploadWide(gridMax, margin); // once: every batch reads the same nodes
  }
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
    bindSampler(prog, "in_bvhNodes", 0, this->Tex[wide ? 5 : (program >= 3 ? 4 : 0)]);
    bindSampler(prog, "in_rayOriginT", 1, this->Tex[1]);
    bindSampler(prog, "in_rayDirTmax", 2, this->Tex[2]);
    gl.Uniform1i(gl.GetUniformLocation(prog, "in_bvhTexWidth"), this->TexWidth);
    gl.Uniform3f(gl.GetUniformLocation(prog, "in_bvhGridMax"), gridMax.x, gridMax.y, gridMax.z);
    gl.Uniform1f(gl.GetUniformLocation(prog, "in_bvhMargin"), margin);
    if (program == 0 || program == 3 || program == kWideProgram + 1)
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

void GlslRunner::uploadWide(glm::vec3 gridMax, float margin)
{
  // Layout 3: the bounds widened on the host for this draw's uniforms, as
  // the renderer's upload does (widenedFloatNodes).
  const std::vector<GpuBvhNode> wide = widenedFloatNodes(this->Nodes, gridMax, margin);
  const int texels = static_cast<int>(wide.size()) * 2;
  const int rows = std::max(1, (texels + this->TexWidth - 1) / this->TexWidth);
  std::vector<std::uint32_t> data(static_cast<std::size_t>(this->TexWidth) * rows * 4, 0u);
  std::copy_n(reinterpret_cast<const std::uint32_t*>(wide.data()), wide.size() * 8, data.data());
  gl.BindTexture(GL_TEXTURE_2D, this->Tex[5]);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32UI, this->TexWidth, rows, 0, GL_RGBA_INTEGER,
    GL_UNSIGNED_INT, data.data());
  nearest();
}

void GlslRunner::nearest()
{
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void GlslRunner::upload(GLuint tex, int w, int h, const void* data, GLenum fmt)
{
  gl.BindTexture(GL_TEXTURE_2D, tex);
  gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(fmt), w, h, 0, GL_RGBA, GL_FLOAT, data);
  nearest();
}

void GlslRunner::bindSampler(GLuint prog, const char* name, int unit, GLuint tex)
{
  gl.ActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
  gl.BindTexture(GL_TEXTURE_2D, tex);
  gl.Uniform1i(gl.GetUniformLocation(prog, name), unit);
}

} // namespace bvhv::glsl
