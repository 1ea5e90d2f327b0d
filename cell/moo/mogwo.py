"""MOGWO — multi-objective grey wolf optimiser (Mirjalili, Saremi, Mirjalili & Coelho 2016).

The pack keeps an external archive (`GridArchive`, as MOPSO's). Each iteration every wolf draws
its α, β and δ leaders from the archive by roulette on hypercube density (three different members
when the archive has three: a leader drawn is left out of the next draws), and moves to the mean of

    X_k = X_leader_k − A_k · |C_k · X_leader_k − X|,   A = 2a·r1 − a,   C = 2·r2,   r1, r2 ~ U(0, 1),

per component, with a falling linearly from 2 to 0 over the run; positions are clipped to
[xl, xu], then mutated (Coello's operator, as MOPSO's; off in the paper's variant). The new positions
are evaluated and offered to the archive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.moo.archive import ArchiveOptions, GridArchive
from cell.moo.operators import coello_mutation


@dataclass(frozen=True)
class MOGWOOptions(ArchiveOptions):
    """Options of `minimize(..., algorithm="mogwo")`.

    The archive's (`ArchiveOptions`: the paper's nGrid = 10, α = 0.1; truncation "crowding" by
    default), a_start, a_end: the a schedule, linear; mutation: Coello's mutation rate (each wolf
    with probability (1 − t/T)^(1/mutation), see `cell.moo.operators.coello_mutation`), 0 for none.
    The paper's MOGWO is the variant "mirjalili" (grid truncation, no mutation).

    Why the defaults differ from the paper: positions are clipped to the bounds, which on ZDT2 puts
    many wolves exactly at x1 = 0 (f1 = 0) in the first iteration; the best of them dominates every
    other point, the archive falls to one member and the pack, following leaders that are all that
    one point, never leaves it (measured, 5 seeds, 10 000 evaluations: 1 point, IGD 0.71 in all
    five). The mutation keeps the pack spread early on (5 seeds: ZDT2 IGD 0.025, ZDT1 0.036, DTLZ2
    0.080 with the crowding archive, whose even truncation also helps: 0.027, 0.039, 0.098 with the
    grid's).
    """

    a_start: float = 2.0
    a_end: float = 0.0
    mutation: float = 0.25
    archive: str = "crowding"


def run(problem, pop_size: int, n_iter: int, rng: np.random.Generator, options: MOGWOOptions):
    """Pack of `pop_size` for `n_iter` iterations (the first is the random initialisation).

    problem : a `Checked` problem. Returns the archive's (X, F).
    """
    from cell.moo._jit_swarm import move_pack

    xl, xu = problem.xl, problem.xu
    n, d = pop_size, problem.n_var
    archive = options.make_archive(pop_size, rng)
    X = xl + rng.random((n, d)) * (xu - xl)
    archive.update(X, problem.evaluate(X))
    T = max(n_iter - 1, 1)
    raw = rng.bit_generator
    for t in range(1, n_iter):
        a = options.a_start - (options.a_start - options.a_end) * (t - 1) / T
        lead = _three_leaders(archive, n)
        # r1, r2 ~ U(0, 1) as 16-bit uniforms (u + 1/2) / 2^16, four per 64-bit draw: coefficients
        # need no more resolution, and the draws are most of an iteration's cost otherwise
        u = raw.random_raw(-(-6 * n * d // 4)).view(np.uint16)[: 6 * n * d].reshape(2, 3, n, d)
        move_pack(X, archive.X, lead, u, a, xl, xu)
        if options.mutation > 0:
            coello_mutation(X, (1.0 - (t - 1) / T) ** (1.0 / options.mutation), xl, xu, rng)
        archive.update(X, problem.evaluate(X))
    return archive.X, archive.F


def _three_leaders(archive: GridArchive, n: int, draws: int = 6) -> np.ndarray:
    """(3, n) archive indices: α, β, δ for each wolf, different from each other when possible.

    As the paper (a chosen leader is left out of the next draw), by rejection: each wolf draws
    `draws` roulette picks; α is the first, β the first other than α, δ the first other than both
    (should the picks hold fewer than three members, the last ones repeat).
    """
    from cell.moo._jit_archive import first_distinct

    c = archive.leaders(draws * n).reshape(draws, n)
    return c[:3] if len(archive) < 3 else first_distinct(c)
