"""`plan_contacts`: the Pareto set of robot contacts for an object the person holds with two hands.

1. The hands are checked (`cell.contact.check_hands`) and the antipodal candidates generated
   (`cell.contact.generate_candidates`, cached per object and settings).
2. The search (`SearchSettings.algorithm`) fills the candidates' objective table
   (`cell.grasp.problem.ObjectiveTable`, rows computed on demand, vectorised):
   "exhaustive" computes every row — the exact Pareto set of the candidate set; an optimiser
   ("mopso", "nsga2", "mogwo", `cell.moo.minimize`) searches a continuous position in the object
   frame snapped to the nearest candidate and computes only the rows it lands on.
3. The evaluated candidates (the `Pool`, returned with the set) are peeled into non-dominated layers
   on demand; layer 0 is returned as a `ParetoSet` ranked by best compromise (`cell.grasp.pareto`).

The default, "auto", is the exhaustive search; MOPSO only for a costly objective (`COSTLY`) on more
than `EXHAUSTIVE_UP_TO_COSTLY` candidates. Measured (`python -m cell.bench.grasp --search
--user-mesh`, hands at one end, the three default objectives, optimisers at their defaults with
10 000 evaluations, medians, 2-core machine, the optimisers' kernels compiled; seconds of the
search and the first layer):

| candidates | exhaustive (front) | MOPSO | NSGA-II | MOGWO | exact-front points the optimisers find |
|---|---|---|---|---|---|
| table 20 mm, 664 | 0.002 (50) | 0.066 | 0.060 | 0.053 | 45, 48, 41 of 50 |
| table 10 mm, 2 712 | 0.007 (107) | 0.12 | 0.11 | 0.099 | 83, 98, 76 of 107 |
| table 5 mm, 11 052 | 0.026 (214) | 0.25 | 0.15 | 0.22 | 128, 168, 119 of 214 |
| table 2 mm, 68 903 | 0.20 (553) | 0.77 | 0.55 | 0.69 | 231, 300, 208 of 553 |
| user mesh (the table's STL, 1.65 mm), 101 675 | 0.26 (655) | 1.04 | 0.69 | 1.04 | 263, 342, 208 of 655 |
| chair 20 mm, 369 | 0.001 (63) | 0.053 | 0.061 | 0.046 | 60, 57, 59 of 63 |

The objectives cost about 3 µs a candidate, vectorised, and the first layer is one moocore filter,
so evaluating every candidate is 3–45× faster than any optimiser and exact; the optimisers keep
99.7–100 % of the exact front's hypervolume but miss 4–68 % of its points, more on denser sets. They
visit only 260–950 distinct candidates in 10 000 evaluations, which is where they pay with the
Ferrari–Canny objective (one 6-D hull, ms, a candidate; area, com_distance, force_closure on the
table): 673 candidates: exhaustive 6.9 s, MOPSO 4.5 s (≈ 420 visited, 99.9 % of the exact front's
hypervolume, 101–103 of its 128 points); 2 788 candidates: 28 s against 6.5–6.9 s (≈ 700 visited,
99.95 %). Hence the rule: a costly objective on more than 500 candidates (where MOPSO visits clearly
fewer than the set holds) runs MOPSO; everything else is exact.
"""

from __future__ import annotations

import numpy as np

from cell.contact import Jaws, check_hands, generate_candidates, to_object_frame
from cell.errors import GraspSettingsError, NoCandidates, UnknownName
from cell.grasp.metrics import area, com_distance, ferrari_canny, inertial_load
from cell.grasp.pareto import ParetoSet, Pool, pareto_layer
from cell.grasp.problem import ContactProblem, ObjectiveTable
from cell.moo import minimize
from cell.settings import ContactSettings, LoadSettings, SearchSettings
from cell.timing import StageClock

#: The search that evaluates every candidate: the exact Pareto set of the candidate set.
EXHAUSTIVE = "exhaustive"
#: Objectives that cost milliseconds a candidate (one 6-D convex hull each); the others cost microseconds.
COSTLY = frozenset({"force_closure"})
#: With a costly objective, "auto" evaluates every candidate up to this many and runs MOPSO above
#: (which visits a few hundred distinct candidates in 10 000 evaluations; see the module doc).
EXHAUSTIVE_UP_TO_COSTLY = 500
#: objective name → +1 if minimised in its natural sign, −1 if maximised.
OBJECTIVES = {"area": -1.0, "com_distance": 1.0, "inertial_load": 1.0, "force_closure": -1.0}


def objective_values(name, obj, hands, cand, *, load: LoadSettings = LoadSettings(), mu=0.5) -> np.ndarray:
    """Objective `name` (natural units and sign) of every candidate, (n,).

    obj : GraspObject; hands : `Hands`; cand : `Candidates`, world frame; load : the post-grasp
    motions of `inertial_load`. `force_closure` is the Ferrari–Canny ε of four contacts: the two
    hands (normals of the nearest faces) and the two jaws.
    """
    if name == "area":
        return area(hands.points, cand.points)
    if name == "com_distance":
        return com_distance(hands.points, cand.points, obj.com)
    if name == "inertial_load":
        return inertial_load(hands.points, cand.points, obj.mass, obj.com, obj.inertia,
                             accel=load.accel, ang_accel=load.ang_accel)
    if name == "force_closure":
        n = len(cand)
        half = 0.5 * cand.widths[:, None] * cand.axes
        contacts = np.stack([np.broadcast_to(hands.points[0], (n, 3)), np.broadcast_to(hands.points[1], (n, 3)),
                             cand.points - half, cand.points + half], axis=1)
        normals = np.stack([np.broadcast_to(hands.normals[0], (n, 3)), np.broadcast_to(hands.normals[1], (n, 3)),
                            cand.normals, cand.axes], axis=1)
        return ferrari_canny(contacts, normals, obj.com, mu=mu)
    raise UnknownName("objective", name, OBJECTIVES)


