"""Reads the nodes and the elements of a CalculiX deck written by
`geardyn fe-check --dim 3` (C3D15 wedges, continuation lines joined).

read_deck(path) -> (lines, nodes, elems, owner):
  lines  the deck's lines;
  nodes  {id: (x, y, z)} [m];
  elems  {id: [node ids]};
  owner  {element id: ELSET name of its *ELEMENT block}.
"""


def read_deck(path):
    lines = open(path).read().splitlines()
    nodes, elems, owner = {}, {}, {}
    i = 0
    while i < len(lines):
        u = lines[i].upper()
        if u.startswith('*NODE') and not u.startswith(('*NODE PRINT', '*NODE FILE')):
            i += 1
            while i < len(lines) and not lines[i].startswith('*'):
                v = lines[i].split(',')
                nodes[int(v[0])] = tuple(map(float, v[1:4]))
                i += 1
            continue
        if u.startswith('*ELEMENT'):
            elset = u.split('ELSET=')[1].strip() if 'ELSET=' in u else ''
            i += 1
            cur = None
            while i < len(lines) and not lines[i].startswith('*'):
                v = [x for x in lines[i].split(',') if x.strip()]
                if cur is None or len(elems[cur]) >= 15:
                    cur = int(v[0])
                    elems[cur] = [int(x) for x in v[1:]]
                    owner[cur] = elset
                else:
                    elems[cur] += [int(x) for x in v]
                i += 1
            continue
        i += 1
    return lines, nodes, elems, owner


def centroid(nodes, elem):
    """Mean of the six corner nodes of a C3D15 wedge."""
    c = [nodes[n] for n in elem[:6]]
    return tuple(sum(p[k] for p in c) / 6 for k in range(3))
