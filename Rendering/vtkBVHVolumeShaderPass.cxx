// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeShaderPass.h"

#include "vtkBVHVolumeMapper.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkShaderProgram.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include "vtkBVHVolumeDecFS.h"
#include "vtkBVHVolumeExitFS.h"
#include "vtkBVHVolumeInitFS.h"
#include "vtkBVHVolumeLatticeFS.h"
#include "vtkBVHVolumeRectilinearFS.h"
#include "vtkBVHVolumeNextFS.h"
#include "vtkBVHVolumeQueryFS.h"
#include "vtkBVHVolumeOwedFS.h"
#include "vtkBVHVolumeStepFS.h"

#include <algorithm>
#include <cstdlib>
#include <string>

vtkStandardNewMacro(vtkBVHVolumeShaderPass);

namespace
{
// How an exact jump is coded, read once per shader build. 3 = jumps of 32+
// steps in whole-binade runs (Module/ExactSteps.h), shorter ones as 0; 4 =
// a jump of 32+ steps takes at most one binade run (one integer addition per
// axis for the steps that stay inside one binade on all three), the rest as
// 0; 3 and 4 need GL_ARB_shader_bit_encoding (VTK's #version 150 shaders
// need it for floatBitsToUint). 0 = one addition per iteration, each
// position kept alive by a compare. The default is 3 on software GL
// (llvmpipe, softpipe, SWR), 4 on hardware GL, 0 where the extension is
// missing. On an NVIDIA H100 (2026-12-21, issue 7's notes) mode 0 rendered
// the same images (max diff 0 against stock, five volumes) in less time
// than mode 3, geometric mean of the speedups over stock 2.89x against
// 2.38x at 2048x2048 and 2.48x against 2.15x at 1024x1024; on an NVIDIA H200
// (2026-12-24) mode 4 was faster than mode 0 on the four sparse volumes in
// two runs at both windows (geometric mean 1.1-1.3% at 1024x1024,
// 2.1-2.2% at 2048x2048; lung1 2-7%), the same images. Benchmark probe
// BVHV_JUMP_MODE (issue 7): 0-5, where 1 = four additions per iteration and
// 2 = four per iteration on a `precise` position (GL_ARB_gpu_shader5), and
// 5 (with BVHV_NEXT_IN_LOOP=1; mode 4 without it) = one run per pass of VTK's
// sample loop, the passes that still owe a part of the jump taking no sample.
int jumpMode(bool softwareGL)
{
  if (const char* v = std::getenv("BVHV_JUMP_MODE"))
  {
    return std::max(0, std::min(5, std::atoi(v)));
  }
  // glew's flag for the current context (the shader is built while it is
  // current) and the mapper's answer for its renderer.
  if (!GLEW_ARB_shader_bit_encoding)
  {
    return 0;
  }
  return softwareGL ? 3 : 4;
}
// Benchmark probe BVHV_QUERY_END (issue 7): 1 (the default) ends a BVH query
// one step past the ray's exit from the texture box; 0 at
// g_terminatePointMax (the depth buffer), as before 2026-12-19.
int queryEnd()
{
  const char* v = std::getenv("BVHV_QUERY_END");
  return v && std::atoi(v) == 0 ? 0 : 1;
}
// Benchmark probe BVHV_WALK_LEAN=0 (issue 7): the one-texel walk of
// before 2026-12-22, with the flat-axis terms of the slab test for every
// ray and the K-th entry read from the list (vtkBVHVolumeQueryFS); 2: the
// lean walk but with the K-th entry read from the list at every node (which
// of the two changes the time came from); 3: the lean walk with the
// per-node lo > hi check, as it was until 2026-12-22 (the empty placeholder
// has node count 0 since then, so the default has no check).
int walkLean()
{
  const char* v = std::getenv("BVHV_WALK_LEAN");
  const int mode = v ? std::atoi(v) : 1;
  return mode == 0 || mode == 2 || mode == 3 ? mode : 1;
}
// Benchmark probe BVHV_SLAB_FMA=1 (issue 7): the lean walk's slab planes as
// lo * invD - o * invD, fused multiply-adds (vtkBVHVolumeQueryFS); not bit
// for bit the CPU reference's planes.
bool slabFma()
{
  const char* v = std::getenv("BVHV_SLAB_FMA");
  return v && std::atoi(v) == 1;
}
// Benchmark probe BVHV_FS_EXIT (issue 7, with an all-transparent TF): 1
// ends every fragment at the start of VTK's initializeRayCast, 2 right
// after the skipping shader's first BVH query (before the sample loop); 0
// (unset) neither. What a frame costs without the ray-cast shader's work,
// and without its sample loop. The image is the background only.
int fsExit()
{
  const char* v = std::getenv("BVHV_FS_EXIT");
  const int mode = v ? std::atoi(v) : 0;
  return mode == 1 || mode == 2 ? mode : 0;
}
// Benchmark probe BVHV_NEXT_IN_LOOP=1 (issue 7): the jump to the next
// interval runs inside VTK's sample loop, at the top of the sample it lands
// on, instead of in a loop around it that the sample loop is left for. The
// same samples; in a SIMD group the lanes that change interval no longer wait
// at the inner loop's exit for the lanes still inside their intervals.
bool nextInLoop()
{
  const char* v = std::getenv("BVHV_NEXT_IN_LOOP");
  return v && std::atoi(v) == 1;
}
// Benchmark probe BVHV_RECT_CHECK=1 (issue 7, vtkRectilinearGrid input):
// each sample also runs VTK's own coordinate walk, and the image shows the
// first sample per ray where the two lookups disagree (an encoding, not a
// rendering: vtkBVHVolumeRectilinearFS.glsl).
bool rectilinearCheck()
{
  const char* v = std::getenv("BVHV_RECT_CHECK");
  return v && std::atoi(v) == 1;
}
// Inserts `code` after the first occurrence of `tag`, keeping the tag.
bool insertAfter(std::string& source, const std::string& tag, const std::string& code)
{
  const auto at = source.find(tag);
  if (at == std::string::npos)
  {
    return false;
  }
  source.insert(at + tag.size(), "\n" + code + "\n");
  return true;
}

// Finds VTK's "while (!g_exit)" sample loop (exactly one) and wraps it:
//   for (;;) { <next interval> while (!g_exit) { ... } if (!g_bvhNeedNext) break;
//              g_bvhNeedNext = false; }
// Every way out of VTK's loop other than ours (its termination breaks,
// g_exit) therefore also leaves the outer loop, and the code after the loop
// (//VTK::Shading::Exit) runs once, as before.
bool wrapSampleLoop(std::string& fs)
{
  const std::string loop = "while (!g_exit)";
  const auto at = fs.find(loop);
  if (at == std::string::npos || fs.find(loop, at + loop.size()) != std::string::npos)
  {
    return false;
  }
  auto open = fs.find('{', at + loop.size());
  if (open == std::string::npos)
  {
    return false;
  }
  // Matching brace, skipping // comments.
  int depth = 0;
  std::size_t close = std::string::npos;
  for (std::size_t i = open; i < fs.size(); ++i)
  {
    if (fs[i] == '/' && i + 1 < fs.size() && fs[i + 1] == '/')
    {
      i = fs.find('\n', i);
      if (i == std::string::npos)
      {
        return false;
      }
      continue;
    }
    if (fs[i] == '{')
    {
      ++depth;
    }
    else if (fs[i] == '}' && --depth == 0)
    {
      close = i;
      break;
    }
  }
  if (close == std::string::npos)
  {
    return false;
  }
  fs.insert(close + 1,
    "\n  if (!g_bvhNeedNext)\n  {\n    break;\n  }\n  g_bvhNeedNext = false;\n  }\n");
  fs.insert(at, std::string("for (;;)\n  {\n") + vtkBVHVolumeNextFS + "\n  ");
  return true;
}

// VTK's per-axis walk over a vtkRectilinearGrid's coordinates (the sample
// block's `for (int j ...)` loop) becomes one call of the same lookup as a
// binary search (vtkBVHVolumeRectilinearFS.glsl); false when the block is not
// the one VTK 9.1/9.2 write.
bool replaceRectilinearLookup(std::string& fs)
{
  const std::size_t scaled = fs.find("vec4 dataPosWorldScaled");
  const std::string head = "for (int j = 0; j < 3; ++j)";
  const std::string tail = "ijkTexCoord[j] = (ijk[j] + pCoords[j]) / in_coordTexSizes[j];";
  const std::size_t begin = scaled == std::string::npos ? scaled : fs.find(head, scaled);
  const std::size_t last = begin == std::string::npos ? begin : fs.find(tail, begin);
  const std::size_t close = last == std::string::npos ? last : fs.find('}', last + tail.size());
  if (close == std::string::npos)
  {
    return false;
  }
  const std::string block = fs.substr(begin, close + 1 - begin);
  if (block.find("xPrev") == std::string::npos ||
    block.find("texture1D(in_coordTexs, (i + 0.5) / sz)") == std::string::npos ||
    block.find("xNext = xPrev;") == std::string::npos)
  {
    return false;
  }
  fs.replace(begin, close + 1 - begin,
    "ijkTexCoord = bvhRectilinearTexCoord(dataPosWorldScaled.xyz, sz);");
  return true;
}

} // namespace

