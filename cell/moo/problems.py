"""Built-in test problems.

Two objectives, with the bounds of Deb et al. (2002, NSGA-II paper, Table I): SCH, KUR, FON, ZDT1,
ZDT2 (non-convex), ZDT3 (disconnected), ZDT4 (multimodal), ZDT6. Three objectives (Deb, Thiele,
Laumanns & Zitzler 2002, scalable to any n_obj): DTLZ1 (linear front, multimodal), DTLZ2
(spherical), DTLZ3 (spherical, multimodal), DTLZ4 (spherical, biased density), DTLZ7 (four
disconnected pieces).

Each gives its true Pareto front `pareto_front(n)`, float (·, n_obj): for two objectives n points
spread evenly along the front (by arc length in objective space, gaps between disconnected pieces
excluded), analytic where it exists, KUR's numerical (see `KUR`); for three or more, a uniform
simplex lattice of at least n points mapped onto the front (DTLZ7: the non-dominated points of a
grid of about 4n, g = 1).
"""

from __future__ import annotations

import importlib.resources
import itertools
import math

import numpy as np

from cell.errors import InputError, UnknownName
from cell.moo.problem import Problem

#: Points of the dense curve the fronts are resampled from.
_DENSE = 20001


def resample_front(P: np.ndarray, n: int) -> np.ndarray:
    """n points of a dense front P (sorted along the curve), evenly spaced by arc length.

    Steps longer than 50× the median step are gaps between pieces and count as zero length; the
    points returned are rows of P (nearest by arc length), so each lies exactly on the front.
    """
    n = int(n)
    if n < 1:
        raise InputError(f"n must be a positive number of front points, got {n}")
    step = np.linalg.norm(np.diff(P, axis=0), axis=1)
    step[step > 50 * np.median(step)] = 0.0
    s = np.concatenate([[0.0], np.cumsum(step)])
    if n == 1:
        return P[[0]].copy()
    targets = np.linspace(0.0, s[-1], n)
    idx = np.clip(np.searchsorted(s, targets), 0, len(P) - 1)
    prev = np.clip(idx - 1, 0, len(P) - 1)
    idx = np.where(np.abs(s[prev] - targets) < np.abs(s[idx] - targets), prev, idx)
    return P[idx].copy()


def _nd_curve(F: np.ndarray) -> np.ndarray:
    """The non-dominated part of a dense two-objective curve, sorted by f1."""
    from cell.moo.dominance import non_dominated

    F = F[non_dominated(F)]
    return F[np.argsort(F[:, 0], kind="stable")]


class SCH(Problem):
    """Schaffer's problem: f1 = x², f2 = (x − 2)², x ∈ [−10³, 10³]. Front: x ∈ [0, 2]."""

    name = "SCH"

    def __init__(self):
        super().__init__(1, 2, -1e3, 1e3)

    def _evaluate(self, X):
        x = X[:, 0]
        F = np.empty((len(X), 2))
        np.square(x, out=F[:, 0])
        np.square(x - 2.0, out=F[:, 1])
        return F

    def pareto_front(self, n: int = 1000) -> np.ndarray:
        x = np.linspace(0.0, 2.0, _DENSE)
        return resample_front(np.column_stack([x**2, (x - 2.0) ** 2]), n)


class FON(Problem):
    """Fonseca–Fleming: fᵢ = 1 − exp(−Σⱼ (xⱼ ∓ 1/√3)²), 3 variables in [−4, 4].

    Front: x₁ = x₂ = x₃ = t, t ∈ [−1/√3, 1/√3].
    """

    name = "FON"

    def __init__(self):
        super().__init__(3, 2, -4.0, 4.0)

    def _evaluate(self, X):
        a = 1.0 / np.sqrt(3.0)
        F = np.empty((len(X), 2))
        F[:, 0] = ((X - a) ** 2).sum(axis=1)
        F[:, 1] = ((X + a) ** 2).sum(axis=1)
        np.negative(F, out=F)
        np.exp(F, out=F)
        return np.subtract(1.0, F, out=F)

    def pareto_front(self, n: int = 1000) -> np.ndarray:
        a = 1.0 / np.sqrt(3.0)
        t = np.linspace(-a, a, _DENSE)
        X = np.repeat(t[:, None], 3, axis=1)
        return resample_front(self._evaluate(X)[::-1], n)


