// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeRectilinear.h"

#include "vtkDataArray.h"
#include "vtkMatrix4x4.h"
#include "vtkRectilinearGrid.h"
#include "vtkVolume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace bvhv
{
namespace rendering
{

std::string rectilinearAxes(
  vtkRectilinearGrid* grid, vtkVolume* vol, int cellFlag, AxisCoordinates& out)
{
  if (cellFlag)
  {
    // The stock lookup divides by the point count along each axis, also for
    // a cell texture: its sample positions are not the cells' own.
    return "cell scalars on a vtkRectilinearGrid are not covered";
  }
  vtkMatrix4x4* m = vol->GetMatrix();
  if (m->GetElement(3, 0) != 0.0 || m->GetElement(3, 1) != 0.0 || m->GetElement(3, 2) != 0.0 ||
    m->GetElement(3, 3) != 1.0)
  {
    return "a projective vtkVolume matrix on a vtkRectilinearGrid is not covered";
  }
  int dims[3];
  grid->GetDimensions(dims);
  vtkDataArray* coords[3] = { grid->GetXCoordinates(), grid->GetYCoordinates(),
    grid->GetZCoordinates() };
  for (int a = 0; a < 3; ++a)
  {
    if (!coords[a] || coords[a]->GetNumberOfTuples() != dims[a] || dims[a] < 1)
    {
      return "the vtkRectilinearGrid's coordinates do not match its dimensions";
    }
    if (dims[a] > 65536)
    {
      return "more than 65536 coordinates on an axis are not covered"; // the shader's 16 halvings
    }
    std::vector<double>& c = out.axis[a];
    c.resize(static_cast<std::size_t>(dims[a]));
    for (int i = 0; i < dims[a]; ++i)
    {
      c[static_cast<std::size_t>(i)] = coords[a]->GetComponent(i, 0);
      if (!std::isfinite(c[static_cast<std::size_t>(i)]) ||
        (i > 0 && !(c[static_cast<std::size_t>(i)] > c[static_cast<std::size_t>(i - 1)])))
      {
        return "vtkRectilinearGrid coordinates that do not strictly increase are not covered";
      }
    }
  }
  return std::string();
}

namespace
{
std::uint32_t bits(float f)
{
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// The float at or below (down) or at or above (!down) x.
float roundedOut(double x, bool down)
{
  float f = static_cast<float>(x);
  if (down && static_cast<double>(f) > x)
  {
    f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  }
  if (!down && static_cast<double>(f) < x)
  {
    f = std::nextafter(f, std::numeric_limits<float>::infinity());
  }
  return f;
}
} // namespace

void mapNodeBounds(const AxisCoordinates& axes, std::vector<GpuBvhNode>& nodes)
{
  for (GpuBvhNode& n : nodes)
  {
    for (int a = 0; a < 3; ++a)
    {
      const std::vector<double>& c = axes.axis[a];
      const std::int64_t last = static_cast<std::int64_t>(c.size()) - 1;
      const std::int64_t lo = n.lo[a];
      const std::int64_t hi = n.hi[a];
      // One voxel out on each interior face (the file comment of the header).
      const float l = lo <= 0 ? -kRectilinearOutside
                              : roundedOut(c[static_cast<std::size_t>(std::min(lo, last + 1) - 1)], true);
      const float h = hi >= last ? kRectilinearOutside
                                 : roundedOut(c[static_cast<std::size_t>(hi + 1)], false);
      n.lo[a] = bits(l);
      n.hi[a] = bits(h);
    }
  }
}

} // namespace rendering
} // namespace bvhv
