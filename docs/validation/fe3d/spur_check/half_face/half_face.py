"""Keep the slave (pinion flank) contact faces of a 3-D fe-check deck on the
elements whose centroid lies below half the face width: the load then acts
on the layers next to the end face z = 0 only.

Usage: python3 half_face.py IN.inp OUT.inp
"""
import sys

L = open(sys.argv[1]).read().splitlines()
nodes, elems = {}, {}
i = 0
while i < len(L):
    u = L[i].upper()
    if u.startswith('*NODE') and not u.startswith(('*NODE PRINT', '*NODE FILE')):
        i += 1
        while i < len(L) and not L[i].startswith('*'):
            v = L[i].split(',')
            nodes[int(v[0])] = tuple(map(float, v[1:4]))
            i += 1
        continue
    if u.startswith('*ELEMENT'):
        i += 1
        cur = None
        while i < len(L) and not L[i].startswith('*'):
            v = [x for x in L[i].split(',') if x.strip()]
            if cur is None or len(elems[cur]) >= 15:
                cur = int(v[0])
                elems[cur] = [int(x) for x in v[1:]]
            else:
                elems[cur] += [int(x) for x in v]
            i += 1
        continue
    i += 1
zmax = max(p[2] for p in nodes.values())
out, kept, dropped = [], 0, 0
i = 0
while i < len(L):
    line = L[i]
    if line.upper().startswith('*SURFACE,') and 'NAME=S' in line.upper():
        out.append(line)
        i += 1
        while i < len(L) and not L[i].startswith('*'):
            e = int(L[i].split(',')[0])
            z = sum(nodes[n][2] for n in elems[e][:6]) / 6
            if z < 0.5 * zmax:
                out.append(L[i])
                kept += 1
            else:
                dropped += 1
            i += 1
        continue
    out.append(line)
    i += 1
print('slave faces kept', kept, 'dropped', dropped)
open(sys.argv[2], 'w').write('\n'.join(out) + '\n')
