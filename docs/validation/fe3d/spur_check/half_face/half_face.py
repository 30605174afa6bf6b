"""Keep the slave (pinion flank) contact faces of a 3-D fe-check deck on the
elements whose centroid lies below half the face width: the load then acts
on the layers next to the end face z = 0 only.

Usage: python3 half_face.py IN.inp OUT.inp
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
from ccx_deck import centroid, read_deck  # noqa: E402

L, nodes, elems, _ = read_deck(sys.argv[1])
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
            z = centroid(nodes, elems[e])[2]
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
