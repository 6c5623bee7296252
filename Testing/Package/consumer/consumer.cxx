// SPDX-License-Identifier: BSD-3-Clause
#include <vtkBVHVolumeMapper.h>
#include <vtkNew.h>

#include <cstdio>

int main()
{
  vtkNew<vtkBVHVolumeMapper> mapper;
  std::printf("%s from an installed BVHVolume, skipping %s\n", mapper->GetClassName(),
    mapper->GetEmptySpaceSkipping() ? "on" : "off");
  return mapper->IsA("vtkOpenGLGPUVolumeRayCastMapper") ? 0 : 1;
}
