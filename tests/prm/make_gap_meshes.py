#!/usr/bin/env python3
"""Write gap-stator.msh (annulus 0.05 < r < 0.1) and gap-rotor.msh
(0.1001 < r < 0.12) in Gmsh 2.2 ASCII format: two parts whose interfaces are
1e-4 m apart, for the test of the interface gap check. Boundary ids are the
physical tags of the boundary lines (10 interface, 0 outer wall, 1 inner)."""
import math


def annulus(path, r0, r1, n_around, id0, id1):
    nodes = []
    for k, r in enumerate((r0, r1)):
        for l in range(n_around):
            phi = 2 * math.pi * l / n_around
            nodes.append((r * math.cos(phi), r * math.sin(phi)))
    elems = []
    for l in range(n_around):
        l1 = (l + 1) % n_around
        # counter-clockwise quadrilateral
        elems.append((3, 0, (l + 1, n_around + l + 1, n_around + l1 + 1, l1 + 1)))
    for l in range(n_around):
        l1 = (l + 1) % n_around
        elems.append((1, id0, (l + 1, l1 + 1)))
        elems.append((1, id1, (n_around + l + 1, n_around + l1 + 1)))
    with open(path, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(nodes))
        for i, (x, y) in enumerate(nodes):
            f.write("%d %.17g %.17g 0\n" % (i + 1, x, y))
        f.write("$EndNodes\n$Elements\n%d\n" % len(elems))
        for i, (t, tag, v) in enumerate(elems):
            f.write("%d %d 2 %d %d %s\n" % (i + 1, t, tag, tag, " ".join(map(str, v))))
        f.write("$EndElements\n")


annulus("gap-stator.msh", 0.05, 0.1, 24, 1, 10)
annulus("gap-rotor.msh", 0.1001, 0.12, 32, 10, 0)
