#!/usr/bin/python3
"""Writes tests/data/state-example.dump: two snapshots of a periodic simple
cubic lattice of 27 spheres (r = 1/2, box [0,3)^3), each joined to its +x,
+y, +z neighbour (81 contacts, across the boundary by minimum image; the
file gives no branch vector, so the reader's minimum image is exercised).
Snapshot 0: normal forces 2, 1, 1 along x, y, z (sigma = diag(2,1,1),
p = 4/3, sigma_dev = 1, fabric I/3, C = C* = 6, nu = pi/6).
Snapshot 1: as 0, plus a tangential force 0.5 (along y) on the x contacts,
so that with mu = 0.25 the 27 strong x contacts slide (|ft| = 0.5 =
mu fn = 0.25*2) and the others stick; sigma gains sigma_yx = 27*0.5/27 =
0.5 (not symmetric: sxy = 0.25, sskew = 0.25).
Usage: tests/gen/state-example.py > tests/data/state-example.dump"""
print("# granum native dump: the example of granum-state(1)")
print("ITEM: FORMAT granum 1")
for step, ft in ((0, 0.0), (100, 0.5)):
    print("ITEM: TIMESTEP")
    print(step)
    print("ITEM: BOX pp pp pp")
    for _ in range(3):
        print("0 3")
    print("ITEM: PARTICLES 27 id x y z radius")
    ids = {}
    for x in range(3):
        for y in range(3):
            for z in range(3):
                k = 1 + 9 * x + 3 * y + z
                ids[(x, y, z)] = k
                print(k, x, y, z, 0.5)
    print("ITEM: CONTACTS 81 id1 id2 fx fy fz")
    for x in range(3):
        for y in range(3):
            for z in range(3):
                p = ids[(x, y, z)]
                print(ids[((x + 1) % 3, y, z)], p, 2, ft, 0)
                print(ids[(x, (y + 1) % 3, z)], p, 0, 1, 0)
                print(ids[(x, y, (z + 1) % 3)], p, 0, 0, 1)
