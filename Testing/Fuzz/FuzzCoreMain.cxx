// SPDX-License-Identifier: BSD-3-Clause
// The plain driver of FuzzCore.cxx (no libFuzzer needed: GCC, the sanitizer
// build, CTest):
//   FuzzCoreMain [cases] [--seed S] [--max-len L]   N pseudo-random inputs
//   FuzzCoreMain FILE...                            replay inputs (e.g. a
//                                                   libFuzzer crash-* file)
// Inputs are byte strings of 0..L bytes (default 256) from a fixed-seed
// mt19937_64, so a run is reproducible. A failing input is written to
// fuzzcore-failure-<case>.bin (replay it with either driver); the run stops
// after 5 failures. Prints "FuzzCore: N cases, F failures" and the time.
#include "FuzzInvariants.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace
{

bool runOne(const std::vector<std::uint8_t>& in, const std::string& name, bvhv::fuzz::CaseStats& sum)
{
  try
  {
    const bvhv::fuzz::CaseStats s = bvhv::fuzz::runCase(in.data(), in.size());
    sum.regions += s.regions;
    sum.active += s.active;
    sum.boxes += s.boxes;
    sum.rays += s.rays;
    return true;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "FuzzCore: case %s FAILED\n%s\n", name.c_str(), e.what());
    return false;
  }
}

} // namespace

int main(int argc, char** argv)
{
  long cases = 1000;
  unsigned long long seed = 20261214;
  std::size_t maxLen = 256;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--max-len" && i + 1 < argc)
      maxLen = std::strtoul(argv[++i], nullptr, 10);
    else if (!a.empty() && a.find_first_not_of("0123456789") == std::string::npos)
      cases = std::strtol(a.c_str(), nullptr, 10);
    else
      files.push_back(a);
  }

  const auto t0 = std::chrono::steady_clock::now();
  bvhv::fuzz::CaseStats sum;
  long ran = 0, failures = 0;
  if (!files.empty())
  {
    for (const std::string& f : files)
    {
      std::ifstream in(f, std::ios::binary);
      if (!in)
      {
        std::fprintf(stderr, "FuzzCore: cannot read %s\n", f.c_str());
        return 2;
      }
      const std::vector<std::uint8_t> bytes(
        (std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      ++ran;
      failures += !runOne(bytes, f, sum);
    }
  }
  else
  {
    std::mt19937_64 rng(seed);
    for (long c = 0; c < cases && failures < 5; ++c)
    {
      std::vector<std::uint8_t> bytes(rng() % (maxLen + 1));
      for (std::uint8_t& b : bytes)
        b = static_cast<std::uint8_t>(rng() >> 56);
      ++ran;
      if (!runOne(bytes, std::to_string(c), sum))
      {
        ++failures;
        const std::string name = "fuzzcore-failure-" + std::to_string(c) + ".bin";
        std::ofstream(name, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        std::fprintf(stderr, "FuzzCore: input written to %s\n", name.c_str());
      }
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("FuzzCore: %ld cases, %ld failures in %.1f s (%.0f cases/s; seed %llu; "
              "%zu regions, %zu active, %zu boxes, %zu rays in all)\n",
    ran, failures, s, s > 0 ? ran / s : 0.0, seed, sum.regions, sum.active, sum.boxes, sum.rays);
  return failures ? 1 : 0;
}
