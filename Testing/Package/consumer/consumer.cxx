// SPDX-License-Identifier: BSD-3-Clause
#include <vtkBVHVolumeMapper.h>
#include <vtkBVHVolumeObjectFactory.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkSmartVolumeMapper.h>

#include <cstdio>

int main()
{
  vtkNew<vtkBVHVolumeMapper> mapper;
  std::printf("%s from an installed BVHVolume, skipping %s\n", mapper->GetClassName(),
    mapper->GetEmptySpaceSkipping() ? "on" : "off");
  if (!mapper->IsA("vtkOpenGLGPUVolumeRayCastMapper"))
  {
    return 1;
  }
  // The opt-in override: the GPU mappers of a vtkSmartVolumeMapper become ours.
  vtkBVHVolumeObjectFactory::InstallOverride();
  vtkNew<vtkSmartVolumeMapper> smart;
  const int made = vtkBVHVolumeObjectFactory::GetNumberOfMappers();
  vtkBVHVolumeObjectFactory::RemoveOverride();
  auto stock = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::Take(vtkGPUVolumeRayCastMapper::New());
  std::printf("override: vtkSmartVolumeMapper made %d vtkBVHVolumeMapper; removed: %s\n", made,
    stock->GetClassName());
  return made == 2 && !stock->IsA("vtkBVHVolumeMapper") ? 0 : 1;
}
