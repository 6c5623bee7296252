// SPDX-License-Identifier: BSD-3-Clause
// BVHVolume: the stock vtkRectilinearGrid sample lookup (VTK 9.1/9.2's
// vtkVolumeShaderComposer), rewritten as a binary search with the same
// texel reads and the same arithmetic, so every sample reads the same
// texture coordinate. The
// stock code walks each axis's coordinates one by one, leaving with `break`:
// one texel read per coordinate per axis per sample. On Mesa 22.3's llvmpipe
// that walk comes out wrong, in the stock mapper too (an x index of 167 on a
// 128-point axis, equal to the z index), and inside the skipping shader's
// loop around VTK's sample loop a loop there ran zero times for some lanes:
// so the search here has no loop (16 halvings written out).
//
// Per axis j, for coordinates T_0 < ... < T_{n-1} (in_coordTexs, scaled as
// the sample position is), the stock result is: p == T_0: (-1, 1); T_{k-1} <
// p < T_k: (k - 1, (p - T_{k-1}) / (T_k - T_{k-1})); p == T_k (k >= 1):
// (k - 1, 1); outside [T_0, T_{n-1}] (or NaN): (0, 0); the texture
// coordinate is (ijk + pcoords) / n. Only strictly increasing coordinates
// reach here (vtkBVHVolumeRectilinear.cxx).

float bvhCoordAt(int i, int j, int sz)
{
  return texture1D(in_coordTexs, (i + 0.5) / sz)[j];
}

float bvhRectilinearAxis(float p, int j, int sz)
{
  int n = int(in_coordTexSizes[j]);
  float first = texture1D(in_coordTexs, 0.0)[j];
  float last = bvhCoordAt(n - 1, j, sz);
  float ijk = 0.0;
  float pc = 0.0;
  if (p >= first && p <= last)
  {
    // The largest k with T_k <= p (T_0 <= p holds), in 16 halvings of
    // [lo, lo + len) written out (n <= 65536): lo keeps T_lo <= p.
    int lo = 0;
    int len = n;
#define BVH_HALVE { int step = len / 2; lo += bvhCoordAt(lo + step, j, sz) <= p ? step : 0; len -= step; }
    BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE
    BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE BVH_HALVE
#undef BVH_HALVE
    float tk = bvhCoordAt(lo, j, sz);
    if (tk == p)
    {
      ijk = float(lo - 1);
      pc = 1.0;
    }
    else
    {
      // T_lo < p < T_{lo+1} (lo < n - 1: p <= T_{n-1}).
      float next = bvhCoordAt(lo + 1, j, sz);
      ijk = float(lo);
      pc = (p - tk) / (next - tk);
    }
  }
  return (ijk + pc) / in_coordTexSizes[j];
}

#if BVH_RECT_CHECK
// The probe BVHV_RECT_CHECK=1: VTK 9.1/9.2's walk for axis j, verbatim but
// for the names, returning its texture coordinate and index; the first
// sample of a ray where it differs from the search is kept in
// g_bvhRectDiff (0: none) and drawn by vtkBVHVolumeExitFS.glsl.
ivec4 g_bvhRectDiff = ivec4(0);

float bvhStockAxis(float p, int j, int sz, out int index)
{
  vec3 xPrev = texture1D(in_coordTexs, 0.0).xyz;
  vec3 xNext = texture1D(in_coordTexs, (in_coordTexSizes[j] - 1) / sz).xyz;
  if (xNext[j] < xPrev[j])
  {
    vec3 tmp = xNext;
    xNext = xPrev;
    xPrev = tmp;
  }
  int ijk = 0;
  float pc = 0.0;
  for (int i = 0; i < int(in_coordTexSizes[j]); i++)
  {
    xNext = texture1D(in_coordTexs, (i + 0.5) / sz).xyz;
    if (p >= xPrev[j] && p < xNext[j])
    {
      ijk = i - 1;
      pc = (p - xPrev[j]) / (xNext[j] - xPrev[j]);
      break;
    }
    else if (p == xNext[j])
    {
      ijk = i - 1;
      pc = 1.0;
      break;
    }
    xPrev = xNext;
  }
  index = ijk;
  return (ijk + pc) / in_coordTexSizes[j];
}
#endif

vec3 bvhRectilinearTexCoord(vec3 p, int sz)
{
  vec3 t = vec3(bvhRectilinearAxis(p.x, 0, sz), bvhRectilinearAxis(p.y, 1, sz),
    bvhRectilinearAxis(p.z, 2, sz));
#if BVH_RECT_CHECK
  for (int j = 0; j < 3 && g_bvhRectDiff.x == 0; ++j)
  {
    int stockIndex;
    float s = bvhStockAxis(p[j], j, sz, stockIndex);
    if (s != t[j])
    {
      int n = int(in_coordTexSizes[j]);
      float first = texture1D(in_coordTexs, 0.0)[j];
      float last = bvhCoordAt(n - 1, j, sz);
      // x: axis + 1, and where p lies (4 below the first coordinate, 8 above
      // the last, 16 on the first, 32 on the last); y, z: stock's index + 1
      // and ours (floor of our texture coordinate times n) + 1; w: 1.
      g_bvhRectDiff = ivec4(j + 1 + (p[j] < first ? 4 : 0) + (p[j] > last ? 8 : 0) +
          (p[j] == first ? 16 : 0) + (p[j] == last ? 32 : 0),
        stockIndex + 1, int(floor(t[j] * in_coordTexSizes[j])) + 1, 1);
    }
  }
#endif
  return t;
}
