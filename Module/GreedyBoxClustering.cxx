// SPDX-License-Identifier: BSD-3-Clause
/// Our clustering: greedy boxes of any aspect over bit rows.
#include "Clustering.h"

#include <algorithm>
#include <cstdint>

namespace bvhv
{

namespace
{

/// Region flags as bit rows: row (y, z) holds x in words of 64.
class BitRows
{
public:
  BitRows(glm::ivec3 n)
    : N(n)
    , W((n.x + 63) / 64)
    , Bits(static_cast<std::size_t>(W) * n.y * n.z, 0)
  {
  }

  std::uint64_t* row(int y, int z)
  {
    return &this->Bits[(static_cast<std::size_t>(z) * this->N.y + y) * this->W];
  }
  int words() const { return this->W; }

  /// Mask of bits [b, e) inside word w, for e > b.
  static std::uint64_t span(int w, int b, int e)
  {
    const int lo = std::max(b - w * 64, 0);
    const int hi = std::min(e - w * 64, 64);
    if (hi <= lo)
    {
      return 0;
    }
    const std::uint64_t upper = hi == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << hi) - 1;
    return upper & ~((std::uint64_t(1) << lo) - 1);
  }

  /// Are bits [x0, x1) of the row all set?
  static bool allSet(const std::uint64_t* row, int x0, int x1)
  {
    for (int w = x0 >> 6; w <= (x1 - 1) >> 6; ++w)
    {
      const std::uint64_t m = span(w, x0, x1);
      if ((row[w] & m) != m)
      {
        return false;
      }
    }
    return true;
  }

  static int count(const std::uint64_t* row, int x0, int x1)
  {
    int c = 0;
    for (int w = x0 >> 6; w <= (x1 - 1) >> 6; ++w)
    {
      c += __builtin_popcountll(row[w] & span(w, x0, x1));
    }
    return c;
  }

  static void clear(std::uint64_t* row, int x0, int x1)
  {
    for (int w = x0 >> 6; w <= (x1 - 1) >> 6; ++w)
    {
      row[w] &= ~span(w, x0, x1);
    }
  }

