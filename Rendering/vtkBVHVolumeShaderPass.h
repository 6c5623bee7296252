// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkBVHVolumeShaderPass
 * @brief Injects BVH skipping into the stock GPU ray-cast shader (internal).
 *
 * A vtkOpenGLRenderPass that vtkBVHVolumeMapper places in its volume's
 * property keys (vtkOpenGLRenderPass::RenderPasses()), VTK's sanctioned hook
 * for editing a mapper's shader: the stock mapper calls
 * PreReplaceShaderValues before it fills its template tags,
 * PostReplaceShaderValues after, and SetShaderParameters before drawing, and
 * rebuilds its shader when GetShaderStageMTime changes. The pass only acts
 * for the mapper that owns it, and only while that mapper skips: otherwise it
 * leaves the shader untouched (no skipping code at all).
 *
 * Insertion points (tags of raycasterfs.glsl, kept so the stock mapper still
 * fills them): declarations after //VTK::Termination::Dec, ray start after
 * //VTK::Shading::Init (inside castRay, before the loop), the per-sample step
 * after //VTK::Base::Impl (first statement of the loop), the diagnostic
 * output after //VTK::Picking::Exit. For the isosurface blend mode the stock
 * crossing test's "first sample" condition also holds after a jump.
 *
 * Independently of skipping, SetLattice(true) inserts the whole-volume sample
 * lattice for a piece of a distributed volume (vtkBVHVolumeLatticeFS.glsl:
 * declarations after //VTK::Termination::Dec, the call first after
 * //VTK::Shading::Init, i.e. before the skipping code's ray start).
 */
#ifndef vtkBVHVolumeShaderPass_h
#define vtkBVHVolumeShaderPass_h

#include "vtkOpenGLRenderPass.h"

class vtkBVHVolumeMapper;
class vtkVolume;

class vtkBVHVolumeShaderPass : public vtkOpenGLRenderPass
{
public:
  static vtkBVHVolumeShaderPass* New();
  vtkTypeMacro(vtkBVHVolumeShaderPass, vtkOpenGLRenderPass);

  /// The mapper this pass serves; nullptr makes the pass inert.
  void SetOwner(vtkBVHVolumeMapper* mapper) { this->Owner = mapper; }

  /// Places the pass in the volume's property keys (appending, never
  /// replacing other passes) and draws as many buffers as the others do.
  void AttachTo(vtkVolume* volume);

  /// Whether the current context's GL_RENDERER is a software rasteriser
  /// (llvmpipe, softpipe, SWR), which runs masked code on every step.
  /// The environment variable BVHV_GL_CLASS=hardware|software overrides the
  /// answer (a test probe for the per-renderer defaults).
  static bool IsSoftwareGL();

  /// Shader variant; a change makes the mapper rebuild its shader.
  /// inLoopRequery: collect more intervals inside the sample loop when a
  /// ray's list runs out (hardware GL) or take the remaining samples (software GL).
  void Configure(bool skipping, bool isosurface, int diagnosticMode, bool diagnosticCounts,
    bool inLoopRequery, int intervalsPerQuery = 16);
  bool GetSkipping() const { return this->Skipping; }

  /// Whole-volume sample lattice on a piece (vtkBVHVolumeLatticeFS.glsl),
  /// independent of skipping; a change makes the mapper rebuild its shader.
  void SetLattice(bool lattice)
  {
    if (lattice != this->Lattice)
    {
      this->Lattice = lattice;
      this->ShaderStage.Modified();
    }
  }
  bool GetLattice() const { return this->Lattice; }

  /// Jumps by repeated additions (bit-identical positions) or one multiply-add.
  void SetExactPositions(bool exact)
  {
    if (exact != this->ExactPositions)
    {
      this->ExactPositions = exact;
      this->ShaderStage.Modified();
    }
  }

  /// The node texture's layout (BVH_NODE_LAYOUT, vtkBVHVolumeQueryFS.glsl).
  void SetNodeLayout(int layout)
  {
    if (layout != this->NodeLayout)
    {
      this->NodeLayout = layout;
      this->ShaderStage.Modified();
    }
  }

  /// The mapper's GL is a software rasteriser (its cached IsSoftwareGL()):
  /// the jump coding's default follows it, as InLoopRequery's does.
  void SetSoftwareGL(bool software)
  {
    if (software != this->SoftwareGL)
    {
      this->SoftwareGL = software;
      this->ShaderStage.Modified();
    }
  }

  /// Rays walk the BVH in a vtkRectilinearGrid's dataset coordinates, with
  /// node bounds already mapped there (BVH_RECTILINEAR, vtkBVHVolumeRectilinear.h).
  void SetRectilinear(bool rectilinear)
  {
    if (rectilinear != this->Rectilinear)
    {
      this->Rectilinear = rectilinear;
      this->ShaderStage.Modified();
    }
  }

  /// Rays first read the screen coverage of the BVH's leaves
  /// (Module/ScreenCoverage.h; BVH_COVERAGE): a ray in a cell no leaf covers
  /// walks nothing.
  void SetCoverage(bool coverage)
  {
    if (coverage != this->Coverage)
    {
      this->Coverage = coverage;
      this->ShaderStage.Modified();
    }
  }
  bool GetCoverage() const { return this->Coverage; }

  /// The exact-jump coding of the last built skipping shader (BVH_JUMP_MODE:
  /// 0 additions one by one, 3 whole-binade runs, 4 at most one run per
  /// jump and the rest one by one; 1, 2 probes).
  int GetJumpMode() const { return this->JumpMode; }

  /// True if the last built shader held every insertion point; false means
  /// the stock template changed and skipping had to stay out.
  bool GetLastInjectionOk() const { return this->LastInjectionOk; }
  /// Same for the lattice's insertion points.
  bool GetLastLatticeOk() const { return this->LastLatticeOk; }
  /// How many skipping shaders this pass has built into, and how many times
  /// VTK has asked it for uniforms (only with a program that compiled and
  /// linked): a build with no uniform call after it is a shader that failed.
  unsigned long GetSkippingBuildCount() const { return this->SkippingBuilds; }
  unsigned long GetParameterCount() const { return this->ParameterCalls; }

  void Render(const vtkRenderState*) override {}
  bool PreReplaceShaderValues(std::string& vertexShader, std::string& geometryShader,
    std::string& fragmentShader, vtkAbstractMapper* mapper, vtkProp* prop) override;
  bool PostReplaceShaderValues(std::string& vertexShader, std::string& geometryShader,
    std::string& fragmentShader, vtkAbstractMapper* mapper, vtkProp* prop) override;
  bool SetShaderParameters(vtkShaderProgram* program, vtkAbstractMapper* mapper, vtkProp* prop,
    vtkOpenGLVertexArrayObject* vao = nullptr) override;
  vtkMTimeType GetShaderStageMTime() override { return this->ShaderStage.GetMTime(); }

protected:
  vtkBVHVolumeShaderPass() = default;
  ~vtkBVHVolumeShaderPass() override = default;

private:
  vtkBVHVolumeShaderPass(const vtkBVHVolumeShaderPass&) = delete;
  void operator=(const vtkBVHVolumeShaderPass&) = delete;

  bool Acts(vtkAbstractMapper* mapper) const;

  vtkBVHVolumeMapper* Owner = nullptr;
  bool Skipping = false;
  bool Lattice = false;
  bool Isosurface = false;
  int DiagnosticMode = 0;
  bool DiagnosticCounts = false;
  bool InLoopRequery = true;
  bool ExactPositions = true;
  int IntervalsPerQuery = 16;
  bool LastInjectionOk = true;
  bool LastLatticeOk = true;
  // The exact-jump coding of the shader being built (vtkBVHVolumeShaderPass.cxx jumpMode).
  int JumpMode = 0;
  bool NextInLoop = false; // probe BVHV_NEXT_IN_LOOP (vtkBVHVolumeShaderPass.cxx)
  int NodeLayout = 0;
  bool Rectilinear = false;
  bool Coverage = false;
  bool SoftwareGL = false;
  unsigned long SkippingBuilds = 0;
  unsigned long ParameterCalls = 0;
  vtkTimeStamp ShaderStage;
};

#endif
