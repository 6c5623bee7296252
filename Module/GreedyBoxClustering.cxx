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
/// leave it, so slabs are independent. Seeds are taken in x, y, z order;
/// each box grows along x (over gaps of free inactive regions, partial
/// boxes only), then y, then z, as far as every row it adds fits.
class SlabClusterer
{
public:
  SlabClusterer(const ActivityMask& mask, double maxEmptyFraction, int zBegin, int zEnd,
    BitRows& avail, BitRows& active, BitRows& open)
    : Mask(mask)
    , N(mask.counts())
    , MaxEmpty(maxEmptyFraction)
    , Partial(maxEmptyFraction > 0.0)
    , Z0(zBegin)
    , Z1(zEnd)
    , Avail(avail)
    , Active(active)
    , Open(open)
  {
  }

  std::vector<RegionBox> run()
  {
    this->LoadRows();
    std::vector<RegionBox> boxes;
    for (int z = this->Z0; z < this->Z1; ++z)
    {
      for (int y = 0; y < this->N.y; ++y)
      {
        std::uint64_t* seedRow = this->Avail.row(y, z);
        for (int w = 0; w < this->Avail.words(); ++w)
        {
          while (seedRow[w] != 0)
          {
            boxes.push_back(this->GrowFrom(w * 64 + __builtin_ctzll(seedRow[w]), y, z));
          }
        }
      }
    }
    return boxes;
  }

private:
  /// A growing box: [x0, x1) x [y0, y1) x [z0, z1), `vol` regions of which
  /// `act` are active.
  struct Box
  {
    int x0, x1, y0, y1, z0, z1;
    std::uint64_t vol, act;
  };

  /// The slab's rows of the mask into avail (and active, open: partial).
  void LoadRows()
  {
    const std::vector<std::uint64_t>& src = this->Mask.words();
    for (int z = this->Z0; z < this->Z1; ++z)
    {
      for (int y = 0; y < this->N.y; ++y)
      {
        std::uint64_t* a = this->Avail.row(y, z);
        // Copy the row's n.x bits, which start at any bit of the mask's words.
        const std::size_t base = this->Mask.index(glm::ivec3(0, y, z));
        for (int w = 0; w < this->Avail.words(); ++w)
        {
          const std::size_t bit = base + static_cast<std::size_t>(w) * 64;
          const std::size_t sw = bit >> 6;
          const unsigned sh = bit & 63;
          std::uint64_t v = src[sw] >> sh;
          if (sh && sw + 1 < src.size())
          {
            v |= src[sw + 1] << (64 - sh);
          }
          a[w] = v & BitRows::span(w, 0, this->N.x);
        }
        if (this->Partial)
        {
          std::copy_n(a, this->Avail.words(), this->Active.row(y, z));
          std::uint64_t* o = this->Open.row(y, z);
          for (int w = 0; w < this->Open.words(); ++w)
          {
            o[w] = BitRows::span(w, 0, this->N.x);
          }
        }
      }
    }
  }

  /// Partial boxes: may `box` grow by `addVolume` regions of which
  /// `addActive` are active?
  bool Fits(const Box& box, std::uint64_t addVolume, std::uint64_t addActive) const
  {
    const std::uint64_t empty = box.vol - box.act;
    return addActive > 0 &&
      double(empty + addVolume - addActive) <= this->MaxEmpty * double(box.vol + addVolume);
  }

  /// Can the x-span [x0, x1) of row (y, z) join a box? Sets `act` to its
  /// active count.
  bool RowFits(int y, int z, int x0, int x1, int& act) const
  {
    if (!this->Partial)
    {
      act = x1 - x0;
      return BitRows::allSet(this->Avail.row(y, z), x0, x1);
    }
    if (!BitRows::allSet(this->Open.row(y, z), x0, x1))
    {
      return false;
    }
    act = BitRows::count(this->Active.row(y, z), x0, x1);
    return true;
  }

  static bool bit(const std::uint64_t* row, int x) { return (row[x >> 6] >> (x & 63)) & 1; }

