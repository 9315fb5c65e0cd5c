"""The only unit conversions of fgmbs. Model files use the unit named at the
end of each key (`backlash_um`, `stiffness_N_per_mm`); inside the package
every quantity is SI."""

import math

MM = 1e-3  # [m] per mm
UM = 1e-6  # [m] per µm
N_PER_MM = 1e3  # [N/m] per N/mm
GPA = 1e9  # [Pa] per GPa
DEG = math.pi / 180.0  # [rad] per degree
RPM = 2.0 * math.pi / 60.0  # [rad/s] per r/min
