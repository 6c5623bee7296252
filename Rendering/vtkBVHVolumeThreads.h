// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkBVHVolumeThreads.h
 * @brief What runs the mapper's CPU passes: vtkSMPTools or the core's own threads (internal).
 *
 * The region grid, activity, clustering, BVH build and the cost model's
 * counts are parallel loops (Module/Parallel.h). VTK's own builds default to
 * the Sequential vtkSMPTools backend (Debian's VTK 9.1, ParaView 5.11's
 * VTK 9.2, VTK's Python wheels), where every vtkSMPTools::For runs on one
 * thread, so the mapper's TF-edit rebuild would too. With THREADING_AUTO
 * the loops run on vtkSMPTools whenever its backend is a parallel one
 * (STDThread, TBB, OpenMP: the user's or the build's choice, and its thread
 * count) and on the core's std::thread loop otherwise; THREADING_VTK_SMP
 * always runs them on vtkSMPTools. The backend is looked up at every loop,
 * so vtkSMPTools::SetBackend takes effect at the next pass. The results are
 * the same either way (every pass is deterministic in its chunking).
 */
#ifndef vtkBVHVolumeThreads_h
#define vtkBVHVolumeThreads_h

#include "Parallel.h" // for bvhv::ParallelFor

#include <string>

namespace bvhv
{
namespace rendering
{

/// The mapper's parallel loop; reads `*threading` (a
/// vtkBVHVolumeMapper::ThreadingModes value) at every call.
ParallelFor mapperParallelFor(const int* threading);

/// What `mapperParallelFor(&threading)` runs on now, e.g. "vtkSMPTools
/// (STDThread, 16 threads)" or "own std::thread loop (16 threads;
/// vtkSMPTools is Sequential)".
std::string threadingDescription(int threading);

} // namespace rendering
} // namespace bvhv

#endif
