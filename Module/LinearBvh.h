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
/// - link: kLeafLink for a leaf; for an interior node, the index of its
///   second child (its first child is node i+1: depth-first order). A
///   binary tree (linearize) has two children, the second the right one;
///   the renderer's tree is collapsed (collapseForArrayWalk) and an interior
///   node's children run from i+1 through the skip indices to its own;
/// - payload: the skip index, the first node after this node's subtree (the
///   node count for the last subtree), so a traversal in array order needs
///   no stack: visit i+1 when the ray enters interior node i, else jump to
///   its skip index. The root's skip index is the node count.
/// Node 0 is the root. An empty BVH has no nodes (nothing is active).
/// The leaf's cluster box is not on the GPU: LinearBvh::leafBox keeps it.
#pragma once

#include "Bvh.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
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
  /// Per node: its cluster box index for leaves, -1 for interior nodes.
  std::vector<int> leafBox;
  int depth = 0;

  bool empty() const { return this->nodes.empty(); }
  std::size_t memoryBytes() const
  {
    return this->nodes.size() * sizeof(GpuBvhNode) + this->leafBox.size() * sizeof(int);
  }
};

/// Lays out `bvh` for the GPU.
LinearBvh linearize(const Bvh& bvh);

/// The same tree laid out again with, at every interior node, the child
/// whose box centre is nearer `eye` (voxel index space) first (ties keep the
/// old order), so the stackless array-order walk meets the leaves near the
/// eye first. Same nodes, same boxes (leafBox), any eye: a traversal finds
/// the same leaves, only in another array order.
LinearBvh orderForEye(const LinearBvh& bvh, glm::vec3 eye);

/// The same leaves in a shallower tree for the array-order walk: an interior
/// node whose surface area is more than `minAreaRatio` of its nearest kept
/// ancestor's is removed and its children become that ancestor's (top down,
/// so a promoted child is judged against the ancestor too). A ray that enters
/// the ancestor enters such a node with a probability near its area ratio
/// (uniform lines through a convex box); testing its two children in its
/// place costs one test more when it is missed and saves one when it is
/// entered, so 0.5 is the break-even. The result is n-ary in the same layout:
/// an interior node's first child is i + 1, its next children follow through
/// the skip indices to its own skip index, and `link` is its second child
/// (the binary right child where nothing was removed). Leaves keep their
/// depth-first order and boxes, so the array-order walk (firstLeaves, the
/// shader's bvhFirstLeaves) returns the same leaves; the stack walks
/// (nextInterval, bvhNextInterval) need the binary tree. `minAreaRatio` >= 1
/// (or no interior node) returns the tree unchanged.
LinearBvh collapseForArrayWalk(const LinearBvh& bvh, double minAreaRatio);
/// The renderer's ratio (vtkBVHVolumeMapper, both GL classes; the probe
/// BVHV_COLLAPSE overrides it, 1 for the binary tree): 5-12% fewer node
/// visits than the binary tree on the bench's real volumes, 1.4-2.7% faster
/// sparse frames on an NVIDIA H200 (gpu-opt-notes-2026-12-22.md, twenty-
/// eighth session).
constexpr double kRendererCollapseAreaRatio = 0.6;

/// A node's surface area as the builder counts it (Bvh.cxx Bounds::area: one
/// voxel added per axis, so flat boxes still count); collapseForArrayWalk's
/// ratio is of these.
double nodeSurfaceArea(const GpuBvhNode& n);

/// Children of interior node `i` of a linear tree, binary or collapsed: i + 1,
/// then each child's skip index up to the node's own.
std::vector<std::uint32_t> linearChildren(const LinearBvh& bvh, std::uint32_t i);

/// The one-texel node (the shader's BVH_NODE_LAYOUT 1 and 2): 16-bit bounds,
///     (lo.x | lo.y << 16, lo.z | hi.x << 16, hi.y | hi.z << 16, skip | leaf << 31);
/// the right child is not stored (it is the left child's skip index).
struct CompactBvhNode
{
  std::uint32_t v[4];
};
static_assert(sizeof(CompactBvhNode) == 16, "CompactBvhNode must be one RGBA32UI texel");
constexpr std::uint32_t kCompactLeafBit = 0x80000000u;
/// Largest bound a compact node holds exactly: volumes up to 65536 voxels an axis.
constexpr std::uint32_t kCompactMaxCoord = 0xFFFFu;

/// True when every bound fits kCompactMaxCoord and every skip index 31 bits.
bool compactRepresentable(const std::vector<GpuBvhNode>& nodes);
/// Packs `nodes` one texel each; bounds above kCompactMaxCoord saturate to it
/// (the renderer's empty placeholder, lo > hi, stays empty), so check
/// compactRepresentable first for a real tree.
std::vector<CompactBvhNode> packCompactNodes(const std::vector<GpuBvhNode>& nodes);

/// The widening every node gets on the GPU (vtkBVHVolumeQueryFS.glsl
/// bvhWiden): a face at 0 moves out to -kNodeOutside (on an axis with a grid:
/// gridMax < 1e30), a face at or beyond gridMax (the last voxel index) to
/// +kNodeOutside, every other face out by the margin (the renderer's is
/// kNodeMargin).
constexpr float kNodeMargin = 1.0f / 64.0f;
constexpr float kNodeOutside = 1.0e6f;
/// The node texels of BVH_NODE_LAYOUT 3: `nodes` with each bound replaced by
/// the float bits of bvhWiden's result, computed with the same float
/// operations (one rounding each), so the shader sees the same floats bit for
/// bit. A node with lo > hi on some axis (the renderer's empty placeholder)
/// becomes a point box at -1e30 on every axis, which no ray enters (the
/// layout-3 walk has no lo > hi check).
std::vector<GpuBvhNode> widenedFloatNodes(
  const std::vector<GpuBvhNode>& nodes, glm::vec3 gridMax, float margin);

/// Checks what the shader's stackless walk relies on, on the array itself
/// (binary or collapsed); empty string when it holds, else what is wrong: the
/// root's skip index is the node count; an interior node's children are
/// i + 1 and the chain of skip indices from it, which ends at the node's own,
/// at least two of them, the second named by `link`; children inside
/// parents; every leaf's bounds equal its box (leafBox), every box in exactly
/// one leaf; at most 2 * boxes - 1 nodes (exactly, for a binary tree).
std::string validateLinearBvh(const LinearBvh& bvh, const std::vector<VoxelBox>& boxes);

} // namespace bvhv
