// SPDX-License-Identifier: BSD-3-Clause
/// @file LinearBvh.h
/// @brief The BVH exactly as the GPU reads it: one array of 32-byte nodes.
///
/// Layout (the GLSL side reads the same array from an RGBA32UI texture, two
/// texels per node, node i at texels 2i and 2i+1):
///
///     texel 2i   = (lo.x, lo.y, lo.z, link)
///     texel 2i+1 = (hi.x, hi.y, hi.z, payload)
///
/// - lo, hi: the node's closed bounds in voxel index space (unsigned ints,
///   exact); the shader maps them to its texture coordinates;
/// - link: kLeafLink for a leaf; for an interior node, the index of its right
///   child (its left child is node i+1: depth-first order);
/// - payload: a leaf's cluster box index; 0 for interior nodes.
/// Node 0 is the root. An empty BVH has no nodes (nothing is active).
#pragma once

#include "Bvh.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bvhv
{

struct GpuBvhNode
{
  std::uint32_t lo[3];
  std::uint32_t link;
  std::uint32_t hi[3];
  std::uint32_t payload;
};
static_assert(sizeof(GpuBvhNode) == 32, "GpuBvhNode must be two RGBA32UI texels");

constexpr std::uint32_t kLeafLink = 0xFFFFFFFFu;

struct LinearBvh
{
  std::vector<GpuBvhNode> nodes;
  int depth = 0;

  bool empty() const { return this->nodes.empty(); }
  std::size_t memoryBytes() const { return this->nodes.size() * sizeof(GpuBvhNode); }
};

/// Lays out `bvh` for the GPU.
LinearBvh linearize(const Bvh& bvh);

} // namespace bvhv
