# periodic.py -- the YADE run of tests/tools/yade.sh: a small periodic
# packing (148 spheres, radii 0.45 +- 30 %), compressed isotropically by the
# cell's velocity gradient, then sheared with a gradient whose off-diagonal
# entries are above the diagonal (so that hSize stays upper triangular, the
# form granum's triclinic box takes, and interactions cross the periodic
# boundaries: cellDist != 0).  Writes the dump with granum_export.write()
# and YADE's own utils.getStress(), avgNumInteractions() and fabricTensor()
# with repr() (every digit) for the test to compare granum's against.
#   yade -n -x periodic.py EXPORTER_DIR OUT.dump REF.txt
import sys
sys.path.insert(0, sys.argv[1])
from yade import pack, utils
from granum_export import write
O.periodic = True
O.cell.hSize = Matrix3(6, 0, 0, 0, 6, 0, 0, 0, 6)
sp = pack.SpherePack()
sp.makeCloud((0, 0, 0), (6, 6, 6), rMean=.45, rRelFuzz=.3, periodic=True, seed=1)
sp.toSimulation()
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                             [Law2_ScGeom_FrictPhys_CundallStrack()]),
             NewtonIntegrator(damping=.4)]
O.dt = .5 * PWaveTimeStep()
O.cell.velGrad = Matrix3(-.2, .1, 0, 0, -.2, 0, 0, 0, -.2)
O.run(1500, True)
O.cell.velGrad = Matrix3(0, .05, .02, 0, 0, .03, 0, 0, 0)
O.run(300, True)
write(O, sys.argv[2], velocities=False)
s = utils.getStress()
F = utils.fabricTensor()[0]
with open(sys.argv[3], "w") as f:
    f.write("nbodies %d\n" % len(O.bodies))
    f.write("Z %r\n" % utils.avgNumInteractions())
    for nm, M in (("s", s), ("F", F)):
        for a in range(3):
            for b in range(3):
                f.write("%s%d%d %r\n" % (nm, a, b, M[a][b]))
    f.write("hSize %r\n" % (O.cell.hSize,))
    f.write("ncelldist %d\n" % sum(1 for i in O.interactions if i.isReal and i.cellDist != Vector3i(0,0,0)))
    f.write("nneg %d\n" % sum(1 for i in O.interactions if i.isReal and i.geom.penetrationDepth < 0))
