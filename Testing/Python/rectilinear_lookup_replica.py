# SPDX-License-Identifier: BSD-3-Clause
"""A numpy replica of VTK 9.1/9.2's per-sample vtkRectilinearGrid lookup (the
linear walk) and of the binary search in Rendering/glsl/vtkBVHVolumeRectilinearFS.glsl,
compared on random strictly increasing float32 coordinates (and on the
coordinates themselves, just below the first, outside). A check of the rule
only, not of the shader; not run by CI:
  /usr/bin/python3 Testing/Python/rectilinear_lookup_replica.py
"""
import numpy as np
rng=np.random.default_rng(0)
def stock(T,p):
    n=len(T); xprev=T[0]
    for i in range(n):
        xn=T[i]
        if p>=xprev and p<xn: return i-1,(p-xprev)/(xn-xprev)
        elif p==xn: return i-1,np.float32(1.0)
        xprev=xn
    return 0,np.float32(0.0)
def mine(T,p):
    n=len(T); first=T[0]; last=T[n-1]
    if not (p>=first and p<=last): return 0,np.float32(0.0)
    lo=0; ln=n
    for _ in range(16):
        half=ln//2
        lo += half if T[lo + half] <= p else 0
        ln-=half
    tk=T[lo]
    if tk==p: return lo-1,np.float32(1.0)
    nx=T[lo+1]; return lo,(p-tk)/(nx-tk)
bad=0
for trial in range(300):
    n=int(rng.integers(1,300))
    T=np.sort(rng.uniform(0,1,n)).astype(np.float32)
    T=np.unique(T)
    ps=np.concatenate([rng.uniform(-0.1,1.1,50).astype(np.float32), T, T[:1]-np.float32(1e-7)])
    for p in ps:
        p=np.float32(p)
        a=stock(T,p); b=mine(T,p)
        if a[0]!=b[0] or np.float32(a[1])!=np.float32(b[1]): bad+=1; print(n,p,a,b) if bad<5 else None
print("bad",bad)
