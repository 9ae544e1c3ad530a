"""rotorbeam.care: the library's Riccati solver (docs/riccati.md) on NumPy matrices."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from . import _rotorbeam
from ._errors import RiccatiError

__all__ = ["CareResult", "care", "solve_continuous_are", "care_relative_residual", "solve_riccati_differential"]


@dataclass(repr=False)
class CareResult:
    """The stabilizing solution X of AᵀX + XA − XBR⁻¹BᵀX + Q = 0 and how it was found.

    ``X`` (n×n, symmetric), ``K`` = R⁻¹BᵀX (m×n, u = −Kx); ``relative_residual`` =
    ‖AᵀX + XA − XGX + Q‖_F / (2‖AᵀX‖_F + ‖XGX‖_F + ‖Q‖_F); certificate flags: ``certificate``
    ("spectral-abscissa": max Re λ(A − BK) < 0 from a Schur form; "lyapunov": proven by
    Lyapunov's theorem in floating point), ``lyapunov_certified`` (that proof, tried on every
    result), ``closed_loop_spectral_abscissa`` [1/s]; ``method`` ("direct", "direct+refined",
    "newton", …), ``direct_route``, ``iterations``, ``seconds``, ``rcond_R``, ``rcond_U11``,
    ``hamiltonian_gap``. ``numpy.asarray(result)`` is X.
    """

    status: str
    ok: bool
    message: str
    X: np.ndarray
    K: np.ndarray
    relative_residual: float
    unrefined_relative_residual: float
    closed_loop_spectral_abscissa: float
    certificate: str
    lyapunov_certified: bool
    method: str
    direct_route: Optional[str]
    iterations: int
    chord_steps: int
    seconds: float
    rcond_R: float
    rcond_U11: float
    hamiltonian_gap: float
    residual_in_extended_precision: bool

    def __array__(self, dtype: Any = None) -> np.ndarray:
        return self.X if dtype is None else self.X.astype(dtype)

    def __repr__(self) -> str:
        return (f"<rotorbeam.CareResult {self.status}: n = {self.X.shape[0]}, relative residual "
                f"{self.relative_residual:.3g}, certificate {self.certificate}, method {self.method}>")


def _matrix(name: str, value: Any) -> np.ndarray:
    matrix = np.atleast_2d(np.asarray(value, dtype=float))
    if matrix.ndim != 2:
        raise ValueError(f"{name}: expected a matrix, got an array of shape {matrix.shape}")
    return np.asfortranarray(matrix)


def care(a: Any, b: Any, q: Any, r: Any, *, method: str = "direct", initial: Any = None,
         tolerance: Optional[float] = None, balanced: bool = True, route: str = "automatic",
         check: bool = True) -> CareResult:
    """Solves the continuous-time algebraic Riccati equation AᵀX + XA − XBR⁻¹BᵀX + Q = 0.

    The arguments are those of ``scipy.linalg.solve_continuous_are(a, b, q, r)``: A n×n,
    B n×m, Q n×n symmetric, R m×m symmetric positive definite (a scalar for m = 1).
    ``numpy.asarray(care(a, b, q, r))`` — or ``.X`` — is what SciPy returns;
    ``rotorbeam.solve_continuous_are`` is the exact drop-in.

    method     "direct": symplectic balancing, Hamiltonian Schur (SLICOT SB02MD) or, for an
               ill-conditioned R, QZ on the extended pencil (SB02OD), then Newton refinement.
               "newton" / "newton-kleinman": Newton–Kleinman from ``initial``, a stabilizing
               X0 (n×n) or gain K0 (m×n, u = −K0 x); falls back to the direct solve if the
               start is not stabilizing.
    tolerance  target relative residual (default 1e-12); ``balanced`` as SciPy's;
    route      "automatic", "hamiltonian-schur" or "extended-pencil-qz".
    check      raise RiccatiError (``.status`` the solver's reason, ``.result``) when no
               acceptable stabilizing solution is found; False returns the failed result.
    """
    A, B, Q, R = _matrix("a", a), _matrix("b", b), _matrix("q", q), _matrix("r", r)
    X0 = None if initial is None else _matrix("initial", initial)
    native = _rotorbeam.care(A, B, Q, R, method, X0, tolerance, bool(balanced), route)
    result = CareResult(**native)
    if check and not result.ok:
        raise RiccatiError(f"Riccati solve failed ({result.status}): {result.message}", result, result.status)
    return result


def solve_continuous_are(a: Any, b: Any, q: Any, r: Any, e: Any = None, s: Any = None,
                         balanced: bool = True) -> np.ndarray:
    """Drop-in for ``scipy.linalg.solve_continuous_are``: returns X (a RiccatiError, which is a
    numpy.linalg.LinAlgError, when there is no stabilizing solution). The generalized forms
    (``e``, ``s``) are not supported."""
    if e is not None or s is not None:
        raise NotImplementedError("rotorbeam.solve_continuous_are: the e= and s= forms are not supported; "
                                  "use scipy.linalg.solve_continuous_are for them")
    return care(a, b, q, r, balanced=balanced).X


def care_relative_residual(a: Any, b: Any, q: Any, r: Any, x: Any) -> float:
    """The relative residual of a symmetric X, as CareResult.relative_residual defines it
    (double precision; G = F Fᵀ with F = B L⁻ᵀ, R = L Lᵀ)."""
    return _rotorbeam.care_relative_residual(_matrix("a", a), _matrix("b", b), _matrix("q", q), _matrix("r", r),
                                             _matrix("x", x))


def solve_riccati_differential(a: Any, b: Any, q: Any, r: Any, qf: Any, t_f: float, times: Sequence[float], *,
                               method: str = "automatic") -> np.ndarray:
    """X(t) of the Riccati differential equation of the finite-horizon LQ problem,

        −dX/dt = AᵀX + XA − XBR⁻¹BᵀX + Q,   X(t_f) = Q_f,

    at each of ``times`` (in [0, t_f], any order): an array of shape (len(times), n, n); the
    gain at t is R⁻¹BᵀX(t) (docs/model.md §16). A, B, Q, R as for ``care`` (Q, R symmetric,
    R positive definite), Q_f n×n symmetric positive semidefinite, t_f > 0 [s]. As t_f → ∞,
    X(0) tends to ``solve_continuous_are(a, b, q, r)``.

    method  "automatic": the closed form about the CARE solution when one exists and its error
            estimate is small, else Hamiltonian (Davison–Maki) steps; "closed-form" or
            "hamiltonian-steps" to force one.

    Bad input raises ConfigError (a ValueError); a solution that escapes to infinity on the
    horizon (possible for an indefinite Q) raises RunError.
    """
    A, B, Q, R, Qf = _matrix("a", a), _matrix("b", b), _matrix("q", q), _matrix("r", r), _matrix("qf", qf)
    stack, _ = _rotorbeam.riccati_differential(A, B, Q, R, Qf, float(t_f), [float(t) for t in times], method)
    return stack
