"""BVHVolume: VTK's GPU volume ray caster with lossless BVH empty-space skipping.

    import vtk                # or the vtkmodules you need
    import bvhvolume
    mapper = bvhvolume.vtkBVHVolumeMapper()
"""
# The base classes' wrappers must be loaded before ours.
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

from .vtkBVHVolumeRendering import vtkBVHVolumeMapper  # noqa: F401

__all__ = ["vtkBVHVolumeMapper"]
