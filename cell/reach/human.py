"""The co-carrier's body near the object, as capsules for the collision filter (world frame, m).

Each hand is a capsule from the hand point to the wrist, `hand_length` toward the person; each
forearm a capsule from the wrist to the elbow, `forearm_length` further. Default sizes, taken on the
generous side of adult anthropometry (hand breadth ≈ 0.09 m, hand length ≈ 0.19 m of which about
0.08 m lies beyond the grip, forearm ≈ 0.27 m long and ≈ 0.09 m thick): `hand_radius` 0.05,
`hand_length` 0.08, `forearm_radius` 0.05, `forearm_length` 0.27. The robot keeps the collision
filter's margin (default 0.02 m) from these surfaces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.errors import HandsError

#: A horizontal direction shorter than this (unit-less) cannot be normalised.
MIN_HORIZONTAL = 1e-3


@dataclass(frozen=True, eq=False)
class HumanBody:
    """Capsules of the person's hands and forearms, world frame.

    names : (k,) str; starts, ends : (k, 3) float, m, segment ends; radii : (k,) float, m
    """

    names: tuple[str, ...]
    starts: np.ndarray
    ends: np.ndarray
    radii: np.ndarray


def human_body(hands, toward_person, *, hand_radius: float = 0.05, hand_length: float = 0.08,
               forearm_radius: float = 0.05, forearm_length: float = 0.27) -> HumanBody:
    """Hands and forearms as capsules.

    hands : (2, 3) float, m, world — left and right hand on the object
    toward_person : (3,) float, world — from the object toward the person; its horizontal part is used
    """
    hands = np.asarray(hands, dtype=float)
    if hands.shape != (2, 3) or not np.all(np.isfinite(hands)):
        raise HandsError(f"hands must be a finite (2, 3) array (left, right; m, world), got shape "
                         f"{hands.shape}")
    t = np.asarray(toward_person, dtype=float)
    if t.shape != (3,) or not np.all(np.isfinite(t)) or np.hypot(t[0], t[1]) < MIN_HORIZONTAL:
        raise HandsError(f"toward_person must be a finite (3,) vector with a horizontal part, got {t}")
    t = np.array([t[0], t[1], 0.0]) / np.hypot(t[0], t[1])
    for name, value in (("hand_radius", hand_radius), ("hand_length", hand_length),
                        ("forearm_radius", forearm_radius), ("forearm_length", forearm_length)):
        if not value > 0:
            raise HandsError(f"{name} must be > 0 m, got {value}")
    wrists = hands + hand_length * t
    elbows = wrists + forearm_length * t
    return HumanBody(names=("left_hand", "right_hand", "left_forearm", "right_forearm"),
                     starts=np.vstack([hands, wrists]), ends=np.vstack([wrists, elbows]),
                     radii=np.array([hand_radius] * 2 + [forearm_radius] * 2))
