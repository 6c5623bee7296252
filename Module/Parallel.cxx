// SPDX-License-Identifier: BSD-3-Clause
#include "Parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace bvhv
{

ParallelFor serialFor()
{
  return [](std::size_t n, std::size_t grain, const RangeBody& body) {
    grain = std::max<std::size_t>(grain, 1);
    for (std::size_t b = 0; b < n; b += grain)
    {
      body(b, std::min(n, b + grain));
    }
  };
}

ParallelFor threadParallelFor(unsigned threads)
{
  if (threads == 0)
  {
    threads = std::max(1u, std::thread::hardware_concurrency());
  }
  return [threads](std::size_t n, std::size_t grain, const RangeBody& body) {
    grain = std::max<std::size_t>(grain, 1);
    const std::size_t chunks = (n + grain - 1) / grain;
    const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(threads, chunks));
    if (workers <= 1)
    {
      serialFor()(n, grain, body);
      return;
    }
    // Chunks are handed out dynamically so uneven regions balance. The
    // first exception a chunk throws stops the handing out and is rethrown
    // on the calling thread once every worker has joined.
    std::atomic<std::size_t> next{ 0 };
    ChunkFailure failure;
    auto work = [&]() {
      for (std::size_t c = next++; c < chunks; c = next++)
      {
        const std::size_t b = c * grain;
        if (!failure.run(body, b, std::min(n, b + grain)))
        {
          next = chunks;
        }
      }
    };
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (unsigned t = 1; t < workers; ++t)
    {
      pool.emplace_back(work);
    }
    work();
    for (auto& t : pool)
    {
      t.join();
    }
    failure.rethrow();
  };
}

} // namespace bvhv
