#!/bin/sh
# FE flank forces at the corner positions: the fe-check deck of a position
# (run directory of fe.csv's command, README) with a *SECTION PRINT (SOF: the
# force of the element stresses on a surface) of each of the four pinion flank
# surfaces S0..S3 added to both load steps, rerun with CalculiX; prints the
# force of each flank at both steps (time 1: half the approach, time 2: T_hi).
# At 4.97 deg S1 is the pair on the path (k = 0) and S2 the leaving pair's
# tip corner (k = 1); at 11.79 deg S1 the pair on the path, S0 the entering
# pair (k = -1) touched by the gear's tip corner.
# Usage: sh fe_corner_shares.sh RUNDIR POS WORKDIR  (about 5 min of CalculiX, one thread)
set -e
R=$1; P=$2; W=${3:-corner_shares}
mkdir -p "$W"
python3 - "$R/pos$P.inp" "$W/pos$P.inp" <<'PY'
import sys
s = open(sys.argv[1]).read()
add = ''.join(f'*SECTION PRINT, SURFACE=S{i}, NAME=SP{i}\nSOF\n' for i in range(4))
open(sys.argv[2], 'w').write(s.replace('*END STEP\n', add + '*END STEP\n'))
PY
(cd "$W" && OMP_NUM_THREADS=1 nice -n 19 ccx -i pos$P > pos$P.log)
python3 - "$W/pos$P.dat" <<'PY'
import sys, re, math
L = open(sys.argv[1]).read().splitlines()
for i, l in enumerate(L):
    m = re.match(r'\s*statistics for surface set (S\d) and time\s+(\S+)', l)
    if m:
        v = [float(x) for x in L[i + 4].split()]
        print(m.group(1), 'time', float(m.group(2)), 'force %.1f N' % math.hypot(v[0], v[1]))
PY
