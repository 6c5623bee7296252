// SPDX-License-Identifier: BSD-3-Clause
#include "TestVolumes.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkType.h>
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

namespace bvhv::test
{

namespace
{

const std::map<std::string, std::string>& fileNames()
{
  static const std::map<std::string, std::string> names = {
    { "ch2", "ch2.nii.gz" },
    { "ch2better", "ch2better.nii.gz" },
    { "aal", "aal.nii.gz" },
    { "inia19", "inia19-t1-brain.nii.gz" },
    { "mni152", "mni152_2009a.nii.gz" },
    { "frog", "frog.mha" },
    { "lung1", "lung1_image.nrrd" },
    { "lung2", "lung2_image.nrrd" },
    { "cthead", "cthead.mha" },
    { "stent", "stent.mha" },
  };
  return names;
}

bool endsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

ScalarType toScalarType(int vtkType)
{
  switch (vtkType)
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return ScalarType::Int8;
    case VTK_UNSIGNED_CHAR:
      return ScalarType::UInt8;
    case VTK_SHORT:
      return ScalarType::Int16;
    case VTK_UNSIGNED_SHORT:
      return ScalarType::UInt16;
    case VTK_INT:
      return ScalarType::Int32;
    case VTK_UNSIGNED_INT:
      return ScalarType::UInt32;
    case VTK_FLOAT:
      return ScalarType::Float32;
    case VTK_DOUBLE:
      return ScalarType::Float64;
    default:
      throw std::runtime_error("unsupported VTK scalar type " + std::to_string(vtkType));
  }
}

vtkSmartPointer<vtkImageData> readImagePath(const std::string& path)
{
  if (!std::ifstream(path).good())
  {
    throw std::runtime_error(
      "missing volume " + path + " (install the data with scripts/setup.sh)");
  }
  vtkSmartPointer<vtkAlgorithm> reader;
  if (endsWith(path, ".nii") || endsWith(path, ".nii.gz"))
  {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (endsWith(path, ".nrrd") || endsWith(path, ".nhdr"))
  {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (endsWith(path, ".mha") || endsWith(path, ".mhd"))
  {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (endsWith(path, ".vti"))
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else
  {
    throw std::runtime_error("no reader for " + path);
  }
  reader->Update();
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image || !image->GetPointData()->GetScalars())
  {
    throw std::runtime_error("could not read scalars from " + path);
  }
  return image;
}

} // namespace

const std::vector<std::string>& realVolumeNames()
{
  static const std::vector<std::string> names = { "ch2", "ch2better", "aal", "inia19", "mni152",
    "frog", "lung1", "lung2", "cthead", "stent" };
  return names;
}

std::string volumePath(const std::string& name)
{
  auto it = fileNames().find(name);
  if (it == fileNames().end())
  {
    return name; // a path
  }
  return std::string(BVHV_DATA_DIR) + "/" + it->second;
}

OwnedVolume loadVolume(const std::string& nameOrPath)
{
  const std::string path = volumePath(nameOrPath);
  vtkSmartPointer<vtkImageData> image = readImagePath(path);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  OwnedVolume v;
  v.name = nameOrPath;
  int dims[3];
  image->GetDimensions(dims);
  double spacing[3];
  image->GetSpacing(spacing);
  v.spacing = glm::dvec3(spacing[0], spacing[1], spacing[2]);
  v.view.dims = glm::ivec3(dims[0], dims[1], dims[2]);
  v.view.components = scalars->GetNumberOfComponents();
  v.view.type = toScalarType(scalars->GetDataType());
  const std::size_t bytes = v.view.voxelCount() * v.view.components * scalarSize(v.view.type);
  v.bytes.resize(bytes);
  std::memcpy(v.bytes.data(), scalars->GetVoidPointer(0), bytes);
  v.view.data = v.bytes.data();
  double range[2];
  scalars->GetRange(range, 0);
  v.scalarMin = range[0];
  v.scalarMax = range[1];
  return v;
}

vtkSmartPointer<vtkImageData> readImage(const std::string& nameOrPath)
{
  return readImagePath(volumePath(nameOrPath));
}

} // namespace bvhv::test
