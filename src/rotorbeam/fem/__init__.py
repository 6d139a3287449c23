"""Finite-element reference model of a rotor: Timoshenko beam elements on a mesh.

The exact solvers of rotorbeam need no mesh; this module is the independent,
classical check on them. Each uniform field of the rotor's
:func:`~rotorbeam.layout.layout` is cut into equal Timoshenko beam elements with
interdependent (shear-locking-free) cubic interpolation (Przemieniecki 1968;
Friswell et al. 2010, *Dynamics of Rotating Machines*, section 5.4). Two complex
degrees of freedom per node, in the complex coordinates and sign convention of
docs/theory.md: the lateral displacement ``W`` (m) and the rotation ``Psi`` (rad,
``Psi = dW/dx`` for Euler-Bernoulli), with harmonic motion ``exp(j omega t)`` at
the signed whirl frequency ``omega`` (``> 0`` forward, ``< 0`` backward) and spin
speed ``Omega``. The dynamic matrix is

    D(omega, Omega) = K + j omega C - omega^2 M + Omega omega Gp

with the stiffness ``K`` (shaft and finite bearing stiffness on ``W``), the mass
``M`` (translational and rotary inertia of the shaft, disk mass on ``W`` and
diametral inertia ``J_d`` on ``Psi``), the polar matrix ``Gp`` (the rotary-inertia
element matrix with ``rho I_p`` in place of ``rho I``, plus the disks' ``J_p`` on
``Psi``) and the damping ``C`` (bearing damping on ``W``). A rigid support
(``k = inf``) removes the ``W`` of its node. This discretises the field
equations

    k G S (W'' - Psi') + rho S omega^2 W = 0
    E I Psi'' + k G S (W' - Psi) + rho (I omega^2 - I_p Omega omega) Psi = 0

and the station rule of docs/theory.md section 4; ``D u = F`` with the unbalance
force ``F = m e Omega^2 exp(j phase)`` on the ``W`` of the disk's node.

Element matrices, DOFs ``[W1, Psi1, W2, Psi2]``, ``Phi = 12 E I / (k G S L^2)``
(0 for the Rayleigh and Euler-Bernoulli beams)::

    K   = EI / ((1 + Phi) L^3) [[12, 6L, -12, 6L], [6L, (4 + Phi) L^2, -6L, (2 - Phi) L^2],
                                [-12, -6L, 12, -6L], [6L, (2 - Phi) L^2, -6L, (4 + Phi) L^2]]
    M_t = rho S L / (840 (1 + Phi)^2) [[m1, m2 L, m3, -m4 L], [m2 L, m5 L^2, m4 L, -m6 L^2],
                                       [m3, m4 L, m1, -m2 L], [-m4 L, -m6 L^2, -m2 L, m5 L^2]]
    M_r = rho I / (30 L (1 + Phi)^2) [[36, m7 L, -36, m7 L], [m7 L, m8 L^2, -m7 L, m9 L^2],
                                      [-36, -m7 L, 36, -m7 L], [m7 L, m9 L^2, -m7 L, m8 L^2]]

    m1 = 312 + 588 Phi + 280 Phi^2    m2 = 44 + 77 Phi + 35 Phi^2
    m3 = 108 + 252 Phi + 140 Phi^2    m4 = 26 + 63 Phi + 35 Phi^2
    m5 = 8 + 14 Phi + 7 Phi^2         m6 = 6 + 14 Phi + 7 Phi^2
    m7 = 3 - 15 Phi                   m8 = 4 + 5 Phi + 10 Phi^2     m9 = -1 - 5 Phi + 5 Phi^2

General supports (docs/theory.md section 8)
-------------------------------------------
The supports come from :meth:`~rotorbeam.layout.Layout.support_terms` at the spin
speed of each call (tabulated bearings change with spin): per station the complex
direct parts ``K_d, C_d, M_d`` (on ``w``) and conjugate parts ``K_c, C_c, M_c`` (on
``conj(w)``). With every ``K_c = C_c = M_c = 0`` (isotropic, possibly with
skew-symmetric cross-coupling ``kyz = -kzy = q``, ``K_d = k - j q``: ``K`` is then
complex and not symmetric) the ``ndof`` unknowns above suffice. Otherwise forward
and backward whirl couple: the motion at one signed whirl frequency is
``w = A exp(j omega t) + conj(B exp(j omega t))``; ``A`` obeys the equations at
``(omega, +Omega)`` with the direct supports, ``B`` those at ``(omega, -Omega)``
with their conjugates, and the supports couple them::

    D2 = [[D(omega, +Omega) + S_d,  S_c], [conj(S_c),  D(omega, -Omega) + conj(S_d)]]

``S_d = K_d + j omega C_d - omega^2 M_d``, ``S_c = K_c + j omega C_c - omega^2 M_c`` on
the supported ``W``. This package implements this *doubled complex form* (it reuses
the shaft matrices unchanged). It is unitarily equivalent to the real-coordinate
form with 4 DOF per node (``q = [w_y, psi_y, w_z, psi_z]``): per DOF pair
``[A, B] = T [y, z]`` with ``T = [[1, j], [1, -j]] / sqrt(2)`` (``y = (A + B) /
sqrt(2)``, ``z = -j (A - B) / sqrt(2)`` up to the common factor), and
``T D_real T^H = D2``, so both have the same eigenvalues, and a forced response maps
one to one. The roots of a real rotor come in pairs ``omega``, ``-conj(omega)`` that
are the same motion; each is reported once (``Re omega > 0``) and classified
forward, backward, mixed or planar from its eigenvector. ``tests/fem`` checks the
equivalence against a real-coordinate model built independently.

Supports that move (docs/theory.md section 13)
----------------------------------------------
A bearing on a pedestal adds the pedestal's displacement as one more unknown (kind
``"P"``, after the shaft's): the bearing's matrices act between the shaft's ``W`` and
it, the pedestal's mass, stiffness and damping between it and ground. A magnetic
bearing adds its controller's states (kind ``"C"``: the integral, the filtered
derivative, the lagged current) as first-order unknowns without mass. A whirl table is
taken at the whirl frequency ``Omega`` (synchronous). A foundation given by measured
receptances is refused (it has no values at complex frequencies).

The element is exact for static nodal loads. Frequencies converge like ``h^4``
for the Rayleigh and Euler-Bernoulli beams (``Phi = 0``: the Hermite cubic
element). For the Timoshenko beam the static shape functions make the shear
strain constant in each element, so the frequency error is
``C2 h^2 + O(h^4)`` with a small ``C2`` (``rho omega^2 / (24 k G)`` relative, at zero
spin): at mode 1 of a 1 m, 50 mm steel shaft 5e-7 on 64 elements.
``tests/fem/test_fem_eigen.py`` checks all three statements and derives ``C2``.
"""

from rotorbeam.fem.assembly import Direction, FEModel, dynamic_matrix, fe_model
from rotorbeam.fem.eigen import (
    CriticalSpeeds,
    WhirlEigenvalues,
    all_critical_speeds,
    classified_critical_speeds,
    classify,
    count_critical_speeds_below,
    synchronous_critical_speeds,
)
from rotorbeam.fem.elements import element_matrices
from rotorbeam.fem.response import NodalResponse, unbalance_response
from rotorbeam.fem.whirl import whirl_eigenvalues

__all__ = [
    "all_critical_speeds",
    "CriticalSpeeds",
    "Direction",
    "FEModel",
    "NodalResponse",
    "WhirlEigenvalues",
    "classified_critical_speeds",
    "classify",
    "count_critical_speeds_below",
    "dynamic_matrix",
    "element_matrices",
    "fe_model",
    "synchronous_critical_speeds",
    "unbalance_response",
    "whirl_eigenvalues",
]
