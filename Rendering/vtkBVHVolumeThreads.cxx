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
    // vtkSMPTools' STDThread and OpenMP backends end the process when an
    // exception leaves a chunk on a worker thread: the chunks run through
    // a ChunkFailure, as threadParallelFor()'s do.
    ChunkFailure failure;
    vtkSMPTools::For(0, static_cast<vtkIdType>(n),
      static_cast<vtkIdType>(std::max<std::size_t>(grain, 1)),
      [&](vtkIdType begin, vtkIdType end) {
        failure.run(body, static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
      });
    failure.rethrow();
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
  const int threads = vtkSMPTools::GetEstimatedNumberOfThreads();
  return "vtkSMPTools (" + smp + ", " + std::to_string(threads) +
    (threads == 1 ? " thread)" : " threads)");
}

} // namespace rendering
} // namespace bvhv
