// SPDX-License-Identifier: BSD-3-Clause
// The mapper's Threading setting (vtkBVHVolumeThreads.h): its loop runs on
// several threads where vtkSMPTools is Sequential (THREADING_AUTO) and on
// vtkSMPTools otherwise, looked up at every call.
#include "vtkBVHVolumeMapper.h"
#include "vtkBVHVolumeThreads.h"

#include <vtkSMPTools.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

namespace
{

/// The threads one loop over 64 chunks of 2 ms each ran on.
std::size_t threadsUsed(const bvhv::ParallelFor& loop)
{
  std::set<std::thread::id> ids;
  std::mutex mutex;
  loop(64, 1, [&](std::size_t, std::size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::lock_guard<std::mutex> lock(mutex);
    ids.insert(std::this_thread::get_id());
  });
  return ids.size();
}

} // namespace

TEST(Threading, AutoUsesOwnThreadsWhereVTKSMPIsSequential)
{
  if (std::thread::hardware_concurrency() < 2)
  {
    GTEST_SKIP() << "one hardware thread";
  }
  const std::string before = vtkSMPTools::GetBackend();
  int mode = vtkBVHVolumeMapper::THREADING_AUTO;
  const bvhv::ParallelFor loop = bvhv::rendering::mapperParallelFor(&mode);
  vtkSMPTools::SetBackend("Sequential");
  ASSERT_STREQ(vtkSMPTools::GetBackend(), "Sequential");
  EXPECT_GT(threadsUsed(loop), 1u);
  EXPECT_EQ(bvhv::rendering::threadingDescription(mode).rfind("own std::thread loop", 0), 0u);
  // The mode is read at every call.
  mode = vtkBVHVolumeMapper::THREADING_VTK_SMP;
  EXPECT_EQ(threadsUsed(loop), 1u);
  EXPECT_EQ(bvhv::rendering::threadingDescription(mode).rfind("vtkSMPTools (Sequential", 0), 0u);
  // A parallel backend is used as it is, in both modes.
  vtkSMPTools::SetBackend("STDThread");
  if (std::string(vtkSMPTools::GetBackend()) == "STDThread")
  {
    for (int m : { vtkBVHVolumeMapper::THREADING_AUTO, vtkBVHVolumeMapper::THREADING_VTK_SMP })
    {
      mode = m;
      EXPECT_GT(threadsUsed(loop), 1u);
      EXPECT_EQ(bvhv::rendering::threadingDescription(mode).rfind("vtkSMPTools (STDThread", 0), 0u);
    }
  }
  vtkSMPTools::SetBackend(before.c_str());
}

// A chunk that throws ends the loop with that exception on the calling
// thread, on every backend and in both modes; the process lives on (an
// exception escaping a worker thread of vtkSMPTools' STDThread or OpenMP
// backend would end it). Chunks not yet started when it is caught may be
// skipped; the loop then returns without running the rest.
TEST(Threading, AChunkExceptionReachesTheCaller)
{
  const std::string before = vtkSMPTools::GetBackend();
  int mode = vtkBVHVolumeMapper::THREADING_AUTO;
  const bvhv::ParallelFor loop = bvhv::rendering::mapperParallelFor(&mode);
  for (const char* backend : { "Sequential", "STDThread", "TBB" })
  {
    vtkSMPTools::SetBackend(backend);
    if (std::string(vtkSMPTools::GetBackend()) != backend)
    {
      continue; // not built into this VTK
    }
    std::cout << "backend " << backend << "\n";
    for (int m : { vtkBVHVolumeMapper::THREADING_AUTO, vtkBVHVolumeMapper::THREADING_VTK_SMP })
    {
      mode = m;
      std::atomic<int> ran{ 0 };
      try
      {
        loop(64, 1, [&](std::size_t begin, std::size_t) {
          ++ran;
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
          if (begin == 5)
          {
            throw std::runtime_error("chunk 5");
          }
        });
        ADD_FAILURE() << backend << " mode " << m << ": no exception reached the caller";
      }
      catch (const std::runtime_error& e)
      {
        EXPECT_STREQ(e.what(), "chunk 5") << backend << " mode " << m;
      }
      EXPECT_GE(ran.load(), 1) << backend << " mode " << m;
      // The loop still works after a failure.
      std::atomic<std::size_t> sum{ 0 };
      loop(100, 7, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
        {
          sum += i;
        }
      });
      EXPECT_EQ(sum.load(), 4950u) << backend << " mode " << m;
    }
  }
  vtkSMPTools::SetBackend(before.c_str());
}