class KUR(Problem):
    """Kursawe: f1 = Σ_{i<3} −10 exp(−0.2 √(xᵢ² + xᵢ₊₁²)), f2 = Σ |xᵢ|^0.8 + 5 sin(xᵢ³), x ∈ [−5, 5]³.

    Its front has no closed form and is disconnected (an isolated point at x = 0 and three pieces).
    `pareto_front` is numerical: the package data file `kur_front.csv` holds decision vectors found
    by long runs of this engine (its header says how); their objective values are recomputed here,
    filtered to the non-dominated ones and resampled by arc length.
    """

    name = "KUR"

    def __init__(self):
        super().__init__(3, 2, -5.0, 5.0)

    def _evaluate(self, X):
        r = np.sqrt(X[:, :-1] ** 2 + X[:, 1:] ** 2)
        F = np.empty((len(X), 2))
        F[:, 0] = (-10.0 * np.exp(-0.2 * r)).sum(axis=1)
        F[:, 1] = (np.abs(X) ** 0.8 + 5.0 * np.sin(X**3)).sum(axis=1)
        return F

    def pareto_front(self, n: int = 1000) -> np.ndarray:
        with importlib.resources.files("cell.moo").joinpath("kur_front.csv").open() as fh:
            X = np.loadtxt(fh, delimiter=",", comments="#", skiprows=8, ndmin=2)
        return resample_front(_nd_curve(self._evaluate(X)), n)


class _ZDT(Problem):
    """Zitzler–Deb–Thiele problems: f1 = f1(x₁), f2 = g·h(f1, g), front at g = 1."""

    def __init__(self, n_var: int, xl=0.0, xu=1.0):
        super().__init__(n_var, 2, xl, xu)

    def _g(self, X):
        return 1.0 + 9.0 * X[:, 1:].sum(axis=1) / (self.n_var - 1)

    def _f1(self, X):
        return X[:, 0]

    def _evaluate(self, X):
        F = np.empty((len(X), 2))
        F[:, 0] = f1 = self._f1(X)
        g = self._g(X)
        np.multiply(g, self._h(f1, g), out=F[:, 1])
        return F

    def _front_f1(self):
        return np.linspace(0.0, 1.0, _DENSE)

    def pareto_front(self, n: int = 1000) -> np.ndarray:
        f1 = self._front_f1()
        P = np.column_stack([f1, self._h(f1, np.ones_like(f1))])
        return resample_front(_nd_curve(P), n)


class ZDT1(_ZDT):
    """ZDT1: 30 variables in [0, 1], g = 1 + 9 Σ_{i≥2} xᵢ/(n−1), h = 1 − √(f1/g). Front f2 = 1 − √f1."""

    name = "ZDT1"

    def __init__(self, n_var: int = 30):
        super().__init__(n_var)

    def _h(self, f1, g):
        return 1.0 - np.sqrt(f1 / g)


class ZDT2(_ZDT):
    """ZDT2: as ZDT1 with h = 1 − (f1/g)². Front f2 = 1 − f1² (non-convex)."""

    name = "ZDT2"

    def __init__(self, n_var: int = 30):
        super().__init__(n_var)

    def _h(self, f1, g):
        return 1.0 - (f1 / g) ** 2


class ZDT3(_ZDT):
    """ZDT3: as ZDT1 with h = 1 − √(f1/g) − (f1/g) sin(10π f1). Front: five disconnected pieces."""

    name = "ZDT3"

    def __init__(self, n_var: int = 30):
        super().__init__(n_var)

    def _h(self, f1, g):
        return 1.0 - np.sqrt(f1 / g) - (f1 / g) * np.sin(10.0 * np.pi * f1)

    def _front_f1(self):
        return np.linspace(0.0, 0.852, 200001)


class ZDT4(_ZDT):
    """ZDT4: 10 variables, x₁ ∈ [0, 1], others in [−5, 5], g = 1 + 10(n−1) + Σ (xᵢ² − 10 cos 4πxᵢ).

    Multimodal (21⁹ local fronts). Front as ZDT1: f2 = 1 − √f1.
    """

    name = "ZDT4"

    def __init__(self, n_var: int = 10):
        super().__init__(n_var, np.r_[0.0, np.full(n_var - 1, -5.0)], np.r_[1.0, np.full(n_var - 1, 5.0)])

    def _g(self, X):
        Y = X[:, 1:]
        return 1.0 + 10.0 * (self.n_var - 1) + (Y**2 - 10.0 * np.cos(4.0 * np.pi * Y)).sum(axis=1)

    def _h(self, f1, g):
        return 1.0 - np.sqrt(f1 / g)


