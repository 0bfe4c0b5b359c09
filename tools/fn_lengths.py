import re,sys,os
res=[]
for root,d,fs in os.walk('.'):
    if 'target' in root or '/embedded' in root or '.git' in root: continue
    for f in fs:
        if not f.endswith('.rs'): continue
        p=os.path.join(root,f); L=open(p).read().split('\n')
        for i,l in enumerate(L):
            m=re.match(r'^(\s*)(pub(\([a-z]+\))?\s+)?(const\s+)?(async\s+)?fn\s+(\w+)',l)
            if m and not l.rstrip().endswith(';'):
                ind=m.group(1)
                for j in range(i+1,len(L)):
                    if L[j].startswith(ind+'}') and len(L[j])-len(L[j].lstrip())==len(ind):
                        if j-i>150: res.append((j-i,p,m.group(6)))
                        break
for r in sorted(res,reverse=True): print(*r)
