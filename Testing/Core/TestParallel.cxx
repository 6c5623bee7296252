// SPDX-License-Identifier: BSD-3-Clause
// The core's parallel loops: every index exactly once, and a chunk's
// exception reaches the caller instead of ending the process.
#include "Parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace
{

void expectEveryIndexOnce(const bvhv::ParallelFor& parallel, std::size_t n, std::size_t grain)
{
  std::vector<std::atomic<int>> hits(n);
  parallel(n, grain, [&](std::size_t begin, std::size_t end) {
    ASSERT_LE(begin, end);
    ASSERT_LE(end, n);
    EXPECT_LE(end - begin, std::max<std::size_t>(grain, 1));
    for (std::size_t i = begin; i < end; ++i)
    {
      ++hits[i];
    }
  });
  for (std::size_t i = 0; i < n; ++i)
  {
    ASSERT_EQ(hits[i].load(), 1) << "index " << i << " of " << n << ", grain " << grain;
  }
}

} // namespace

TEST(Parallel, EveryIndexOnce)
{
  for (unsigned threads : { 1u, 2u, 3u, 8u })
  {
    for (std::size_t n : { 0u, 1u, 7u, 64u, 1000u })
    {
      for (std::size_t grain : { 0u, 1u, 3u, 64u, 5000u })
      {
        expectEveryIndexOnce(bvhv::threadParallelFor(threads), n, grain);
        expectEveryIndexOnce(bvhv::serialFor(), n, grain);
      }
    }
  }
}

TEST(Parallel, ChunkExceptionReachesTheCaller)
{
  for (unsigned threads : { 1u, 2u, 4u })
  {
    std::atomic<int> chunksRun{ 0 };
    const auto parallel = bvhv::threadParallelFor(threads);
    EXPECT_THROW(parallel(1000, 1,
                   [&](std::size_t begin, std::size_t) {
                     ++chunksRun;
                     if (begin == 10)
                     {
                       throw std::runtime_error("chunk 10");
                     }
                   }),
      std::runtime_error);
    // One thread runs the chunks in order and stops at the failure (with
    // more, how many others ran first depends on the scheduler).
    if (threads == 1)
    {
      EXPECT_EQ(chunksRun.load(), 11);
    }
    // The loop is usable again afterwards.
    expectEveryIndexOnce(parallel, 100, 7);
  }
}
