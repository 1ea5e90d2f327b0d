"""What a problem is, and the one place its inputs and outputs are checked.

A problem is any object with `n_var` (int), `n_obj` (int), bounds `xl`, `xu` ((n_var,) float arrays,
xl <= xu) and a vectorised `evaluate(X) -> F`, X of shape (n, n_var), F of shape (n, n_obj); every
objective is minimised. `+inf` in F marks a degenerate, infinitely bad point (dominated by every
finite one); NaN is an error. `Problem` is a convenient base class, not a requirement.
"""

from __future__ import annotations

import math

import numpy as np

from cell.errors import ProblemError


class Problem:
    """Base class for problems: stores `n_var`, `n_obj`, `xl`, `xu`; subclasses define `_evaluate`.

    `evaluate(X)` turns X into a float (n, n_var) array and calls `_evaluate(X) -> F`.
    """

    name = "problem"

    def __init__(self, n_var: int, n_obj: int, xl, xu):
        self.n_var, self.n_obj = int(n_var), int(n_obj)
        self.xl = np.broadcast_to(np.asarray(xl, dtype=float), (self.n_var,)).copy()
        self.xu = np.broadcast_to(np.asarray(xu, dtype=float), (self.n_var,)).copy()

    def evaluate(self, X) -> np.ndarray:
        X = np.atleast_2d(np.asarray(X, dtype=float))
        return self._evaluate(X)

    def _evaluate(self, X: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}(n_var={self.n_var}, n_obj={self.n_obj})"


def problem_name(problem) -> str:
    return getattr(problem, "name", None) or type(problem).__name__


class Checked:
    """A validated view of a user's problem: float bounds and an `evaluate` that checks F.

    Counts evaluations in `n_eval`; offers every evaluated (X, F) to `pool` (a `cell.moo.select.Pool`,
    or None). Raises `ProblemError` (a `ValueError`) naming the problem and what was expected.
    """

    def __init__(self, problem, pool=None):
        self.problem, self.pool = problem, pool
        self.name = problem_name(problem)
        for attr in ("n_var", "n_obj", "xl", "xu", "evaluate"):
            if not hasattr(problem, attr):
                raise ProblemError(
                    f"problem {self.name!r} has no attribute {attr!r}; a problem needs n_var, n_obj, "
                    "xl, xu and evaluate(X) -> F"
                )
        self.n_var = _positive_int(problem.n_var, f"problem {self.name!r}: n_var")
        self.n_obj = _positive_int(problem.n_obj, f"problem {self.name!r}: n_obj")
        self.xl = self._bound(problem.xl, "xl")
        self.xu = self._bound(problem.xu, "xu")
        bad = np.flatnonzero(self.xl > self.xu)
        if bad.size:
            i = int(bad[0])
            raise ProblemError(
                f"problem {self.name!r}: xl > xu for variable {i} ({self.xl[i]:g} > {self.xu[i]:g}); "
                "expected xl <= xu in every variable"
            )
        if not callable(problem.evaluate):
            raise ProblemError(f"problem {self.name!r}: evaluate is not callable")
        self.n_eval = 0

    def _bound(self, value, which: str) -> np.ndarray:
        try:
            b = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ProblemError(f"problem {self.name!r}: {which} is not numeric ({exc})") from None
        if b.shape != (self.n_var,):
            raise ProblemError(
                f"problem {self.name!r}: {which} has shape {b.shape}; expected ({self.n_var},) (n_var,)"
            )
        if not np.isfinite(b).all():
            raise ProblemError(f"problem {self.name!r}: {which} must be finite, got {b}")
        return b

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        """F (n, n_obj) float of X (n, n_var), checked: shape, no NaN, no -inf."""
        n = len(X)
        F = np.asarray(self.problem.evaluate(X), dtype=float)
        if F.shape != (n, self.n_obj):
            if self.n_obj == 1 and F.shape == (n,):
                F = F[:, None]
            else:
                raise ProblemError(
                    f"problem {self.name!r}: evaluate returned shape {F.shape} for {n} points; "
                    f"expected ({n}, {self.n_obj}) (n, n_obj)"
                )
        total = F.sum()  # one reduction: NaN or -inf anywhere shows here
        bad = ~(np.isfinite(F) | np.isposinf(F)) if (math.isnan(total) or total == -math.inf) else None
        if bad is not None and bad.any():
            row = int(np.flatnonzero(bad.any(axis=1))[0])
            what = "NaN" if np.isnan(F[row]).any() else "-inf"
            raise ProblemError(
                f"problem {self.name!r}: evaluate returned {what} in row {row} "
                f"(x = {np.array2string(X[row], precision=6)}); expected numbers or +inf"
            )
        self.n_eval += n
        if self.pool is not None:
            self.pool.add(X, F)
        return F


def _positive_int(value, what: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ProblemError(f"{what} must be a positive integer, got {value!r}")
    return int(value)
