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

#include <cstddef>
#include <functional>

namespace bvhv
{

/// Body of a parallel loop: processes the half-open index range [begin, end).
using RangeBody = std::function<void(std::size_t begin, std::size_t end)>;

/// Runs `body` over [0, n) in chunks of about `grain` indices, possibly
/// concurrently. Chunks never overlap; the call returns when all are done.
using ParallelFor = std::function<void(std::size_t n, std::size_t grain, const RangeBody& body)>;

/// Runs every chunk on the calling thread, in order.
ParallelFor serialFor();

/// std::thread based loop using `threads` workers (0 = hardware concurrency).
/// An exception thrown by a chunk stops the loop (chunks not yet started do
/// not run) and is rethrown by the call, after every worker has joined.
ParallelFor threadParallelFor(unsigned threads = 0);

} // namespace bvhv
