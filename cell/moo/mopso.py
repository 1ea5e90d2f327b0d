"""MOPSO — multi-objective particle swarm optimisation (Coello Coello, Pulido & Lechuga 2004).

Each particle i keeps its best position `P[i]` (pbest) and flies with

    v ← w·v + c1·r1·(P − x) + c2·r2·(L − x),    x ← x + v,    r1, r2 ~ U(0, 1) per component,

where the leader L is drawn from the external archive (`GridArchive`) by roulette on hypercube
density, and w falls linearly from `w_start` = 0.9 to `w_end` = 0.4 over the run (c1 = c2 = 2).
A component leaving [xl, xu] is put on the bound and its velocity reversed. The mutation operator
of the paper perturbs one component of a particle by up to ±pm·(xu − xl), with probability
pm = (1 − t/T)^(1/mutation): the whole swarm early on, rarely at the end. pbest is replaced when the
new position dominates it, kept when it dominates the new one, and chosen at random otherwise.

The defaults are SMPSO's refinements (Nebro et al. 2009, as in jMetal), which lead `cell bench`;
the article's plain update is the variant "coello" (`minimize(P, "mopso", variant="coello")`, see
`cell.moo.minimize.VARIANTS`):

- `velocity="smpso"`: c1, c2 ~ U(1.5, 2.5) and r1, r2 ~ U(0, 1) drawn per particle and step (one
  value for all components), the constriction factor χ = 2 / (2 − φ − √(φ² − 4φ)) for φ = c1 + c2
  > 4 (else 1) applied to the whole new velocity (w included), and each component's velocity
  limited to ±(xu − xl)/2. `velocity="coello"` is the update above.
- `archive="crowding"`: the archive overflows by removing the least crowded points first (SMPSO's
  crowding-distance archive) instead of from the most crowded hypercubes (`archive="grid"`, the
  paper's); leaders still come from the grid roulette.

At 10 000 evaluations the plain update is weak on many-variable problems (ZDT1: IGD ≈ 0.9): with
w = 0.9 and c1 = c2 = 2 and no velocity limit the swarm is unstable and piles onto the bounds.
`vmax` sets a velocity limit (a fraction of xu − xl) for either update.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.errors import InputError
from cell.moo.archive import ArchiveOptions
from cell.moo.operators import coello_mutation


@dataclass(frozen=True)
class MOPSOOptions(ArchiveOptions):
    """Options of `minimize(..., algorithm="mopso")`: SMPSO's velocity and crowding archive, the
    article's w, c1, c2, mutation and grid (variant "coello" switches to the paper's update and archive).

    The archive's (`ArchiveOptions`; n_div 30, pressure 1 = Coello's 10/count), and:
    w_start, w_end : inertia weight, linear over the run. c1, c2 : cognitive, social factors.
    mutation : Coello's mutation rate (pm = (1 − t/T)^(1/mutation)); 0 switches mutation off.
    velocity : "coello" (the paper's update) or "smpso" (SMPSO's constriction; c1, c2 then unused).
    vmax : velocity limit per component as a fraction of (xu − xl); None: no limit for "coello",
        1/2 for "smpso".
    """

    n_div: int = 30
    w_start: float = 0.9
    w_end: float = 0.4
    c1: float = 2.0
    c2: float = 2.0
    mutation: float = 0.5
    velocity: str = "smpso"
    vmax: float | None = None
    archive: str = "crowding"

    def __post_init__(self):
        super().__post_init__()
        if self.mutation < 0:
            raise InputError(f"mutation must be >= 0, got {self.mutation!r}")
        if self.velocity not in ("coello", "smpso"):
            raise InputError(f"velocity must be 'coello' or 'smpso', got {self.velocity!r}")
        if self.vmax is not None and not self.vmax > 0:
            raise InputError(f"vmax must be > 0 or None, got {self.vmax!r}")


def run(problem, pop_size: int, n_iter: int, rng: np.random.Generator, options: MOPSOOptions):
    """Swarm of `pop_size` for `n_iter` iterations (the first is the random initialisation).

    problem : a `Checked` problem. Returns the archive's (X, F).
    """
    from cell.moo._jit_swarm import fly, keep_best

    xl, xu = problem.xl, problem.xu
    span = xu - xl
    n, d = pop_size, problem.n_var
    smpso = options.velocity == "smpso"
    archive = options.make_archive(pop_size, rng)

    x = xl + rng.random((n, d)) * span
    v = np.zeros((n, d))
    f = problem.evaluate(x)
    P, PF = x.copy(), f.copy()
    archive.update(x, f)
    limit = options.vmax if options.vmax is not None else (0.5 if smpso else None)
    vlim = np.full(d, np.inf) if limit is None else span * limit  # +inf: no limit
    T = max(n_iter - 1, 1)
    steps = np.arange(1, n_iter)
    w = options.w_start - (options.w_start - options.w_end) * (steps - 1) / max(T - 1, 1)
    # per-particle random numbers of the whole run, drawn at once (small: (n_iter, n) each)
    if smpso:
        R = rng.random((2, len(steps), n, 1))
        C = rng.uniform(1.5, 2.5, (2, len(steps), n, 1))
        phi = C[0] + C[1]
        chi = np.where(phi > 4.0, 2.0 / (phi - 2.0 + np.sqrt(np.maximum(phi * phi - 4.0 * phi, 0.0))), 1.0)
        inertia = chi * w[:, None, None]
        cognitive, social = chi * C[0] * R[0], chi * C[1] * R[1]
    if options.mutation > 0:
        pm = (1.0 - (steps - 1) / T) ** (1.0 / options.mutation)
    coins = rng.random((len(steps), n)) < 0.5

    for i in range(len(steps)):
        L = archive.X[archive.leaders(n)]
        if smpso:
            fly(x, v, P, L, inertia[i], cognitive[i], social[i], vlim, xl, xu)
        else:
            r = rng.random((2, n, d))
            fly(x, v, P, L, np.full((n, 1), w[i]), options.c1 * r[0], options.c2 * r[1], vlim, xl, xu)
        if options.mutation > 0:
            coello_mutation(x, pm[i], xl, xu, rng)
        f = problem.evaluate(x)
        keep_best(x, f, P, PF, coins[i])
        archive.update(x, f)

    return archive.X, archive.F