void vtkBVHVolumeShaderPass::Configure(bool skipping, bool isosurface, int diagnosticMode,
  bool diagnosticCounts, bool inLoopRequery, int intervalsPerQuery)
{
  if (!skipping)
  {
    isosurface = false;
    diagnosticMode = 0;
    inLoopRequery = true;
  }
  diagnosticCounts = diagnosticCounts && diagnosticMode != 0;
  if (skipping != this->Skipping || isosurface != this->Isosurface ||
    diagnosticMode != this->DiagnosticMode || inLoopRequery != this->InLoopRequery ||
    diagnosticCounts != this->DiagnosticCounts || intervalsPerQuery != this->IntervalsPerQuery)
  {
    this->IntervalsPerQuery = intervalsPerQuery;
    this->DiagnosticCounts = diagnosticCounts;
    this->Skipping = skipping;
    this->Isosurface = isosurface;
    this->DiagnosticMode = diagnosticMode;
    this->InLoopRequery = inLoopRequery;
    this->ShaderStage.Modified();
  }
}

void vtkBVHVolumeShaderPass::AttachTo(vtkVolume* volume)
{
  vtkInformation* keys = volume->GetPropertyKeys();
  if (!keys)
  {
    vtkNew<vtkInformation> fresh;
    volume->SetPropertyKeys(fresh);
    keys = fresh;
  }
  bool present = false;
  // With ImageSampleDistance != 1 VTK sizes its image-sample framebuffer by
  // the last pass's ActiveDrawBuffers; vtkOpenGLRenderPass's default is 0 (a
  // framebuffer without attachments: "Failed to attach ImageSampleFBO", then
  // a crash). Ours draws what the passes before it draw: at least one buffer.
  unsigned int drawBuffers = 1;
  for (int i = 0; keys->Has(vtkOpenGLRenderPass::RenderPasses()) &&
       i < keys->Length(vtkOpenGLRenderPass::RenderPasses());
       ++i)
  {
    vtkObjectBase* other = keys->Get(vtkOpenGLRenderPass::RenderPasses(), i);
    present = present || other == this;
    if (other != this)
    {
      drawBuffers = std::max(drawBuffers, static_cast<vtkOpenGLRenderPass*>(other)->GetActiveDrawBuffers());
    }
  }
  this->SetActiveDrawBuffers(drawBuffers);
  if (!present)
  {
    // Set at the end, not Append: vtkInformation::Append(ObjectBaseVectorKey)
    // registers the object twice and releases it once (VTK 9.1 and 9.2), so
    // the pass would never be freed (LeakSanitizer, TestLossless MapperLifetime).
    keys->Set(vtkOpenGLRenderPass::RenderPasses(), this,
      keys->Length(vtkOpenGLRenderPass::RenderPasses()));
  }
}

