#!/bin/bash
# SPDX-License-Identifier: MIT
# Write the benchmark tine as an ASCII STL: a closed box LX x LY x LZ [m] with one corner at
# the origin of its own frame (12 triangles, outward normals by the right-hand rule);
# in.bench_tool moves it into place. Defaults: 10 mm thick (x), 50 mm wide (y), 0.3 m tall.
#   make_tine_stl.sh OUT.stl [LX LY LZ]
set -euo pipefail
out=${1:?usage: make_tine_stl.sh OUT.stl [LX LY LZ]}
awk -v lx="${2:-0.010}" -v ly="${3:-0.050}" -v lz="${4:-0.30}" '
  function corner(i) { return sprintf("%.6f %.6f %.6f", (i % 2) * lx, (int(i / 2) % 2) * ly, int(i / 4) * lz) }
  function facet(n, a, b, c) {
    printf "  facet normal %s\n    outer loop\n", n
    printf "      vertex %s\n      vertex %s\n      vertex %s\n", corner(a), corner(b), corner(c)
    printf "    endloop\n  endfacet\n"
  }
  function face(n, a, b, c, d) { facet(n, a, b, c); facet(n, a, c, d) }  # quad a-b-c-d, counter-clockwise from outside
  BEGIN {
    print "solid tine"
    face("0 0 -1", 0, 2, 3, 1); face("0 0 1", 4, 5, 7, 6)   # bottom, top
    face("0 -1 0", 0, 1, 5, 4); face("0 1 0", 2, 6, 7, 3)   # y = 0, y = ly
    face("-1 0 0", 0, 4, 6, 2); face("1 0 0", 1, 3, 7, 5)   # x = 0, x = lx
    print "endsolid tine"
  }' > "$out"