  /// End of the run of set bits starting at x (x set), at most n.
  static int runEnd(const std::uint64_t* row, int x, int n)
  {
    int w = x >> 6;
    std::uint64_t inv = ~row[w] & ~((std::uint64_t(1) << (x & 63)) - 1);
    while (inv == 0)
    {
      if (++w * 64 >= n)
      {
        return n;
      }
      inv = ~row[w];
    }
    return std::min(n, w * 64 + __builtin_ctzll(inv));
  }

private:
  glm::ivec3 N;
  int W;
  std::vector<std::uint64_t> Bits;
};

/// Region layers (z) per slab: boxes are at most this deep, slabs are
/// clustered in parallel.
constexpr int kSlabLayers = 32;

/// Greedy boxes of the slab of region layers [zBegin, zEnd): boxes never
/// leave it, so slabs are independent.
std::vector<RegionBox> clusterSlab(const ActivityMask& mask, double maxEmptyFraction, int zBegin,
  int zEnd, BitRows& avail, BitRows& active, BitRows& open)
{
  const glm::ivec3 n = mask.counts();
  const bool partial = maxEmptyFraction > 0.0;
  for (int z = zBegin; z < zEnd; ++z)
  {
    for (int y = 0; y < n.y; ++y)
    {
      std::uint64_t* a = avail.row(y, z);
      // Copy the row's n.x bits, which start at any bit of the mask's words.
      const std::size_t base = mask.index(glm::ivec3(0, y, z));
      const std::vector<std::uint64_t>& src = mask.words();
      for (int w = 0; w < avail.words(); ++w)
      {
        const std::size_t bit = base + static_cast<std::size_t>(w) * 64;
        const std::size_t sw = bit >> 6;
        const unsigned sh = bit & 63;
        std::uint64_t v = src[sw] >> sh;
        if (sh && sw + 1 < src.size())
        {
          v |= src[sw + 1] << (64 - sh);
        }
        a[w] = v & BitRows::span(w, 0, n.x);
      }
      if (partial)
      {
        std::copy_n(a, avail.words(), active.row(y, z));
        std::uint64_t* o = open.row(y, z);
        for (int w = 0; w < open.words(); ++w)
        {
          o[w] = BitRows::span(w, 0, n.x);
        }
      }
    }
  }

  // Partial boxes: may a box of `volume` regions with `empty` inactive ones grow by
  // `addVolume` regions of which `addActive` are active?
  auto fits = [&](std::uint64_t volume, std::uint64_t empty, std::uint64_t addVolume,
                std::uint64_t addActive) {
    return addActive > 0 &&
      double(empty + addVolume - addActive) <= maxEmptyFraction * double(volume + addVolume);
  };
  // Can the x-span [x0, x1) of row (y, z) join the box? Sets `act` to its active count.
  auto rowFits = [&](int y, int z, int x0, int x1, int& act) {
    if (!partial)
    {
      act = x1 - x0;
      return BitRows::allSet(avail.row(y, z), x0, x1);
    }
    if (!BitRows::allSet(open.row(y, z), x0, x1))
    {
      return false;
    }
    act = BitRows::count(active.row(y, z), x0, x1);
    return true;
  };

  std::vector<RegionBox> boxes;
  for (int z = zBegin; z < zEnd; ++z)
  {
    for (int y = 0; y < n.y; ++y)
    {
      std::uint64_t* seedRow = avail.row(y, z);
      for (int w = 0; w < avail.words(); ++w)
      {
        while (seedRow[w] != 0)
        {
          const int x0 = w * 64 + __builtin_ctzll(seedRow[w]);
          int x1 = BitRows::runEnd(seedRow, x0, n.x);
          std::uint64_t act = static_cast<std::uint64_t>(x1 - x0);
          std::uint64_t vol = act;
          if (partial)
          {
            // Bridge gaps of free inactive regions up to the next free active run.
            const std::uint64_t* o = open.row(y, z);
            while (x1 < n.x)
            {
              int gapEnd = x1;
              while (gapEnd < n.x && !(seedRow[gapEnd >> 6] >> (gapEnd & 63) & 1) &&
                (o[gapEnd >> 6] >> (gapEnd & 63) & 1))
              {
                ++gapEnd;
              }
              if (gapEnd >= n.x || !(seedRow[gapEnd >> 6] >> (gapEnd & 63) & 1))
              {
                break; // ran out of row or hit a region already in a box
              }
              const int runEnd = BitRows::runEnd(seedRow, gapEnd, n.x);
              const std::uint64_t addVol = static_cast<std::uint64_t>(runEnd - x1);
              const std::uint64_t addAct = static_cast<std::uint64_t>(runEnd - gapEnd);
              if (!fits(vol, vol - act, addVol, addAct))
              {
                break;
              }
              vol += addVol;
              act += addAct;
              x1 = runEnd;
            }
          }
          const std::uint64_t rowVol = static_cast<std::uint64_t>(x1 - x0);
          int y1 = y + 1;
          for (int a = 0; y1 < n.y && rowFits(y1, z, x0, x1, a); ++y1)
          {
            if (partial && !fits(vol, vol - act, rowVol, static_cast<std::uint64_t>(a)))
            {
              break;
            }
            vol += rowVol;
            act += static_cast<std::uint64_t>(a);
          }
          const std::uint64_t sliceVol = rowVol * static_cast<std::uint64_t>(y1 - y);
          int z1 = z + 1;
          for (; z1 < zEnd; ++z1)
          {
            std::uint64_t sliceAct = 0;
            bool ok = true;
            for (int j = y; j < y1 && ok; ++j)
            {
              int a = 0;
              ok = rowFits(j, z1, x0, x1, a);
              sliceAct += static_cast<std::uint64_t>(a);
            }
            if (!ok || (partial && !fits(vol, vol - act, sliceVol, sliceAct)))
            {
              break;
            }
            vol += sliceVol;
            act += sliceAct;
          }
          for (int k = z; k < z1; ++k)
          {
            for (int j = y; j < y1; ++j)
            {
              BitRows::clear(avail.row(j, k), x0, x1);
              if (partial)
              {
                BitRows::clear(open.row(j, k), x0, x1);
              }
            }
          }
          boxes.push_back(
            { glm::ivec3(x0, y, z), glm::ivec3(x1, y1, z1), static_cast<std::uint32_t>(act) });
        }
      }
    }
  }
  return boxes;
}

} // namespace

std::vector<RegionBox> clusterGreedyBoxes(
  const ActivityMask& mask, double maxEmptyFraction, const ParallelFor& parallel)
{
  const glm::ivec3 n = mask.counts();
  const bool partial = maxEmptyFraction > 0.0;
  // avail: active and not yet in a box. open: not yet in a box (partial only).
  BitRows avail(n);
  BitRows active(partial ? n : glm::ivec3(0));
  BitRows open(partial ? n : glm::ivec3(0));
  // Slabs of kSlabLayers region layers, clustered concurrently: the boxes
  // (and their order) do not depend on the thread count.
  const int slabs = (n.z + kSlabLayers - 1) / kSlabLayers;
  std::vector<std::vector<RegionBox>> perSlab(static_cast<std::size_t>(slabs));
  parallel(perSlab.size(), 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
    {
      const int z0 = static_cast<int>(i) * kSlabLayers;
      perSlab[i] = clusterSlab(
        mask, maxEmptyFraction, z0, std::min(n.z, z0 + kSlabLayers), avail, active, open);
    }
  });
  std::vector<RegionBox> boxes;
  std::size_t total = 0;
  for (const auto& s : perSlab)
  {
    total += s.size();
  }
  boxes.reserve(total);
  for (const auto& s : perSlab)
  {
    boxes.insert(boxes.end(), s.begin(), s.end());
  }
  return boxes;
}

} // namespace bvhv
