"""The element kinds that extend in one place. A new kind of purely
torsional body (fgmbs.elements.rotor), of mesh (fgmbs.elements.mesh), of
lateral support to ground
(fgmbs.elements.support) or of torsional coupling
(fgmbs.elements.coupling) is one module (its table, element, law,
linearisation, Exudyn items, result series) and one line here. A planet
bearing (fgmbs.elements.pin) is one module too; its keys are its
carrier's."""

from fgmbs.elements import backlash_coupling, bearing, mesh, rolling_bearing, rotor, shaft, spline

ROTOR_KINDS = (rotor.KIND,)
MESH_KINDS = (mesh.KIND,)

SUPPORT_KINDS = (bearing.KIND, rolling_bearing.KIND, spline.KIND)
COUPLING_KINDS = (shaft.KIND, backlash_coupling.KIND)
