"""Eq. 3, case by case, and its totality."""

from hypothesis import given, strategies as st

from qlkb.learning.abstraction import COLLISION, NOT_SAFE, SAFE, VICTORY
from qlkb.learning.reward import R_MAX, R_MIN, reward

zones = st.sampled_from([SAFE, NOT_SAFE, VICTORY, COLLISION])
d = st.floats(min_value=0.0, max_value=10.0, allow_nan=False)


def paper_reward(z0, z1, ro0, ro1, rg0, rg1):
    """Eq. 3 as printed (d_rb read as d_rg); None where the paper has no case."""
    if (z0, z1) in ((SAFE, VICTORY), (NOT_SAFE, VICTORY)):
        return 4
    if (z0, z1) == (NOT_SAFE, SAFE):
        return 1
    if (z0, z1) == (SAFE, NOT_SAFE):
        return -1
    if (z0, z1) == (NOT_SAFE, NOT_SAFE):
        if ro1 < ro0 and rg1 < rg0 and ro1 >= rg1:
            return 3
        if ro1 < ro0 and rg1 < rg0 and ro1 < rg1:
            return -3
        if ro1 < ro0 and rg1 >= rg0:
            return -2
        if ro1 >= ro0 and rg1 < rg0:
            return 2
        if ro1 >= ro0 and rg1 >= rg0:
            return -1
    if (z0, z1) == (SAFE, SAFE):
        return 0
    if (z0, z1) == (NOT_SAFE, COLLISION):
        return -4
    return None


@given(zones, zones, d, d, d, d)
def test_reward_is_total_and_agrees_with_eq3(z0, z1, ro0, ro1, rg0, rg1):
    r = reward(z0, z1, ro0, ro1, rg0, rg1)
    assert R_MIN <= r <= R_MAX
    expected = paper_reward(z0, z1, ro0, ro1, rg0, rg1)
    if expected is not None:
        assert r == expected


@given(zones, d, d, d, d)
def test_completions_of_eq3(z0, ro0, ro1, rg0, rg1):
    # the transitions the paper leaves out (docs/method.md)
    assert reward(z0, VICTORY, ro0, ro1, rg0, rg1) == 4
    assert reward(z0, COLLISION, ro0, ro1, rg0, rg1) == -4
    assert reward(COLLISION, SAFE, ro0, ro1, rg0, rg1) == 1
    assert reward(VICTORY, SAFE, ro0, ro1, rg0, rg1) == 0
    assert reward(COLLISION, NOT_SAFE, ro0, ro1, rg0, rg1) == reward(NOT_SAFE, NOT_SAFE, ro0, ro1, rg0, rg1)


def test_not_safe_cases_by_example():
    # closer to both, obstacle still farther than the goal: 3; obstacle nearer than goal: -3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 0.30, 0.25) == 3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 1.00, 0.95) == -3
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.35, 1.00, 1.05) == -2
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.45, 1.00, 0.95) == 2
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.45, 1.00, 1.05) == -1
    assert reward(NOT_SAFE, NOT_SAFE, 0.40, 0.40, 1.00, 1.00) == -1
