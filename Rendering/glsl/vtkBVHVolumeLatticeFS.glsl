// SPDX-License-Identifier: BSD-3-Clause
// BVHVolume: the whole volume's sample lattice on a piece of it (distributed
// rendering: each rank renders one piece, IceT composites the pieces).
//
// The stock ray of a piece starts on the piece's proxy box, so N ranks do not
// sample where 1 rank does. Here every rank follows the ray of the whole
// volume: its samples lie at (offset + k) steps from the whole volume's entry
// point (offset = the stock jitter, or one step without jittering; k >= 0),
// and it takes those that lie in its piece, half-open along the ray
// [entry face, exit face) on each interior face (a face of the piece inside
// the whole volume), so that a lattice point on a shared face is taken by
// exactly one rank. Faces on the whole volume's boundary keep the stock rules.
//
// The lattice is computed from the fragment's ray in the whole volume's index
// space (gl_FragCoord unprojected through the camera and volume matrices and
// the whole volume's origin and spacing): the same floats on every rank, so
// neighbouring ranks agree on which of them owns a sample near their shared
// face. Only the ray's start (g_dataPos) and g_terminatePointMax change; the
// samples are then taken by the stock loop (and the skipping jumps) as usual.
//
// Inserted after VTK's Termination::Dec tag (declarations) and, as a call to
// bvhLatticeAlign(), first after its Shading::Init tag (ray start; before the
// skipping code collects its intervals from g_dataPos and g_currentT). (No
// tag may be spelt out here: VTK would fill it in this comment too.)

// Dataset coordinates -> whole-volume index coordinates: idx = x * scale + shift.
uniform vec3 in_bvhLatScale;
uniform vec3 in_bvhLatShift;
// Whole extent and this piece's extent (point indices).
uniform vec3 in_bvhLatWholeMin;
uniform vec3 in_bvhLatWholeMax;
uniform vec3 in_bvhLatPieceMin;
uniform vec3 in_bvhLatPieceMax;
// BVH_LAT_JITTER (defined by the shader pass) 1: the first sample is the
// stock jitter value steps in (read from the noise texture as the stock code
// reads it; VTK 9.1 keeps no global of it); 0: one step (the stock offset
// without jittering).

vec3 bvhLatUnproject(float ndcZ)
{
  vec4 ndc = vec4((gl_FragCoord.x - in_windowLowerLeftCorner.x) * 2.0 * in_inverseWindowSize.x - 1.0,
    (gl_FragCoord.y - in_windowLowerLeftCorner.y) * 2.0 * in_inverseWindowSize.y - 1.0, ndcZ, 1.0);
  vec4 p = in_inverseVolumeMatrix[0] * in_inverseModelViewMatrix * in_inverseProjectionMatrix * ndc;
  return p.xyz / p.w;
}

// Steps from the whole volume's entry (at ray parameter rWhole) to the plane
// idx[axis] = value. One expression for entry and exit faces, so two ranks
// that share the plane get the same number.
float bvhLatFaceSteps(float value, float origin, float dir, float rWhole, float stepsPerParam)
{
  return ((value - origin) / dir - rWhole) * stepsPerParam;
}

void bvhLatticeAlign()
{
  vec3 nearData = bvhLatUnproject(-1.0);
  vec3 farData = bvhLatUnproject(1.0);
  // Ray parameter r: 0 at the near plane, 1 at the far plane.
  float stepsPerParam = length(farData - nearData) / in_sampleDistance;
  vec3 o = nearData * in_bvhLatScale + in_bvhLatShift;
  vec3 d = (farData * in_bvhLatScale + in_bvhLatShift) - o;
  float rWhole = 0.0;
  float rPiece = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] != 0.0)
    {
      float wNear = d[a] > 0.0 ? in_bvhLatWholeMin[a] : in_bvhLatWholeMax[a];
      float pNear = d[a] > 0.0 ? in_bvhLatPieceMin[a] : in_bvhLatPieceMax[a];
      rWhole = max(rWhole, (wNear - o[a]) / d[a]);
      rPiece = max(rPiece, (pNear - o[a]) / d[a]);
    }
  }
#if BVH_LAT_JITTER
  float offset = texture2D(in_noiseSampler, gl_FragCoord.xy / vec2(textureSize(in_noiseSampler, 0))).x;
#else
  float offset = 1.0;
#endif
  // Lattice indices k of this piece: kLo <= k < kHi.
  float kLo = 0.0;
  float kHi = 3.0e38;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0)
    {
      continue;
    }
    for (int side = 0; side < 2; ++side)
    {
      float pieceFace = side == 0 ? in_bvhLatPieceMin[a] : in_bvhLatPieceMax[a];
      float wholeFace = side == 0 ? in_bvhLatWholeMin[a] : in_bvhLatWholeMax[a];
      if (pieceFace == wholeFace)
      {
        continue; // the whole volume's boundary: the stock rules
      }
      float k = ceil(bvhLatFaceSteps(pieceFace, o[a], d[a], rWhole, stepsPerParam) - offset);
      // The ray enters through the min face when it travels up the axis.
      if ((side == 0) == (d[a] > 0.0))
      {
        kLo = max(kLo, k);
      }
      else
      {
        kHi = min(kHi, k);
      }
    }
  }
  if (kHi <= kLo)
  {
    g_exit = true; // no sample of the whole ray lies in this piece
    return;
  }
  // The stock start is `offset` steps past this piece's entry; move it to
  // lattice point kLo (a whole number of steps from the whole entry).
  float delta = kLo - (rPiece - rWhole) * stepsPerParam;
  if (delta != 0.0)
  {
    g_dataPos += delta * g_dirStep;
    g_terminatePointMax -= delta;
  }
  if (kHi < 3.0e38)
  {
    // The stock loop stops after the sample at T when T >= g_terminatePointMax.
    g_terminatePointMax = min(g_terminatePointMax, kHi - kLo - 1.0);
  }
}
