"""The co-carrier's hands and forearms as capsules."""

import numpy as np
import pytest

from cell.errors import HandsError
from cell.reach.human import human_body


def test_capsules_run_from_each_hand_toward_the_person_horizontally():
    hands = np.array([[0.5, 0.3, 0.8], [0.5, -0.3, 0.8]])
    body = human_body(hands, [2.0, 0.0, 0.7])          # the vertical part is ignored
    assert body.names == ("left_hand", "right_hand", "left_forearm", "right_forearm")
    assert np.allclose(body.starts[:2], hands)
    assert np.allclose(body.ends[:2], hands + [0.08, 0, 0])
    assert np.allclose(body.starts[2:], body.ends[:2])
    assert np.allclose(body.ends[2:], hands + [0.35, 0, 0])
    assert np.allclose(body.radii, 0.05)


def test_sizes_are_settable():
    body = human_body(np.zeros((2, 3)), [0, 1, 0], forearm_length=0.3, forearm_radius=0.04)
    assert np.allclose(body.ends[2:] - body.starts[2:], [0, 0.3, 0]) and body.radii[3] == 0.04


@pytest.mark.parametrize("hands, toward, match", [
    (np.zeros((3, 3)), [1, 0, 0], "hands"),
    (np.full((2, 3), np.nan), [1, 0, 0], "hands"),
    (np.zeros((2, 3)), [0, 0, 1], "horizontal"),
])
def test_bad_input_raises_hands_error(hands, toward, match):
    with pytest.raises(HandsError, match=match):
        human_body(hands, toward)
