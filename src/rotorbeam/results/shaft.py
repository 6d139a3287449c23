"""Results along the shaft: the harmonic response and the stress amplitudes.

Every array is in SI units (m, rad, N, N m, Pa, rad/s); the attribute docs say
which. Results compute nothing but simple derived quantities (magnitudes,
phases, decibels); the physics lives in :mod:`rotorbeam.analysis`. Each is
also data (:mod:`rotorbeam.results.tabular`): ``to_dataframe()``, ``to_xarray()``,
``save(path)``, :func:`rotorbeam.results.document` and a short ``repr``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorbeam.errors import plain
from rotorbeam.plotting import bode_figure, stress_figure
from rotorbeam.results.tabular import DataSpec, Tabular, Variable, position_coords

__all__ = ["WHIRL_NAMES", "ShaftResponse", "StressDistribution"]

#: The orbit's direction in words, indexed by :attr:`ShaftResponse.whirl` (+1, -1, 0).
WHIRL_NAMES = np.array(["straight", "forward", "backward"])


@dataclass(frozen=True, repr=False)
class ShaftResponse(Tabular):
    """Complex harmonic response at positions along the shaft, over spin speeds.

    Attributes
    ----------
    speed : ndarray, shape (N,)
        Spin speeds ``Omega``, rad/s.
    x : ndarray, shape (P,)
        Axial positions, m. A station where the shear force or bending moment
        jumps appears twice, first with ``side = -1`` (just left of it), then
        with ``side = +1`` (just right of it).
    side : ndarray of int, shape (P,)
        -1, 0 or +1: left of a station, inside a field, right of a station.
    W : ndarray of complex, shape (N, P)
        Lateral displacement ``w_y + j w_z`` of the forward whirl component ``A``,
        m: the whole motion for isotropic supports, ``w(t) = W exp(j Omega t)``.
    Psi : ndarray of complex, shape (N, P)
        Slope (bending rotation) ``psi_z + j psi_y`` of ``A``, rad.
    Q : ndarray of complex, shape (N, P)
        Shear force of ``A``, N.
    M : ndarray of complex, shape (N, P)
        Bending moment of ``A``, N m.
    W_backward, Psi_backward, Q_backward, M_backward : ndarray of complex, shape (N, P)
        The same of the backward whirl component ``B`` (zero for isotropic
        supports): ``w(t) = W exp(j Omega t) + conj(W_backward) exp(-j Omega t)``,
        an ellipse (docs/theory.md section 8).
    direction : str
        ``"forward"`` (whirl ``omega = +Omega``, the unbalance response) or
        ``"backward"`` (``omega = -Omega`` under the same load pattern).
    solver : str
        ``"assembled"`` or ``"chain"``.
    condition : ndarray, shape (N,)
        1-norm condition number at each speed: of the chain's 4x4 system, of the
        assembled sweep's final 4x4 system (the numpy path), or of the whole assembled
        system (the compiled path, an estimate: docs/theory.md section 6).
    warnings : tuple of str
        Numerical trouble met, in plain words.
    """

    speed: np.ndarray
    x: np.ndarray
    side: np.ndarray
    W: np.ndarray
    Psi: np.ndarray
    Q: np.ndarray
    M: np.ndarray
    W_backward: np.ndarray
    Psi_backward: np.ndarray
    Q_backward: np.ndarray
    M_backward: np.ndarray
    direction: str
    solver: str
    condition: np.ndarray
    warnings: tuple[str, ...] = ()

    @property
    def forward_amplitude(self) -> np.ndarray:
        """``|A|``: radius of the forward circular component, m, shape (N, P)."""
        return np.abs(self.W)

    @property
    def backward_amplitude(self) -> np.ndarray:
        """``|B|``: radius of the backward circular component, m (0 if isotropic)."""
        return np.abs(self.W_backward)

    @property
    def major(self) -> np.ndarray:
        """Semi-major axis of the orbit ``|A| + |B|``, m, shape (N, P)."""
        return self.forward_amplitude + self.backward_amplitude

    @property
    def minor(self) -> np.ndarray:
        """Semi-minor axis of the orbit ``||A| - |B||``, m, shape (N, P)."""
        return np.abs(self.forward_amplitude - self.backward_amplitude)

    @property
    def amplitude(self) -> np.ndarray:
        """Largest displacement over a revolution: the semi-major axis, m (``|W|``
        for isotropic supports), shape (N, P)."""
        return self.major

    @property
    def whirl(self) -> np.ndarray:
        """Direction of the orbit: +1 forward (``|A| > |B|``), -1 backward, 0 a line."""
        return np.sign(self.forward_amplitude - self.backward_amplitude).astype(int)

    @property
    def phase(self) -> np.ndarray:
        """``arg W`` of the forward component, rad in (-pi, pi], shape (N, P)."""
        return np.angle(self.W)

    @property
    def y(self) -> np.ndarray:
        """Phasor of ``w_y(t) = Re(Y exp(j Omega t))``: ``Y = A + B``, m."""
        return self.W + self.W_backward

    @property
    def z(self) -> np.ndarray:
        """Phasor of ``w_z(t) = Re(Z exp(j Omega t))``: ``Z = -j (A - B)``, m."""
        return -1j * (self.W - self.W_backward)

    @property
    def major_angle(self) -> np.ndarray:
        """Angle of the orbit's major axis from ``y`` towards ``z``, rad.

        The major axis lies where ``A exp(j Omega t)`` and ``conj(B) exp(-j Omega t)``
        align: at ``(arg A - arg B) / 2``.
        """
        return 0.5 * (np.angle(self.W) - np.angle(self.W_backward))

    @property
    def amplitude_db(self) -> np.ndarray:
        """The paper's ``20 log10(|W| / max |W|)``, dB, the maximum over the speeds
        at each position, shape (N, P)."""
        amplitude = self.amplitude
        peak = amplitude.max(axis=0, keepdims=True)
        with np.errstate(divide="ignore", invalid="ignore"):
            return 20.0 * np.log10(amplitude / peak)

    def _data(self) -> DataSpec:
        both = ("speed", "position")
        data = {
            "amplitude": Variable(both, self.amplitude, "m", "semi-major axis of the orbit, 0-pk"),
            "phase": Variable(both, self.phase, "rad", "arg W of the forward component"),
            "amplitude_db": Variable(
                both, self.amplitude_db, "dB", "20 log10(amplitude / its largest over the speeds)"
            ),
        }
        for name, unit, what in (
            ("W", "m", "displacement"),
            ("Psi", "rad", "slope"),
            ("Q", "N", "shear force"),
            ("M", "N m", "bending moment"),
        ):
            data[name] = Variable(both, self.W if name == "W" else getattr(self, name), unit, what)
            data[f"{name}_backward"] = Variable(
                both, getattr(self, f"{name}_backward"), unit, f"{what}, backward component"
            )
        y, z = self.y, self.z
        for name, values, unit, what in (
            ("forward_amplitude", self.forward_amplitude, "m", "|A|, forward component"),
            ("backward_amplitude", self.backward_amplitude, "m", "|B|, backward component"),
            ("major", self.major, "m", "semi-major axis of the orbit"),
            ("minor", self.minor, "m", "semi-minor axis of the orbit"),
            ("major_angle", self.major_angle, "rad", "major axis from y towards z"),
            ("y", y, "m", "phasor Y, w_y = Re(Y exp(j Omega t))"),
            ("z", z, "m", "phasor Z, w_z = Re(Z exp(j Omega t))"),
            ("y_amplitude", np.abs(y), "m", "|Y|, w_y = Re(Y exp(j Omega t))"),
            ("y_phase", np.angle(y), "rad", "arg Y"),
            ("z_amplitude", np.abs(z), "m", "|Z|"),
            ("z_phase", np.angle(z), "rad", "arg Z"),
        ):
            data[name] = Variable(both, values, unit, what)
        data["whirl"] = Variable(both, WHIRL_NAMES[self.whirl], "", "orbit's direction")
        data["condition"] = Variable(("speed",), self.condition, "1", "condition number")
        headline = ""
        if self.amplitude.size:
            k, p = np.unravel_index(int(np.argmax(self.amplitude)), self.amplitude.shape)
            headline = (
                f"largest amplitude {self.amplitude[k, p]:.4g} m at {self.speed[k]:.6g} rad/s, "
                f"x = {self.x[p]:.4g} m"
            )
        return DataSpec(
            title=f"unbalance response ({self.direction} whirl)",
            dims=both,
            coords={"speed": Variable(("speed",), self.speed, "rad/s", "spin speed")}
            | position_coords(self.x, self.side),
            data=data,
            attrs={"direction": self.direction, "solver": self.solver},
            headline=headline,
        )

    def plot(self, labels: object = None, **options: object):
        """Bode plot of every position (:func:`rotorbeam.plotting.bode_figure`)."""

        if labels is None:
            labels = [f"x = {x:.4g} m" for x in self.x]
        return bode_figure(self, labels, **options)

    def index(self, x: float, *, side: int = 1) -> int:
        """Column of position ``x`` (m); at a station, ``side`` picks -1 left or +1 right."""
        matches = np.flatnonzero(np.isclose(self.x, x, rtol=0.0, atol=1e-12 * max(1.0, abs(x))))
        if matches.size == 0:
            raise KeyError(f"x = {plain(x)!r} m is not among the response's positions")
        if matches.size == 1:
            return int(matches[0])
        pick = matches[self.side[matches] == side]
        return int(pick[0] if pick.size else matches[0])


@dataclass(frozen=True, repr=False)
class StressDistribution(Tabular):
    """Stress amplitudes along the shaft at one spin speed (the paper's eq. 19).

    Attributes
    ----------
    speed : float
        Spin speed, rad/s.
    x, side : ndarray, shape (P,)
        Positions (m) and sides as in :class:`ShaftResponse`.
    deflection : ndarray, shape (P,)
        Largest deflection over a revolution (the orbit's semi-major axis), m.
    moment : ndarray, shape (P,)
        Largest bending moment over a revolution, N m (``|M|`` if isotropic).
    shear : ndarray, shape (P,)
        Largest shear force over a revolution, N (``|Q|`` if isotropic).
    sigma : ndarray, shape (P,)
        Largest bending stress ``moment / W_b``, Pa.
    tau : ndarray, shape (P,)
        Largest average shear stress ``shear / S``, Pa.
    reduced : ndarray, shape (P,)
        Largest reduced (von Mises) stress over a revolution,
        ``max_t sqrt(sigma(t)^2 + 3 tau(t)^2)``, Pa (see
        :mod:`rotorbeam.analysis.stress`).
    direction, solver : str
        As in :class:`ShaftResponse`.
    warnings : tuple of str
        Numerical trouble met.
    """

    speed: float
    x: np.ndarray
    side: np.ndarray
    deflection: np.ndarray
    moment: np.ndarray
    shear: np.ndarray
    sigma: np.ndarray
    tau: np.ndarray
    reduced: np.ndarray
    direction: str
    solver: str
    warnings: tuple[str, ...] = ()

    @property
    def max_reduced(self) -> float:
        """Largest reduced stress amplitude, Pa."""
        return float(self.reduced.max())

    @property
    def x_max(self) -> float:
        """Where the largest reduced stress occurs, m."""
        return float(self.x[int(np.argmax(self.reduced))])

    def _data(self) -> DataSpec:
        along = ("position",)
        data = {
            name: Variable(along, getattr(self, name), unit, what)
            for name, unit, what in (
                ("deflection", "m", "largest deflection"),
                ("moment", "N m", "largest bending moment"),
                ("shear", "N", "largest shear force"),
                ("sigma", "Pa", "largest bending stress"),
                ("tau", "Pa", "largest average shear stress"),
                ("reduced", "Pa", "largest reduced (von Mises) stress"),
            )
        }
        return DataSpec(
            title=f"stress amplitudes at {self.speed:.6g} rad/s ({self.direction} whirl)",
            dims=along,
            coords=position_coords(self.x, self.side),
            data=data,
            attrs={
                "speed": self.speed,
                "direction": self.direction,
                "solver": self.solver,
                "max_reduced": self.max_reduced if self.reduced.size else None,
                "x_max": self.x_max if self.reduced.size else None,
            },
            attr_units={"speed": "rad/s", "max_reduced": "Pa", "x_max": "m"},
            headline=(
                f"largest reduced stress {self.max_reduced / 1e6:.4g} MPa at x = {self.x_max:.4g} m"
            ),
        )

    def plot(self, rotor, *, title: str = "", **options: object):
        """Stresses along the shaft (:func:`rotorbeam.plotting.stress_figure`)."""

        return stress_figure([self], [title or f"{self.speed:.6g} rad/s"], rotor, **options)
