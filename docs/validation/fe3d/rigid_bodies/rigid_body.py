"""Give the gear bodies (elements whose centroid lies more than 1 mm inside
the root circle) a Young's modulus 100 times the teeth's: the teeth alone
(with their contact) deform. Usage: rigid_body.py IN OUT rf1_mm rf2_mm aw_mm"""
import sys, math
inp, out = sys.argv[1], sys.argv[2]
rf1, rf2, aw = (float(x) * 1e-3 for x in sys.argv[3:6])
L = open(inp).read().splitlines()
nodes, elems, owner = {}, {}, {}
i = 0
while i < len(L):
    u = L[i].upper()
    if u.startswith('*NODE') and not u.startswith(('*NODE PRINT', '*NODE FILE')):
        i += 1
        while i < len(L) and not L[i].startswith('*'):
            v = L[i].split(','); nodes[int(v[0])] = tuple(map(float, v[1:4])); i += 1
        continue
    if u.startswith('*ELEMENT'):
        es = u.split('ELSET=')[1].strip()
        i += 1; cur = None
        while i < len(L) and not L[i].startswith('*'):
            v = [x for x in L[i].split(',') if x.strip()]
            if cur is None or len(elems[cur]) >= 15:
                cur = int(v[0]); elems[cur] = [int(x) for x in v[1:]]; owner[cur] = es
            else:
                elems[cur] += [int(x) for x in v]
            i += 1
        continue
    i += 1
body = {'PINION': [], 'GEAR': []}
for e, ns in elems.items():
    c = [nodes[n] for n in ns[:6]]
    x = sum(p[0] for p in c) / 6; y = sum(p[1] for p in c) / 6
    if owner[e] == 'PINION' and math.hypot(x, y) < rf1 - 1e-3: body['PINION'].append(e)
    if owner[e] == 'GEAR' and math.hypot(x, y - aw) < rf2 - 1e-3: body['GEAR'].append(e)
print({k: len(v) for k, v in body.items()}, 'of', len(elems))
res = []
for l in L:
    if l.startswith('*SOLID SECTION, ELSET=PINION'):
        for g in ('PINION', 'GEAR'):
            res.append(f'*ELSET, ELSET=BODY_{g}')
            ids = body[g]
            for k in range(0, len(ids), 12):
                res.append(', '.join(map(str, ids[k:k + 12])))
            res.append(f'*ELSET, ELSET=TEETH_{g}')
            t = [e for e in elems if owner[e] == g and e not in set(ids)]
            for k in range(0, len(t), 12):
                res.append(', '.join(map(str, t[k:k + 12])))
        res.append('*MATERIAL, NAME=STIFF')
        res.append('*ELASTIC')
        res.append('2.060000e13, 0.300000')
        res.append('*SOLID SECTION, ELSET=TEETH_PINION, MATERIAL=STEEL')
        res.append('*SOLID SECTION, ELSET=BODY_PINION, MATERIAL=STIFF')
        continue
    if l.startswith('*SOLID SECTION, ELSET=GEAR'):
        res.append('*SOLID SECTION, ELSET=TEETH_GEAR, MATERIAL=STEEL')
        res.append('*SOLID SECTION, ELSET=BODY_GEAR, MATERIAL=STIFF')
        continue
    res.append(l)
open(out, 'w').write('\n'.join(res) + '\n')