class ZDT6(_ZDT):
    """ZDT6: 10 variables in [0, 1], f1 = 1 − exp(−4x₁) sin⁶(6πx₁), g = 1 + 9 (Σ_{i≥2} xᵢ/9)^0.25,
    h = 1 − (f1/g)². Front f2 = 1 − f1², f1 ∈ [0.2807753191, 1] (non-uniform density along it).
    """

    name = "ZDT6"

    def __init__(self, n_var: int = 10):
        super().__init__(n_var)

    def _f1(self, X):
        x = X[:, 0]
        return 1.0 - np.exp(-4.0 * x) * np.sin(6.0 * np.pi * x) ** 6

    def _g(self, X):
        return 1.0 + 9.0 * (X[:, 1:].sum(axis=1) / (self.n_var - 1)) ** 0.25

    def _h(self, f1, g):
        return 1.0 - (f1 / g) ** 2

    def _front_f1(self):
        return np.linspace(0.2807753191, 1.0, _DENSE)


def simplex_lattice(n_obj: int, n: int) -> np.ndarray:
    """The smallest uniform lattice of the unit simplex (Das & Dennis) with at least n points.

    Returns (p, n_obj) float, rows >= 0 summing to 1, p = C(H + n_obj − 1, n_obj − 1) >= n.
    """
    n = int(n)
    if n < 1:
        raise InputError(f"n must be a positive number of front points, got {n}")
    H = 1
    while math.comb(H + n_obj - 1, n_obj - 1) < n:
        H += 1
    # compositions of H into n_obj parts: choose n_obj − 1 bar positions among H + n_obj − 1
    bars = np.array(list(itertools.combinations(range(H + n_obj - 1), n_obj - 1)), dtype=float)
    edges = np.column_stack([np.full(len(bars), -1.0), bars, np.full(len(bars), H + n_obj - 1.0)])
    return (np.diff(edges, axis=1) - 1.0) / H


class _DTLZ(Problem):
    """DTLZ problems: x = (position (n_obj − 1 variables), distance (k variables)), all in [0, 1]."""

    def __init__(self, n_obj: int, k: int):
        if int(n_obj) < 2:
            raise InputError(f"n_obj must be >= 2 for {self.name}, got {n_obj!r}")
        super().__init__(int(n_obj) - 1 + int(k), n_obj, 0.0, 1.0)

    def _g_rastrigin(self, Y):
        """DTLZ1's and DTLZ3's multimodal g: 100 (k + Σ ((y − ½)² − cos 20π(y − ½))); 0 at y = ½."""
        Y = Y - 0.5
        c = np.cos(np.multiply(Y, 20.0 * np.pi))
        Y *= Y
        Y -= c
        g = Y.sum(axis=1)
        g += Y.shape[1]
        g *= 100.0
        return g

    @staticmethod
    def _g_sphere(Y):
        """DTLZ2's g: Σ (y − ½)²; 0 at y = ½."""
        Y = Y - 0.5
        Y *= Y
        return Y.sum(axis=1)

    @staticmethod
    def _products(a, b):
        """F (n, M): fᵢ = Π_{j < M−1−i} aⱼ · b_{M−1−i} (no b for i = 0), from a, b (n, M − 1); the
        shape of every DTLZ front (DTLZ1: a = p, b = 1 − p; the sphere: cos and sin of p π/2).
        In-place columns: a few µs less than cumprod and reversed copies, the same products."""
        n, m = a.shape
        F = np.empty((n, m + 1))
        F[:, m] = 1.0
        for j in range(m):
            np.multiply(F[:, m - j], a[:, j], out=F[:, m - 1 - j])
        F[:, 1:] *= b[:, ::-1]
        return F

    def _sphere(self, P, g):
        """fᵢ = (1 + g) Π_{j < M−1−i} cos(pⱼ π/2) · sin(p_{M−1−i} π/2) (no sine for i = 0): ‖f‖ = 1 + g."""
        A = np.multiply(P, 0.5 * np.pi)
        F = self._products(np.cos(A), np.sin(A))
        F *= (1.0 + g)[:, None]
        return F

    def _sphere_front(self, n):
        W = simplex_lattice(self.n_obj, n)
        return W / np.linalg.norm(W, axis=1, keepdims=True)


