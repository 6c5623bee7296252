# The jump counts of counts.md (llvmpipe, BVHV_GL_CLASS=hardware, first view) against
# call 3 of 2026-12-23 (H100, base and j3 medians): a least-squares fit of
# j3 - base = c_add * (additions removed) + c_run * runs, and what it says of j4.
#   /usr/bin/python3 fit.py counts.md ../h100-2026-12-23/call3.md
import re, sys
import numpy as np
def rows(path):
    t={}; cnt={}
    cur=None
    for line in open(path):
        m=re.match(r"\| (\w+) \| (\d+) \| ([\w+]+) \| [\d.]+ \| ([\d.]+) \|", line)
        if m: t[(m[1],int(m[2]),m[3])]=float(m[4]); cur=(m[1],int(m[2]),m[3])
        m=re.match(r"\((\S+): jump coding \d+, jump additions (\d+), binade runs (\d+)\)", line)
        if m and cur: cnt[cur]=(int(m[2]),int(m[3]))
    return t,cnt
_,c=rows(sys.argv[1])
g,_=rows(sys.argv[2])
X=[];y=[];keys=[]
for (v,s,var),(a,r) in c.items():
    if var!='j3': continue
    A0=c[(v,s,'base')][0]
    X.append([-(A0-a)/1e6, r/1e6]); y.append(g[(v,s,'j3')]-g[(v,s,'base')]); keys.append((v,s))
X=np.array(X); y=np.array(y)
coef,res,_,_=np.linalg.lstsq(X,y,rcond=None)
print("c_add ms/M %.4f  c_run ms/M %.3f"%tuple(coef))
for k,xx,yy in zip(keys,X,y): print(k, "dt %.2f fit %.2f"%(yy, xx@coef))
print("j4 prediction (ms vs base):")
for (v,s,var),(a,r) in sorted(c.items()):
    if var!='j4': continue
    A0=c[(v,s,'base')][0]
    d=-(A0-a)/1e6*coef[0]+r/1e6*coef[1]
    b=g[(v,s,'base')]
    print(v,s,"base %.2f j4 %.2f (%+.1f%%); additions removed %.0f%%, runs %.2fM"%(b,b+d,100*d/b,100*(A0-a)/A0,r/1e6))