bool vtkBVHVolumeShaderPass::IsSoftwareGL()
{
  // Test probe: BVHV_GL_CLASS=hardware (or software) picks the per-renderer
  // defaults of the other class, so that llvmpipe runs can test the shaders
  // a GPU gets (ctest's *.HardwareDefaults cases).
  if (const char* v = std::getenv("BVHV_GL_CLASS"))
  {
    const std::string glClass = v;
    if (glClass == "hardware" || glClass == "software")
    {
      return glClass == "software";
    }
  }
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string name = renderer ? renderer : "";
  return name.find("llvmpipe") != std::string::npos ||
    name.find("softpipe") != std::string::npos || name.find("SWR") != std::string::npos;
}

bool vtkBVHVolumeShaderPass::Acts(vtkAbstractMapper* mapper) const
{
  return this->Owner && mapper == this->Owner && (this->Skipping || this->Lattice);
}

bool vtkBVHVolumeShaderPass::PreReplaceShaderValues(std::string&, std::string&,
  std::string& fs, vtkAbstractMapper* mapper, vtkProp*)
{
  if (!this->Acts(mapper))
  {
    return true;
  }
  const bool latticeTags = fs.find("//VTK::Termination::Dec") != std::string::npos &&
    fs.find("//VTK::Shading::Init") != std::string::npos;
  this->LastLatticeOk = latticeTags;
  const bool tagsPresent = latticeTags && fs.find("//VTK::Base::Impl") != std::string::npos &&
    fs.find("//VTK::Picking::Exit") != std::string::npos &&
    fs.find("//VTK::Terminate::Impl") != std::string::npos;
  this->LastInjectionOk = tagsPresent;
  if (this->Skipping && tagsPresent)
  {
    this->NextInLoop = nextInLoop();
    this->JumpMode = jumpMode(this->SoftwareGL);
    if (this->JumpMode == 5 && !this->NextInLoop)
    {
      this->JumpMode = 4; // the spread jump needs the sample loop around it
    }
    const std::string dec = "#define BVH_DIAGNOSTIC " + std::to_string(this->DiagnosticMode) +
      "\n#define BVH_DIAGNOSTIC_COUNT " + (this->DiagnosticCounts ? "1" : "0") +
      "\n#define BVH_INLOOP_REQUERY " + (this->InLoopRequery ? "1" : "0") +
      "\n#define BVH_K " + std::to_string(this->IntervalsPerQuery) +
      "\n#define BVH_TEX_WIDTH_LOG2 12" +
      "\n#define BVH_ISOSURFACE " + (this->Isosurface ? "1" : "0") +
      "\n#define BVH_EXACT_POSITIONS " + (this->ExactPositions ? "1" : "0") +
      "\n#define BVH_JUMP_MODE " + std::to_string(this->JumpMode) +
      "\n#define BVH_NODE_LAYOUT " + std::to_string(this->NodeLayout) +
      "\n#define BVH_RECTILINEAR " + (this->Rectilinear ? "1" : "0") +
      "\n#define BVH_COVERAGE " + (this->Coverage ? "1" : "0") +
      "\n#define BVH_QUERY_END " + std::to_string(queryEnd()) +
      "\n#define BVH_WALK_LEAN " + std::to_string(walkLean()) +
      "\n#define BVH_SLAB_FMA " + (slabFma() ? "1" : "0") +
      "\n#define BVH_NEXT_IN_LOOP " + (this->NextInLoop ? "1" : "0") +
      "\n#define BVH_RECT_CHECK " + (this->Rectilinear && rectilinearCheck() ? "1" : "0") + "\n" +
      vtkBVHVolumeQueryFS + "\n" + vtkBVHVolumeDecFS +
      (this->Rectilinear ? std::string("\n") + vtkBVHVolumeRectilinearFS : std::string());
    ++this->SkippingBuilds;
    // Test probe: BVHV_TEST_BREAK_SHADER=1 makes the skipping shader fail to
    // compile, as a driver that rejects it would (the mapper's fallback).
    const char* breakShader = std::getenv("BVHV_TEST_BREAK_SHADER");
    insertAfter(fs, "//VTK::Termination::Dec",
      breakShader && std::string(breakShader) == "1"
        ? dec + "\n#error BVHV_TEST_BREAK_SHADER=1 (test probe)\n"
        : dec);
    // A uniform test the compiler cannot fold (in_bvhActive is 0 or 1).
    const std::string exitProbe = "  if (in_bvhActive != 12345) { discard; } // probe BVHV_FS_EXIT";
    if (fsExit() == 1)
    {
      vtkShaderProgram::Substitute(fs, "//VTK::Base::Init", exitProbe + "\n  //VTK::Base::Init", false);
    }
    else if (fsExit() == 2)
    {
      insertAfter(fs, "//VTK::Shading::Init", exitProbe); // lands after the init below
    }
    insertAfter(fs, "//VTK::Shading::Init", vtkBVHVolumeInitFS);
    insertAfter(fs, "//VTK::Base::Impl",
      this->NextInLoop
        // The probe: every next interval is taken here, as many as the ray
        // needs before the sample it lands on (the loop ends: each pass
        // takes an interval or ends the skipping, whose BVH_END_RAY leaves
        // it with g_bvhEnd set, as in the outer loop). The `if` keeps a
        // sample inside its interval at one comparison.
        // With BVH_JUMP_MODE 5, the passes that still owe a part of a jump
        // make it first (vtkBVHVolumeOwedFS), and a pass that starts one
        // ends after it.
        ? std::string(vtkBVHVolumeOwedFS) +
            "\n    if (g_currentT > g_bvhLastT)\n    {\n"
            "      while (g_currentT > g_bvhLastT)\n      {\n" +
            vtkBVHVolumeNextFS + "\n      }\n      if (g_bvhEnd)\n      {\n        break;\n      }\n" +
            "#if BVH_JUMP_MODE == 5 && BVH_EXACT_POSITIONS\n      if (g_bvhJumpLeft > 0)\n      {\n        continue;\n      }\n#endif\n" +
            "    }\n" + vtkBVHVolumeStepFS
        : std::string(vtkBVHVolumeStepFS));
    insertAfter(fs, "//VTK::Picking::Exit", vtkBVHVolumeExitFS);
    // Last statement of the sample loop: the first sample after a jump is done.
    insertAfter(fs, "//VTK::Terminate::Impl", "#if BVH_ISOSURFACE\n    g_bvhJumped = false;\n#endif");
  }
  if (this->Lattice && latticeTags)
  {
    // Inserted last, so that it lands right after the tags: the lattice moves
    // the ray start before the skipping code reads it.
    insertAfter(fs, "//VTK::Termination::Dec",
      std::string("#define BVH_LAT_JITTER ") + (this->Owner->GetUseJittering() ? "1" : "0") + "\n" +
        vtkBVHVolumeLatticeFS);
    insertAfter(fs, "//VTK::Shading::Init", "  bvhLatticeAlign();");
  }
  return true;
}