class DTLZ1(_DTLZ):
    """DTLZ1: fᵢ = ½ (1 + g) Π_{j < M−1−i} pⱼ · (1 − p_{M−1−i}), g multimodal (11^k − 1 local
    fronts); k = 5. Front: the simplex Σ fᵢ = ½."""

    name = "DTLZ1"

    def __init__(self, n_obj: int = 3, k: int = 5):
        super().__init__(n_obj, k)

    def _evaluate(self, X):
        M = self.n_obj
        P = X[:, : M - 1]
        F = self._products(P, 1.0 - P)
        F *= (0.5 * (1.0 + self._g_rastrigin(X[:, M - 1:])))[:, None]
        return F

    def pareto_front(self, n: int = 1000) -> np.ndarray:
        return 0.5 * simplex_lattice(self.n_obj, n)


class DTLZ2(_DTLZ):
    """DTLZ2: spherical, g = Σ (y − ½)²; k = 10. Front: the unit sphere's positive orthant."""

    name = "DTLZ2"

    def __init__(self, n_obj: int = 3, k: int = 10):
        super().__init__(n_obj, k)

    def _evaluate(self, X):
        M = self.n_obj
        return self._sphere(X[:, : M - 1], self._g_sphere(X[:, M - 1:]))

    def pareto_front(self, n: int = 1000) -> np.ndarray:
        return self._sphere_front(n)


class DTLZ3(DTLZ2):
    """DTLZ3: DTLZ2's sphere with DTLZ1's multimodal g (3^k − 1 local fronts); k = 10."""

    name = "DTLZ3"

    def _evaluate(self, X):
        M = self.n_obj
        return self._sphere(X[:, : M - 1], self._g_rastrigin(X[:, M - 1:]))


class DTLZ4(DTLZ2):
    """DTLZ4: DTLZ2 with position variables pⱼ^100, which crowds the solutions toward the front's
    edges and planes; k = 10."""

    name = "DTLZ4"

    def _evaluate(self, X):
        M = self.n_obj
        return self._sphere(X[:, : M - 1] ** 100.0, self._g_sphere(X[:, M - 1:]))


class DTLZ7(_DTLZ):
    """DTLZ7: fᵢ = xᵢ (i < M), f_M = (1 + g) (M − Σᵢ fᵢ/(1 + g) (1 + sin 3π fᵢ)), g = 1 + 9 mean(y);
    k = 20. Front (g = 1): 2^(M−1) disconnected pieces."""

    name = "DTLZ7"

    def __init__(self, n_obj: int = 3, k: int = 20):
        super().__init__(n_obj, k)

    def _evaluate(self, X):
        M = self.n_obj
        F = np.empty((len(X), M))
        F[:, : M - 1] = X[:, : M - 1]
        g = 1.0 + 9.0 * X[:, M - 1:].mean(axis=1)
        h = M - (F[:, : M - 1] / (1.0 + g)[:, None] * (1.0 + np.sin(3.0 * np.pi * F[:, : M - 1]))).sum(axis=1)
        F[:, M - 1] = (1.0 + g) * h
        return F

    def pareto_front(self, n: int = 1000) -> np.ndarray:
        from cell.moo.dominance import non_dominated

        side = int(np.ceil((4 * n) ** (1.0 / (self.n_obj - 1))))  # about a quarter is non-dominated
        axes = np.meshgrid(*[np.linspace(0.0, 1.0, side)] * (self.n_obj - 1), indexing="ij")
        X = np.zeros((axes[0].size, self.n_var))
        X[:, : self.n_obj - 1] = np.column_stack([a.ravel() for a in axes])
        P = self._evaluate(X)  # distance variables 0: g = 1
        return P[non_dominated(P)]


PROBLEMS = {cls.name: cls for cls in (SCH, KUR, FON, ZDT1, ZDT2, ZDT3, ZDT4, ZDT6, DTLZ1, DTLZ2, DTLZ3, DTLZ4,
                                      DTLZ7)}
#: The article's five, the default table of `cell bench`.
ARTICLE_PROBLEMS = ("SCH", "KUR", "FON", "ZDT1", "ZDT6")


def get_problem(name: str) -> Problem:
    """A built-in problem by name (case-insensitive), one of `PROBLEMS`."""
    key = str(name).upper()
    if key not in PROBLEMS:
        raise UnknownName("problem", name, PROBLEMS)
    return PROBLEMS[key]()
