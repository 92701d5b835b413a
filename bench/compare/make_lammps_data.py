#!/usr/bin/env python3
"""Write the LAMMPS data file of the granular comparison (same lattice as
bench/bench_compare_granular.cpp): 141 x 164 discs, R = 0.5 mm, spacing 0.999 * 2R."""
import math, sys
r, a = 5e-4, 2 * 5e-4 * 0.999
pts = [((i + 0.5 * (j % 2)) * a, j * a * math.sqrt(3) / 2) for j in range(164) for i in range(141)]
out = sys.argv[1] if len(sys.argv) > 1 else "granular.data"
xs = [p[0] for p in pts]; ys = [p[1] for p in pts]
with open(out, "w") as f:
    f.write("hfdem granular comparison\n\n%d atoms\n1 atom types\n\n" % len(pts))
    f.write("%g %g xlo xhi\n%g %g ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n"
            % (min(xs) - 0.01, max(xs) + 0.01, min(ys) - 0.01, max(ys) + 0.01))
    # density: LAMMPS 2D sphere mass uses 4/3 pi r^3 rho; pick rho so m = 2500 * pi r^2 (unit thickness)
    rho = 2500 * math.pi * r * r / (4.0 / 3.0 * math.pi * r ** 3)
    for k, (x, y) in enumerate(pts, 1):
        f.write("%d 1 %.17g %.17g %.17g %.17g 0\n" % (k, 2 * r, rho, x, y))
