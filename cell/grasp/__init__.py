"""cell.grasp — grasp metrics, the contact problem and its Pareto set.

`plan_contacts(obj, hands, *, objectives=("area", "com_distance", "inertial_load"), algorithm="mopso",
pop_size=100, n_iter=100, seed=None, max_opening=0.08, clearance=0.15, ...) -> ParetoSet`;
metrics `area`, `com_distance`, `inertial_load`, `ferrari_canny` (vectorised, units in their docs).
"""

from cell.grasp.metrics import area, com_distance, ferrari_canny, inertial_load, post_grasp_motions
from cell.grasp.pareto import ParetoSet
from cell.grasp.plan import OBJECTIVES, plan_contacts

__all__ = ["OBJECTIVES", "ParetoSet", "area", "com_distance", "ferrari_canny", "inertial_load",
           "plan_contacts", "post_grasp_motions"]
