import sys, re
inp, dat = sys.argv[1], sys.argv[2]
L = open(inp).read().splitlines()
# nodes
nodes = {}
i = 0
while i < len(L):
    if L[i].upper().startswith('*NODE') and not L[i].upper().startswith('*NODE PRINT'):
        i += 1
        while i < len(L) and not L[i].startswith('*'):
            v = L[i].split(',')
            nodes[int(v[0])] = (float(v[1]), float(v[2]), float(v[3]))
            i += 1
        continue
    i += 1
# pinion bore set
def nset(name):
    out = []
    for j, l in enumerate(L):
        if l.upper().startswith('*NSET') and ('NSET=' + name) in l.upper().replace(' ', ''):
            k = j + 1
            while not L[k].startswith('*'):
                out += [int(x) for x in L[k].split(',') if x.strip()]
                k += 1
    return out
pb = set(nset('NPINION_BORE'))
# centre: mean of bore nodes
xs = [nodes[n] for n in pb]
xc = sum(p[0] for p in xs) / len(xs); yc = sum(p[1] for p in xs) / len(xs)
# prescribed angle per step from a node's u_x and u_y
steps = []
cur = None
for l in L:
    if l.upper().startswith('*STEP'):
        cur = {}; steps.append(cur)
    m = re.match(r'\s*(\d+),\s*([12]),\s*[12],\s*(\S+)', l)
    if m and cur is not None and int(m.group(1)) in pb:
        cur.setdefault(int(m.group(1)), {})[int(m.group(2))] = float(m.group(3))
def angle(st):
    best = 0; num = 0; den = 0
    for n, d in st.items():
        x, y, _ = nodes[n]
        if 1 in d and 2 in d:
            # u = th (-(y-yc), x-xc)
            num += -d[1] * (y - yc) + d[2] * (x - xc); den += (y - yc) ** 2 + (x - xc) ** 2
    return num / den
th = [angle(s) for s in steps]
D = open(dat).read().splitlines()
T = []
for j, l in enumerate(D):
    if 'forces (fx,fy,fz) for set NPINION_BORE' in l:
        k = j + 2; t = 0
        while k < len(D) and D[k].strip():
            v = D[k].split(); n = int(v[0]); fx, fy = float(v[1]), float(v[2])
            x, y, _ = nodes[n]; t += (x - xc) * fy - (y - yc) * fx
            k += 1
        T.append(t)
rb1 = float(sys.argv[3])
print('angles', th, 'torques', T)
print('k', (T[1] - T[0]) / (rb1 ** 2 * (th[1] - th[0])))