  /// Partial boxes: bridges gaps of free inactive regions after x1 up to
  /// the next free active run while the box fits.
  void BridgeGaps(Box& box)
  {
    const std::uint64_t* seedRow = this->Avail.row(box.y0, box.z0);
    const std::uint64_t* o = this->Open.row(box.y0, box.z0);
    const int n = this->N.x;
    while (box.x1 < n)
    {
      int gapEnd = box.x1;
      while (gapEnd < n && !bit(seedRow, gapEnd) && bit(o, gapEnd))
      {
        ++gapEnd;
      }
      if (gapEnd >= n || !bit(seedRow, gapEnd))
      {
        return; // ran out of row or hit a region already in a box
      }
      const int runEnd = BitRows::runEnd(seedRow, gapEnd, n);
      const auto addVol = static_cast<std::uint64_t>(runEnd - box.x1);
      const auto addAct = static_cast<std::uint64_t>(runEnd - gapEnd);
      if (!this->Fits(box, addVol, addAct))
      {
        return;
      }
      box.vol += addVol;
      box.act += addAct;
      box.x1 = runEnd;
    }
  }

  /// Adds rows y1, y1 + 1, ... of layer z0 while they fit.
  void GrowY(Box& box) const
  {
    const auto rowVol = static_cast<std::uint64_t>(box.x1 - box.x0);
    for (int a = 0; box.y1 < this->N.y && this->RowFits(box.y1, box.z0, box.x0, box.x1, a);
         ++box.y1)
    {
      if (this->Partial && !this->Fits(box, rowVol, static_cast<std::uint64_t>(a)))
      {
        return;
      }
      box.vol += rowVol;
      box.act += static_cast<std::uint64_t>(a);
    }
  }

  /// Adds layers z1, z1 + 1, ... (within the slab) while every row fits.
  void GrowZ(Box& box) const
  {
    const auto sliceVol =
      static_cast<std::uint64_t>(box.x1 - box.x0) * static_cast<std::uint64_t>(box.y1 - box.y0);
    for (; box.z1 < this->Z1; ++box.z1)
    {
      std::uint64_t sliceAct = 0;
      bool ok = true;
      for (int j = box.y0; j < box.y1 && ok; ++j)
      {
        int a = 0;
        ok = this->RowFits(j, box.z1, box.x0, box.x1, a);
        sliceAct += static_cast<std::uint64_t>(a);
      }
      if (!ok || (this->Partial && !this->Fits(box, sliceVol, sliceAct)))
      {
        return;
      }
      box.vol += sliceVol;
      box.act += sliceAct;
    }
  }

  /// The box grown from the free active region (x0, y, z); its regions
  /// are taken out of avail (and open).
  RegionBox GrowFrom(int x0, int y, int z)
  {
    Box box{ x0, BitRows::runEnd(this->Avail.row(y, z), x0, this->N.x), y, y + 1, z, z + 1, 0, 0 };
    box.act = box.vol = static_cast<std::uint64_t>(box.x1 - box.x0);
    if (this->Partial)
    {
      this->BridgeGaps(box);
    }
    this->GrowY(box);
    this->GrowZ(box);
    for (int k = box.z0; k < box.z1; ++k)
    {
      for (int j = box.y0; j < box.y1; ++j)
      {
        BitRows::clear(this->Avail.row(j, k), box.x0, box.x1);
        if (this->Partial)
        {
          BitRows::clear(this->Open.row(j, k), box.x0, box.x1);
        }
      }
    }
    return { glm::ivec3(box.x0, box.y0, box.z0), glm::ivec3(box.x1, box.y1, box.z1),
      static_cast<std::uint32_t>(box.act) };
  }

  const ActivityMask& Mask;
  const glm::ivec3 N;
  const double MaxEmpty;
  const bool Partial;
  const int Z0, Z1;
  BitRows& Avail;
  BitRows& Active;
  BitRows& Open;
};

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
      perSlab[i] =
        SlabClusterer(mask, maxEmptyFraction, z0, std::min(n.z, z0 + kSlabLayers), avail, active, open)
          .run();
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
