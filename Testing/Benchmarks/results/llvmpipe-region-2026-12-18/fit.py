# Least-squares fit of frame-time differences between region sizes to the
# exact count differences (samples, nodes visited, intervals), per volume
# against 8^3; prints the fit and which region size the 2-parameter model picks.
# Usage: /usr/bin/python3 fit.py bench.md (a bvhv_egl_bench variants table
# with base, r4 and r16 rows and counts).
import numpy as np, collections, sys
rows=collections.defaultdict(list)
for line in open(sys.argv[1]):
    if not line.startswith('| ') or 'stock' in line or 'variant' in line: continue
    f=[x.strip() for x in line.strip().strip('|').split('|')]
    if len(f)<17: continue
    vol,var=f[0],f[2]
    rows[(vol,var)].append((float(f[4]),float(f[12]),float(f[13]),float(f[15])))
data={k:(np.mean([r[0] for r in v]),)+v[0][1:] for k,v in rows.items()}
vols=sorted({k[0] for k in data})
A=[];y=[];lab=[]
for v in vols:
    b=data[(v,'base')]
    for var in ('r4','r16'):
        r=data[(v,var)]
        A.append([r[1]-b[1], r[2]-b[2], r[3]-b[3]]); y.append(r[0]-b[0]); lab.append((v,var))
A=np.array(A)/1e6; y=np.array(y)
coef=np.linalg.lstsq(A,y,rcond=None)[0]
print("3-param ms per M samples / M nodes / M intervals:", np.round(coef,2))
c2=np.linalg.lstsq(A[:,:2],y,rcond=None)[0]; print("2-param ms per M samples / M nodes:", np.round(c2,2))
print("node weight in samples (CostModelNodeWeight) = %.2f" % (c2[1]/c2[0]))
for (v,var),yy,p3,p2 in zip(lab,y,A@coef,A[:,:2]@c2):
    print(f"  {v:10s} {var:4s} measured {yy:7.1f} ms vs 8^3; 3-param {p3:7.1f}; 2-param {p2:7.1f}")
for v in vols:
    meas={var: data[(v,var)][0] for var in ('base','r4','r16')}
    cost={var: c2[0]*data[(v,var)][1]/1e6 + c2[1]*data[(v,var)][2]/1e6 for var in meas}
    print(f"  {v:10s} fastest measured {min(meas,key=meas.get):4s} model picks {min(cost,key=cost.get):4s}", {k: round(x,1) for k,x in meas.items()})
