// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBVHVolumeThreads.h"

#include "vtkBVHVolumeMapper.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cstring>
#include <thread>

namespace bvhv
{
namespace rendering
{
namespace
{

bool smpIsSequential()
{
  const char* backend = vtkSMPTools::GetBackend();
  return !backend || std::strcmp(backend, "Sequential") == 0;
}

bool useOwnThreads(int threading)
{
  return threading == vtkBVHVolumeMapper::THREADING_AUTO && smpIsSequential();
}

unsigned ownThreadCount()
{
  return std::max(1u, std::thread::hardware_concurrency());
}

} // namespace

ParallelFor mapperParallelFor(const int* threading)
{
  return [threading](std::size_t n, std::size_t grain, const RangeBody& body) {
    if (useOwnThreads(*threading))
    {
      static const ParallelFor own = threadParallelFor(ownThreadCount());
      own(n, grain, body);
      return;
    }
    vtkSMPTools::For(0, static_cast<vtkIdType>(n),
      static_cast<vtkIdType>(std::max<std::size_t>(grain, 1)),
      [&body](vtkIdType begin, vtkIdType end) {
        body(static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
      });
  };
}

std::string threadingDescription(int threading)
{
  const char* backend = vtkSMPTools::GetBackend();
  const std::string smp = backend ? backend : "unknown";
  if (useOwnThreads(threading))
  {
    return "own std::thread loop (" + std::to_string(ownThreadCount()) +
      " threads; vtkSMPTools is " + smp + ")";
  }
  return "vtkSMPTools (" + smp + ", " +
    std::to_string(vtkSMPTools::GetEstimatedNumberOfThreads()) + " threads)";
}

} // namespace rendering
} // namespace bvhv