def search_algorithm(search: SearchSettings, n_candidates: int, objectives) -> str:
    """The search `plan_contacts` runs: `search.algorithm`, with "auto" resolved: the exhaustive
    search, unless an objective is `COSTLY` and there are more than `EXHAUSTIVE_UP_TO_COSTLY`
    candidates (then MOPSO)."""
    if search.algorithm != "auto":
        return search.algorithm
    costly = any(name in COSTLY for name in objectives)
    return "mopso" if costly and n_candidates > EXHAUSTIVE_UP_TO_COSTLY else EXHAUSTIVE


def plan_contacts(obj, hands, *, objectives=("area", "com_distance", "inertial_load"), jaws: Jaws = Jaws(),
                  contact: ContactSettings = ContactSettings(), search: SearchSettings = SearchSettings(),
                  load: LoadSettings = LoadSettings(), seed: int | None = 0, mu: float = 0.5,
                  require_closure: bool = False) -> ParetoSet:
    """Pareto set of robot contacts on `obj` (a `GraspObject`) held by `hands`.

    hands : `cell.contact.Hands` or (2, 3) array, left and right hand, m, world frame
    objectives : names from `OBJECTIVES` (area m² maximised; com_distance m, inertial_load N
        minimised; force_closure ε maximised); one name optimises that metric alone
    jaws : the gripper (opening, finger depth, pads, m); contact : the candidates' settings
        (clearance, spacing, hand tolerance, m); search : the search (`[search]`: algorithm, variant,
        pop_size, n_iter; "auto" is the exact front, see the module doc); load : the post-grasp
        motions of `inertial_load` (accel m/s², ang_accel rad/s²); seed : the optimiser's seed
    mu : friction coefficient of `force_closure`; require_closure : keep only candidates with force
        closure (ε > 0) with the hands. `force_closure` (objective or filter) costs one 6-D convex
        hull per candidate, about 5–20 ms each: seconds for a built-in at the default spacing; a
        coarser `contact.spacing` (e.g. 0.05) cuts it.
    Returns layer 0 of the evaluated pool (`ParetoSet.pool`, every candidate the search evaluated;
    `.layer(k)` the later layers). Raises `HandsError`, `NoCandidates`, `UnknownName` (objective),
    `GraspSettingsError`.
    """
    names = _objective_names(objectives)
    for what, value, cls in (("jaws", jaws, Jaws), ("contact", contact, ContactSettings),
                             ("search", search, SearchSettings), ("load", load, LoadSettings)):
        if not isinstance(value, cls):
            raise GraspSettingsError(f"{what}: expected a {cls.__name__}, got {value!r}")
    if isinstance(mu, bool) or not isinstance(mu, (int, float)) or not np.isfinite(mu) or mu < 0.0:
        raise GraspSettingsError(f"mu: {mu!r}; expected a finite friction coefficient >= 0")
    clock = StageClock()
    hands = check_hands(obj, hands, tol=contact.hand_tolerance)
    clock.lap("hands")
    cand = generate_candidates(obj, hands, jaws=jaws, settings=contact)
    clock.lap("candidates")
    if require_closure:
        keep = objective_values("force_closure", obj, hands, cand, mu=mu) > 0.0
        if not keep.any():
            raise NoCandidates(f"none of the {len(cand)} candidates on {obj.name!r} gives force closure with "
                               f"the hands at mu = {mu}; raise mu or set require_closure=False")
        cand = cand.take(keep)
        clock.lap("closure")
    sign = np.array([OBJECTIVES[name] for name in names])

    def compute(index):
        some = cand.take(index)
        return np.stack([objective_values(name, obj, hands, some, load=load, mu=mu) for name in names], axis=1) * sign

    table = ObjectiveTable(len(cand), len(names), compute)
    algorithm = search_algorithm(search, len(cand), names)
    if algorithm == EXHAUSTIVE:
        table.all()
    else:
        minimize(ContactProblem(to_object_frame(obj, cand.points), table), algorithm=algorithm,
                 pop_size=search.pop_size, n_iter=search.n_iter, seed=seed, variant=search.variant or None)
    clock.lap("search")
    seen = np.flatnonzero(table.known)
    F = table.F[seen]
    values = {name: sign[j] * F[:, j] for j, name in enumerate(names)}
    pool = Pool(cand.take(seen), values, F, algorithm, clock.laps)  # the clock's laps, "layer 0" included
    pool.layer(0)
    clock.lap("layer 0")
    return pareto_layer(pool, 0)


def _objective_names(objectives) -> tuple[str, ...]:
    names = (objectives,) if isinstance(objectives, str) else tuple(objectives)
    if not names:
        raise GraspSettingsError(f"objectives is empty; give one or more of {', '.join(OBJECTIVES)}")
    for name in names:
        if name not in OBJECTIVES:
            raise UnknownName("objective", name, OBJECTIVES)
    if len(set(names)) != len(names):
        raise GraspSettingsError(f"objectives {names} repeat a name; give each objective once")
    return names
