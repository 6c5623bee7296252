// SPDX-License-Identifier: BSD-3-Clause
/// @file TestVolumes.h
/// @brief The real volumes of shared/DATA.md, read with VTK, as core inputs.
#pragma once

#include "VolumeView.h"

#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

class vtkImageData;

namespace bvhv::test
{

/// A volume that owns its voxels.
struct OwnedVolume
{
  std::string name;
  std::vector<std::uint8_t> bytes;
  VolumeView view;
  glm::dvec3 spacing{ 1.0 };
  double scalarMin = 0.0;
  double scalarMax = 0.0;
};

/// Names known to loadVolume(): "ch2", "ch2better", "aal", "inia19", "mni152",
/// "frog", "lung1", "lung2", "cthead", "stent".
const std::vector<std::string>& realVolumeNames();

/// Path of a named volume under BVHV_DATA_DIR.
std::string volumePath(const std::string& name);

/// Reads a named volume (or a path to .nii/.nii.gz/.nrrd/.mha/.mhd/.vti).
/// Throws std::runtime_error with a hint to run scripts/setup.sh when missing.
OwnedVolume loadVolume(const std::string& nameOrPath);

/// The same volume as VTK image data (for rendering tests).
vtkSmartPointer<vtkImageData> readImage(const std::string& nameOrPath);

} // namespace bvhv::test