bool vtkBVHVolumeShaderPass::PostReplaceShaderValues(std::string&, std::string&,
  std::string& fs, vtkAbstractMapper* mapper, vtkProp*)
{
  if (!this->Acts(mapper) || !this->Skipping || !this->LastInjectionOk)
  {
    return true;
  }
  // Wrap VTK's sample loop in a loop over intervals: the sample loop only
  // tests whether the ray is past its interval and leaves; the jump to the
  // next interval runs outside it (vtkBVHVolumeNextFS.glsl), so the code
  // that every sample pays is one comparison.
  if ((!this->NextInLoop && !wrapSampleLoop(fs)) ||
    (this->Rectilinear && !replaceRectilinearLookup(fs)))
  {
    this->LastInjectionOk = false;
    return true;
  }
  // Extension directives go before any other token: right after the
  // version block VTK puts in place of this tag (preprocessor lines only).
  // VTK's shaders are #version 150, where the float/uint bit casts need
  // GL_ARB_shader_bit_encoding: the binade-run jumps use them, and so does
  // the rectilinear and layout-3 node reads (bounds stored as float bits),
  // whatever the jump coding. (Until 2026-12-21 the directive came only with
  // the jumps; with additions, the hardware-GL default from then to 2026-12-24, the
  // rectilinear shader failed to compile on an H100.)
  const bool exactJumps = this->JumpMode >= 2 && this->ExactPositions;
  std::string extensions;
  if (exactJumps || this->Rectilinear || this->NodeLayout == 3)
  {
    extensions += "#extension GL_ARB_shader_bit_encoding : enable\n";
  }
  if (exactJumps && this->JumpMode == 2)
  {
    extensions += "#extension GL_ARB_gpu_shader5 : enable\n";
  }
  if (!extensions.empty())
  {
    vtkShaderProgram::Substitute(
      fs, "//VTK::System::Dec", "//VTK::System::Dec\n" + extensions, false);
  }
  if (this->DiagnosticMode == 3 || this->DiagnosticMode == 4)
  {
    // Count the samples that read a positive opacity (composite blending),
    // or those of them that skipping would have dropped.
    vtkShaderProgram::Substitute(fs, "g_srcColor.a = computeOpacity(scalar);",
      "g_srcColor.a = computeOpacity(scalar);\n"
      "      g_bvhUseful += g_srcColor.a > 0.0 ? 1 : 0;\n"
      "      g_bvhMissed += (g_srcColor.a > 0.0 && g_currentT < g_bvhResumeT) ? 1 : 0;",
      false);
  }
  if (!this->Isosurface)
  {
    return true;
  }
  // The stock isosurface test finds the sample's bracket among the isovalues
  // at the first sample and then follows crossings sample to sample; after a
  // jump the previous sample is far behind, so the bracket is found afresh
  // (the padding steps make that bracket the one the stock ray holds there).
  const std::string firstSample = "if (g_currentT == 0)";
  if (fs.find(firstSample) == std::string::npos)
  {
    this->LastInjectionOk = false;
    return true;
  }
  vtkShaderProgram::Substitute(fs, firstSample, "if (g_currentT == 0 || g_bvhJumped)", true);
  return true;
}

bool vtkBVHVolumeShaderPass::SetShaderParameters(
  vtkShaderProgram* program, vtkAbstractMapper* mapper, vtkProp*, vtkOpenGLVertexArrayObject*)
{
  if (this->Acts(mapper))
  {
    ++this->ParameterCalls;
  }
  if (this->Acts(mapper) && ((this->Skipping && this->LastInjectionOk) || (this->Lattice && this->LastLatticeOk)))
  {
    this->Owner->SetShaderParameters(program);
  }
  return true;
}
