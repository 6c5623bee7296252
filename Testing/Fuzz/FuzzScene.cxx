// SPDX-License-Identifier: BSD-3-Clause
#include "FuzzScene.h"

#include "OpacityTable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace bvhv::fuzz
{

namespace
{

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool isFloating(ScalarType t)
{
  return t == ScalarType::Float32 || t == ScalarType::Float64;
}

/// Representable range of an integer type (floats: +-max).
void typeRange(ScalarType t, double& lo, double& hi)
{
  switch (t)
  {
    case ScalarType::Int8:
      lo = -128.0, hi = 127.0;
      return;
    case ScalarType::UInt8:
      lo = 0.0, hi = 255.0;
      return;
    case ScalarType::Int16:
      lo = -32768.0, hi = 32767.0;
      return;
    case ScalarType::UInt16:
      lo = 0.0, hi = 65535.0;
      return;
    case ScalarType::Int32:
      lo = -2147483648.0, hi = 2147483647.0;
      return;
    case ScalarType::UInt32:
      lo = 0.0, hi = 4294967295.0;
      return;
    case ScalarType::Float32:
      lo = -double(std::numeric_limits<float>::max()), hi = -lo;
      return;
    case ScalarType::Float64:
      lo = -std::numeric_limits<double>::max(), hi = -lo;
      return;
  }
}

/// Stores v as element i of type t; returns the value actually stored.
template <typename T>
double storeAs(std::vector<std::uint64_t>& storage, std::size_t i, double v)
{
  T x;
  if constexpr (std::is_integral_v<T>)
  {
    v = v == v ? v : 0.0;
    const double c = std::clamp(std::nearbyint(v), double(std::numeric_limits<T>::lowest()),
      double(std::numeric_limits<T>::max()));
    x = static_cast<T>(c);
  }
  else if constexpr (std::is_same_v<T, float>)
  {
    const double m = std::numeric_limits<float>::max();
    x = std::isfinite(v) ? static_cast<float>(std::clamp(v, -m, m)) : static_cast<float>(v);
  }
  else
  {
    x = v;
  }
  std::memcpy(reinterpret_cast<unsigned char*>(storage.data()) + i * sizeof(T), &x, sizeof(T));
  return static_cast<double>(x);
}

double store(FuzzScene& s, std::size_t i, double v)
{
  switch (s.type)
  {
    case ScalarType::Int8:
      return storeAs<std::int8_t>(s.storage, i, v);
    case ScalarType::UInt8:
      return storeAs<std::uint8_t>(s.storage, i, v);
    case ScalarType::Int16:
      return storeAs<std::int16_t>(s.storage, i, v);
    case ScalarType::UInt16:
      return storeAs<std::uint16_t>(s.storage, i, v);
    case ScalarType::Int32:
      return storeAs<std::int32_t>(s.storage, i, v);
    case ScalarType::UInt32:
      return storeAs<std::uint32_t>(s.storage, i, v);
    case ScalarType::Float32:
      return storeAs<float>(s.storage, i, v);
    case ScalarType::Float64:
      return storeAs<double>(s.storage, i, v);
  }
  return v;
}

int pickDim(ByteSource& src)
{
  if (src.chance(60))
  {
    return src.pick({ 1, 2, 3, 5, 7, 8, 11, 13, 16, 17, 23, 24 });
  }
  return src.range(1, 24);
}

/// A value scale [lo, hi] for the type: small, full, near an extreme, tiny.
void pickScale(ByteSource& src, ScalarType t, double& lo, double& hi)
{
  double tl = 0.0, th = 0.0;
  typeRange(t, tl, th);
  switch (src.range(0, 4))
  {
    case 0:
      lo = std::max(tl, 0.0), hi = std::min(th, 255.0);
      break;
    case 1:
      lo = tl, hi = th;
      if (isFloating(t))
      {
        lo = -1e30, hi = 1e30;
      }
      break;
    case 2: // a narrow band at the top of the type
      hi = isFloating(t) ? 3e38 : th;
      lo = hi - (isFloating(t) ? 1e34 : 16.0);
      break;
    case 3: // tiny (denormal for float types)
      lo = 0.0, hi = isFloating(t) ? (t == ScalarType::Float32 ? 1e-39 : 1e-310) : 1.0;
      break;
    default:
      lo = std::max(tl, -1.0), hi = std::min(th, 1.0);
      break;
  }
}

/// Fills component c with one of several patterns.
void fillComponent(ByteSource& src, FuzzScene& s, int c)
{
  double lo, hi;
  pickScale(src, s.type, lo, hi);
  const int pattern = src.range(0, 4);
  const double constant = lo + (hi - lo) * src.unit();
  double levels[4];
  for (double& l : levels)
  {
    l = src.chance(40) ? lo : lo + (hi - lo) * src.unit();
  }
  const int nLevels = src.range(2, 4);
  const glm::ivec3 block(src.range(1, 8), src.range(1, 8), src.range(1, 8));
  glm::dvec4 blobs[3];
  for (glm::dvec4& b : blobs)
  {
    b = glm::dvec4(src.unit() * s.dims.x, src.unit() * s.dims.y, src.unit() * s.dims.z,
      0.5 + src.unit() * 8.0);
  }
  const int nBlobs = src.range(1, 3);
  const int axis = src.range(0, 2);
  const std::uint32_t salt = src.u32();
  std::size_t n = 0;
  for (int k = 0; k < s.dims.z; ++k)
    for (int j = 0; j < s.dims.y; ++j)
      for (int i = 0; i < s.dims.x; ++i, ++n)
      {
        double v = constant;
        switch (pattern)
        {
          case 1:
            v = lo + (hi - lo) * src.unit();
            break;
          case 2:
          {
            std::uint32_t h = salt ^ (std::uint32_t(i / block.x) * 73856093u) ^
              (std::uint32_t(j / block.y) * 19349663u) ^ (std::uint32_t(k / block.z) * 83492791u);
            h = (h ^ (h >> 13)) * 0x5bd1e995u;
            v = levels[(h >> 7) % nLevels];
            break;
          }
          case 3:
          {
            double w = 0.0;
            for (int b = 0; b < nBlobs; ++b)
            {
              const double d = glm::length(glm::dvec3(i, j, k) - glm::dvec3(blobs[b]));
              w = std::max(w, 1.0 - d / blobs[b].w);
            }
            v = lo + (hi - lo) * w;
            break;
          }
          case 4:
          {
            const int len = s.dims[axis] - 1;
            v = lo + (hi - lo) * (len > 0 ? double(glm::ivec3(i, j, k)[axis]) / len : 0.0);
            break;
          }
          default:
            break;
        }
        s.values[n * s.components + c] = store(s, n * s.components + c, v);
      }
}

double specialValue(ByteSource& src, ScalarType t)
{
  double tl = 0.0, th = 0.0;
  typeRange(t, tl, th);
  if (!isFloating(t))
  {
    return src.pick({ tl, th, 0.0, tl + 1.0, th - 1.0 });
  }
  if (t == ScalarType::Float32)
  {
    return src.pick({ kNaN, -kNaN, kInf, -kInf, 1e-40, -1e-40, 1.401298464324817e-45, -0.0,
      double(std::numeric_limits<float>::max()), -double(std::numeric_limits<float>::max()),
      double(std::numeric_limits<float>::min()), 16777217.0 });
  }
  return src.pick({ kNaN, -kNaN, kInf, -kInf, 1e-310, -4.9e-324, -0.0, 1e300, -1e300,
    std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), 9007199254740993.0 });
}

void addSpecials(ByteSource& src, FuzzScene& s)
{
  const std::size_t voxels = static_cast<std::size_t>(s.dims.x) * s.dims.y * s.dims.z;
  if (src.chance(40))
  {
    const int count = src.range(1, 6);
    for (int i = 0; i < count; ++i)
    {
      const std::size_t e = static_cast<std::size_t>(src.u32() % voxels) * s.components +
        static_cast<std::size_t>(src.range(0, s.components - 1));
      s.values[e] = store(s, e, specialValue(src, s.type));
    }
  }
  if (isFloating(s.type) && src.chance(8))
  {
    // A whole slab of NaN: regions that read nothing else.
    const int z = src.range(0, s.dims.z - 1);
    const std::size_t row = static_cast<std::size_t>(s.dims.x) * s.dims.y * s.components;
    for (std::size_t e = z * row; e < (z + 1) * row; ++e)
    {
      s.values[e] = store(s, e, kNaN);
    }
  }
}

std::vector<int> pickCuts(ByteSource& src, int dim)
{
  std::vector<int> cuts;
  const int n = dim > 1 ? src.range(0, 2) : 0;
  for (int i = 0; i < n; ++i)
  {
    cuts.push_back(src.range(1, dim - 1));
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  return cuts;
}

} // namespace

VolumeView FuzzScene::view() const
{
  VolumeView v;
  v.data = this->storage.data();
  v.type = this->type;
  v.dims = this->dims;
  v.components = this->components;
  return v;
}

FuzzScene decodeScene(ByteSource& src)
{
  FuzzScene s;
  s.dims = glm::ivec3(pickDim(src), pickDim(src), pickDim(src));
  s.type = src.pick({ ScalarType::Int8, ScalarType::UInt8, ScalarType::Int16,
    ScalarType::UInt16, ScalarType::Int32, ScalarType::UInt32, ScalarType::Float32,
    ScalarType::Float32, ScalarType::Float64 });
  s.components = src.chance(60) ? 1 : src.range(1, kMaxComponents);
  if (src.chance(50))
  {
    s.gridConfig.regionSize = glm::ivec3(src.pick({ 1, 2, 3, 4, 5, 7, 8, 16, 31, 64 }));
  }
  else
  {
    s.gridConfig.regionSize = glm::ivec3(src.range(1, 12), src.range(1, 12), src.range(1, 12));
  }
  s.gridConfig.apron = src.pick({ 0, 1, 1, 2 });
  s.gridConfig.nanPolicy = src.chance(80) ? NonFinitePolicy::MarkActive : NonFinitePolicy::Ignore;
  if (src.chance(30))
  {
    for (int a = 0; a < 3; ++a)
    {
      s.cuts[a] = pickCuts(src, s.dims[a]);
    }
  }
  s.threads = src.chance(15) ? static_cast<unsigned>(src.range(2, 3)) : 0u;
  if (src.chance(50))
  {
    s.clustering.method = ClusteringMethod::GreedyBoxes;
    s.clustering.maxEmptyFraction = src.pick({ 0.0, 0.0, 0.05, 0.25, 0.5, 0.9, 0.9 * src.unit() });
  }
  else
  {
    s.clustering.method = ClusteringMethod::SatCubes;
    s.clustering.largestCube = src.pick({ 1, 2, 4, 8, 16, 64 });
  }

  const std::size_t elements = static_cast<std::size_t>(s.dims.x) * s.dims.y * s.dims.z *
    static_cast<std::size_t>(s.components);
  s.storage.assign((elements * scalarSize(s.type) + 7) / 8, 0);
  s.values.assign(elements, 0.0);
  for (int c = 0; c < s.components; ++c)
  {
    fillComponent(src, s, c);
  }
  addSpecials(src, s);

  s.mapperTables = src.chance(50);
  pickBlend(src, s);
  if (src.chance(50))
  {
    for (int c = 0; c < s.components; ++c) // independent components
    {
      pickTransfer(src, s, c, s.mapperTables);
    }
  }
  else
  {
    pickTransfer(src, s, s.components - 1, s.mapperTables); // dependent: the last one
  }
  // Tight boxes: cluster blocks of F^3 regions, shrink each box to its active regions.
  s.clustering.blockFactor = src.chance(30) ? src.range(2, 3) : 1;
  return s;
}

std::vector<RayCase> decodeRays(
  ByteSource& src, const std::vector<VoxelBox>& boxes, glm::ivec3 dims)
{
  const glm::vec3 extent(dims);
  auto boxPoint = [&](const VoxelBox& b, int kind) {
    // 0 corner, 1 on an edge, 2 on a face, 3 inside, 4 centre.
    glm::vec3 p;
    for (int a = 0; a < 3; ++a)
    {
      const float lo = float(b.lo[a]), hi = float(b.hi[a]);
      const bool free = kind >= 3 || a < kind;
      p[a] = free ? lo + (hi - lo) * float(kind == 4 ? 0.5 : src.unit())
                  : (src.chance(50) ? lo : hi);
    }
    return p;
  };
  std::vector<RayCase> rays(static_cast<std::size_t>(src.range(4, 32)));
  for (RayCase& r : rays)
  {
    const VoxelBox* b = boxes.empty() ? nullptr : &boxes[src.u32() % boxes.size()];
    const VoxelBox* target = boxes.empty() ? nullptr : &boxes[src.u32() % boxes.size()];
    const int where = src.range(0, 5);
    if (b && where < 5)
    {
      r.ray.origin = boxPoint(*b, where);
    }
    else
    {
      r.ray.origin = glm::vec3(src.unit(), src.unit(), src.unit()) * (extent + 6.0f) - 3.0f;
      if (src.chance(30))
      {
        r.ray.origin = glm::floor(r.ray.origin); // on the lattice of box planes
      }
    }
    glm::vec3 d(0.0f);
    switch (src.range(0, 6))
    {
      case 0: // axis-parallel
        d[src.range(0, 2)] = src.chance(50) ? 1.0f : -1.0f;
        break;
      case 1: // in a coordinate plane
      {
        const int a = src.range(0, 2);
        d[a] = float(src.unit() - 0.5);
        d[(a + 1) % 3] = float(src.unit() - 0.5);
        break;
      }
      case 2: // diagonal
        for (int a = 0; a < 3; ++a)
          d[a] = src.chance(50) ? 1.0f : -1.0f;
        break;
      case 3: // through a corner, edge or face of a box
        if (target)
        {
          d = boxPoint(*target, src.range(0, 2)) - r.ray.origin;
        }
        break;
      case 4: // tiny components next to large ones
        d = glm::vec3(1.0f, src.chance(50) ? 1e-30f : -1e-7f, src.chance(50) ? 1e-20f : 0.0f);
        break;
      default:
        d = glm::vec3(src.unit(), src.unit(), src.unit()) - 0.5f;
        break;
    }
    if (d == glm::vec3(0.0f))
    {
      d = glm::vec3(0.0f, 0.0f, -1.0f);
    }
    if (src.chance(50))
    {
      d = d / std::max({ std::abs(d.x), std::abs(d.y), std::abs(d.z) });
    }
    r.ray.direction = d;
    r.tmin = src.pick({ 0.0f, 0.0f, -1e4f, float(src.unit() * 10.0), -0.0f });
    r.tmax = src.pick(
      { 1e4f, 1e6f, std::numeric_limits<float>::infinity(), r.tmin + float(src.unit() * 20.0) });
    r.k = src.pick({ 1, 2, 3, 16, src.range(1, 40) });
  }
  return rays;
}

std::string describe(const RayCase& r)
{
  std::ostringstream o;
  o.precision(9);
  o << "ray o=(" << r.ray.origin.x << "," << r.ray.origin.y << "," << r.ray.origin.z << ") d=("
    << r.ray.direction.x << "," << r.ray.direction.y << "," << r.ray.direction.z << ") t=["
    << r.tmin << "," << r.tmax << "] k=" << r.k;
  return o.str();
}

std::string FuzzScene::describe() const
{
  std::ostringstream o;
  o.precision(17);
  o << "dims " << this->dims.x << "x" << this->dims.y << "x" << this->dims.z << ", "
    << scalarTypeName(this->type) << " x" << this->components << "; region "
    << this->gridConfig.regionSize.x << "x" << this->gridConfig.regionSize.y << "x"
    << this->gridConfig.regionSize.z << " apron " << this->gridConfig.apron << " nan "
    << (this->gridConfig.nanPolicy == NonFinitePolicy::MarkActive ? "mark-active" : "ignore")
    << "; cuts " << this->cuts[0].size() << "/" << this->cuts[1].size() << "/"
    << this->cuts[2].size() << "; threads " << this->threads << "\n  blend "
    << blendModeName(this->params.blend) << ", iso (component " << this->params.isoComponent
    << "):";
  for (double v : this->params.isoValues)
  {
    o << " " << v;
  }
  o << ", average [" << this->params.averageLo << ", " << this->params.averageHi << "]; "
    << clusteringMethodName(this->clustering.method) << " largest "
    << this->clustering.largestCube << " maxEmpty " << this->clustering.maxEmptyFraction
    << " blockFactor " << this->clustering.blockFactor << "; tables " << (this->mapperTables ? "mapper (conservative + sampled)" : "direct");
  for (std::size_t t = 0; t < this->params.transfers.size(); ++t)
  {
    const OpacityTable& a = this->params.transfers[t].opacity;
    o << "\n  transfer " << t << ": component " << this->params.transfers[t].component
      << ", activity table " << a.values.size() << " entries over [" << a.rangeMin << ", "
      << a.rangeMax << "], " << std::count_if(a.values.begin(), a.values.end(),
                                   [](float v) { return !(v <= 0.0f); })
      << " positive; read table " << this->readTables[t].values.size() << " entries; "
      << (this->clamps[t] ? "clamped" : "zero outside") << " nodes";
    for (const auto& n : this->functions[t])
    {
      o << " (" << n.first << ", " << n.second << ")";
    }
  }
  return o.str();
}

} // namespace bvhv::fuzz
