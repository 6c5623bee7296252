// SPDX-License-Identifier: BSD-3-Clause
/// @file Parallel.h
/// @brief The one seam through which the VTK-free core runs parallel loops.
///
/// The core never creates VTK objects, so it cannot call vtkSMPTools itself.
/// Every multi-threaded pass takes a `ParallelFor`; the Rendering module hands
/// in one built on vtkSMPTools (or on `threadParallelFor()` where vtkSMPTools
/// is sequential: vtkBVHVolumeMapper::Threading), tests and benchmarks use
/// `threadParallelFor()`.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>

namespace bvhv
{

/// Body of a parallel loop: processes the half-open index range [begin, end).
using RangeBody = std::function<void(std::size_t begin, std::size_t end)>;

/// Runs `body` over [0, n) in chunks of about `grain` indices, possibly
/// concurrently. Chunks never overlap; the call returns when all are done.
using ParallelFor = std::function<void(std::size_t n, std::size_t grain, const RangeBody& body)>;

/// The first exception a loop's chunks throw, on whatever thread, kept for
/// the calling thread: an exception escaping a worker thread would end the
/// process. The threaded loops (threadParallelFor, the mapper's vtkSMPTools
/// loop) run their chunks through one of these.
class ChunkFailure
{
public:
  /// Runs body(begin, end) unless a chunk has already failed; catches and
  /// keeps the first exception. Returns false once any chunk has failed.
  bool run(const RangeBody& body, std::size_t begin, std::size_t end) noexcept
  {
    if (this->Failed)
    {
      return false;
    }
    try
    {
      body(begin, end);
    }
    catch (...)
    {
      const std::lock_guard<std::mutex> lock(this->Mutex);
      if (!this->First)
      {
        this->First = std::current_exception();
      }
      this->Failed = true;
    }
    return !this->Failed;
  }
  /// Rethrows the kept exception, if any (call after every chunk is done).
  void rethrow() const
  {
    if (this->First)
    {
      std::rethrow_exception(this->First);
    }
  }

private:
  std::atomic<bool> Failed{ false };
  std::exception_ptr First;
  std::mutex Mutex;
};

/// Runs every chunk on the calling thread, in order.
ParallelFor serialFor();

/// std::thread based loop using `threads` workers (0 = hardware concurrency).
/// An exception thrown by a chunk stops the loop (chunks not yet started do
/// not run) and is rethrown by the call, after every worker has joined.
ParallelFor threadParallelFor(unsigned threads = 0);

} // namespace bvhv
