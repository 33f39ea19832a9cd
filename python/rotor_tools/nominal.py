"""The docs/model.md section 3 defaults of RotorAuxBearing, the numbers the checks compare against
(the FMU's parameter names in brackets)."""

import math

M = 3.36  # rotor mass (rotor.m, kg)
E = 2.92e-5  # unbalance eccentricity (rotor.e, m)
C = 3.0e-4  # radial clearance (clearance, m)
K1 = 2.467e6  # support stiffness (amb.k, N/m)
D1 = 100.0  # support damping (amb.d, N s/m)
KH = 2.4e9  # Hertz contact stiffness (contact.kH, N/m^1.5)
KC = 1.0e7  # linear contact stiffness (contact.kc, N/m)
R = 9.7e-3  # rotor radius (rotor.R, m)
OMEGA_N = math.sqrt(K1 / M)  # 856.870 rad/s
ZETA = D1 / (2.0 * math.sqrt(K1 * M))  # 0.0173666
