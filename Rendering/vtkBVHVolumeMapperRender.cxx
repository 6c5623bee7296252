// SPDX-License-Identifier: BSD-3-Clause
// vtkBVHVolumeMapper per frame: the skipping shader's uniforms, Render (the
// 3D texture limit) and GPURender (skipping and the lattice brought up to
// date, then the stock ray caster with the shader pass; the fallback when
// the skipping shader does not compile).
#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeMapperInternals.h"

#include "vtkImageData.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <string>

using bvhv::rendering::shaderFailure;

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::SetShaderParameters(vtkShaderProgram* program)
{
  vtkInternals& in = *this->Internals;
  if (in.Pass->GetLattice())
  {
    bvhv::rendering::setLatticeUniforms(program, in.Lattice);
  }
  if (!in.Pass->GetSkipping())
  {
    return;
  }
  if (in.Pass->GetCoverage() && in.Coverage.texture())
  {
    // Bound whenever the shader declares it, read or not (in_bvhActive 0):
    // an unbound sampler2D would share unit 0 with the node texture's
    // usampler2D, and GL refuses to draw then.
    vtkTextureObject* coverage = in.Coverage.texture();
    coverage->Activate();
    program->SetUniformi("in_bvhCoverage", coverage->GetTextureUnit());
    const int cells[2] = { in.Coverage.cellsX(), in.Coverage.cellsY() };
    program->SetUniform2i("in_bvhCoverageCells", cells);
  }
  if (in.TakeAllSamples)
  {
    program->SetUniformi("in_bvhActive", 0);
    program->SetUniformf("in_bvhDiagnosticScale", static_cast<float>(this->DiagnosticScale));
    return;
  }
  // A partitioned texture (set after our check, e.g. on the first frame)
  // has per-block texture coordinates: take every sample this frame.
  const bool usable = in.NodeTexture != nullptr && !this->HasPartitionedTexture();
  program->SetUniformi("in_bvhActive", usable ? 1 : 0);
  if (!usable)
  {
    return;
  }
  in.NodeTexture->Activate();
  program->SetUniformi("in_bvhNodes", in.NodeTexture->GetTextureUnit());
  program->SetUniformi("in_bvhTexWidth", static_cast<int>(in.NodeTexture->GetWidth()));
  program->SetUniform3f("in_bvhGridMax", in.GridMax);
  program->SetUniformf("in_bvhMargin", bvhv::kNodeMargin);
  program->SetUniform3f("in_bvhTexToVoxel", in.TexToVoxel);
  program->SetUniformf("in_bvhPadSteps", in.PadSteps);
  program->SetUniformf("in_bvhNever", -3.4e38f);
  program->SetUniformf("in_bvhMergeGap", in.MergeGap);
  program->SetUniformf("in_bvhDiagnosticScale", static_cast<float>(this->DiagnosticScale));
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateCoverage(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  if (!in.Pass->GetSkipping() || !in.Pass->GetCoverage())
  {
    return;
  }
  // ConfigurePass turns the coverage on for a vtkImageData input only.
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (!input)
  {
    return;
  }
  double spacing[3];
  input->GetSpacing(spacing);
  // The longest step along any index axis: the step VTK takes (as the cost
  // model takes it) over the smallest world spacing.
  const double step = this->StepDistance(vol, input);
  const double smallest = this->SmallestWorldSpacing(vol, spacing);
  const double stepVoxels = smallest > 0.0 && step > 0.0 ? step / smallest : 1.0;
  std::string error;
  if (!in.Coverage.update(ren, vol, input, in.Skipper.bvh(), in.GridDims, stepVoxels, error))
  {
    // The pass's shader stage changes before VTK builds this frame's
    // shader, so this frame already draws without the coverage read.
    vtkErrorMacro(<< error << "; rays walk the BVH everywhere");
    in.CoverageFailed = true;
    in.Pass->SetCoverage(false);
  }
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  if (!this->InputsAreSupported())
  {
    return;
  }
  vtkOpenGLRenderWindow* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  vtkInternals& in = *this->Internals;
  if (window && (in.LimitWindow != window || in.MaxTexture3D <= 0))
  {
    GLint queried = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &queried);
    in.LimitWindow = window;
    in.MaxTexture3D = static_cast<int>(queried);
  }
  if (window)
  {
    this->PartitionForTextureLimit(in.MaxTexture3D);
  }
  // GPURender overwrites this; it stays when the superclass refuses the input.
  this->SkippingActive = false;
  this->SkippingStatus = "off: nothing rendered (VTK refused the input: see its error)";
  this->Superclass::Render(ren, vol);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::UpdateLattice()
{
  vtkInternals& in = *this->Internals;
  std::string mapperReason;
  if (this->GetNumberOfInputConnections(0) != 1)
  {
    mapperReason = "several inputs";
  }
  else if (this->GetNumberOfClippingPlanes() > 0)
  {
    mapperReason = "clipping planes (they move the ray start)";
  }
  else if (this->AutoPartitioned || this->HasPartitionedTexture())
  {
    mapperReason = "a partitioned texture";
  }
  const bvhv::rendering::LatticeDecision d = bvhv::rendering::wholeVolumeLattice(
    vtkImageData::SafeDownCast(this->GetInput()), this->WholeVolumeExtent, mapperReason, in.Lattice);
  this->WholeVolumeLatticeActive = d.applies;
  if (!d.reason.empty())
  {
    const std::string message = "WholeVolumeExtent is not applied: " + d.reason +
      "; the piece's rays start on its own box (the image differs from the whole volume's)";
    if (in.Warned.insert(message).second)
    {
      vtkWarningMacro(<< message);
    }
  }
  in.Pass->SetLattice(d.applies);
}

//------------------------------------------------------------------------------
void vtkBVHVolumeMapper::GPURender(vtkRenderer* ren, vtkVolume* vol)
{
  this->UpdateLattice();
  this->UpdateSkipping(ren, vol);
  this->UpdateCoverage(ren, vol);
  // A locked sample distance is derived from the input's extent (VTK's
  // SpacingAdjustedSampleDistance); a piece takes the whole volume's.
  // Set without Modified() for this render only (a modified mapper rebuilds
  // its shader every frame).
  const vtkTypeBool lock = this->LockSampleDistanceToInputSpacing;
  const float sampleDistance = this->SampleDistance;
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (this->WholeVolumeLatticeActive && lock && !this->AutoAdjustSampleDistances && input)
  {
    double spacing[3];
    input->GetSpacing(spacing);
    int pieceExtent[6], wholeExtent[6];
    input->GetExtent(pieceExtent);
    std::copy(this->WholeVolumeExtent, this->WholeVolumeExtent + 6, wholeExtent);
    const double piece = this->SpacingAdjustedSampleDistance(spacing, pieceExtent);
    const double whole = this->SpacingAdjustedSampleDistance(spacing, wholeExtent);
    if (piece != whole)
    {
      this->LockSampleDistanceToInputSpacing = 0;
      this->SampleDistance = static_cast<float>(whole);
    }
  }
  this->KeepVolumeTexture(vol);
  vtkBVHVolumeShaderPass* pass = this->Internals->Pass;
  const unsigned long builds = pass->GetSkippingBuildCount();
  const unsigned long calls = pass->GetParameterCount();
  this->Superclass::GPURender(ren, vol);
  if (this->SkippingActive && pass->GetSkippingBuildCount() != builds &&
    pass->GetParameterCount() == calls)
  {
    // VTK built a skipping shader this frame and never asked for its
    // uniforms: the program did not compile or link (VTK printed the log)
    // and nothing was drawn. Draw this frame again with the stock shader.
    this->Internals->ShaderFailedWindow[this->Internals->Rectilinear ? 1 : 0] =
      ren->GetRenderWindow();
    this->WarnOnce(shaderFailure);
    this->SkippingOff("off: " + shaderFailure);
    this->Superclass::GPURender(ren, vol);
  }
  this->JumpCodingActive = this->SkippingActive && this->ExactSamplePositions
    ? this->Internals->Pass->GetJumpMode()
    : 0;
  this->LockSampleDistanceToInputSpacing = lock;
  this->SampleDistance = sampleDistance;
  if (this->Internals->NodeTexture)
  {
    this->Internals->NodeTexture->Deactivate();
  }
  if (this->Internals->Coverage.texture())
  {
    this->Internals->Coverage.texture()->Deactivate();
  }
  if (this->SkippingActive && !this->Internals->Pass->GetLastInjectionOk())
  {
    this->WarnOnce("the stock shader template lacks an insertion point");
    this->SkippingActive = false;
    this->SkippingStatus = "off: the stock shader template lacks an insertion point";
  }
}
