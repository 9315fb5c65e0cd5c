"""The element kinds that extend in one place. A new kind of lateral
support to ground (fgmbs.elements.support) or of torsional coupling
(fgmbs.elements.coupling) is one module (its table, element, law,
linearisation, Exudyn items) and one line here."""

from fgmbs.elements import backlash_coupling, bearing, rolling_bearing, shaft, spline

SUPPORT_KINDS = (bearing.KIND, rolling_bearing.KIND, spline.KIND)
COUPLING_KINDS = (shaft.KIND, backlash_coupling.KIND)
