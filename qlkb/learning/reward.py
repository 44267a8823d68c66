"""The reward of eq. 3, and the tasks a knowledge base can be learned for.

A task is the goal g_i of the paper: it decides the reward of a transition, where an episode
starts and which zones end it. The paper's task is going to the ball (``goto_ball``, eq. 3);
``escape`` (leave the not-safe zone without collision) is the task of the cognitive level's
escape KB: "for a different goal g_j a new learning process generates KB_j".
"""

from __future__ import annotations

from qlkb._jit import njit
from qlkb.learning.abstraction import COLLISION, NOT_SAFE, SAFE, VICTORY

#: The largest and smallest reward of eq. 3, used to normalise rewards into certainty factors.
R_MAX = 4.0
R_MIN = -4.0


@njit(cache=True)
def reward(z0: int, z1: int, d_ro0: float, d_ro1: float, d_rg0: float, d_rg1: float) -> float:
    """Eq. 3: the reward of one move from zone z0 to zone z1.

    d_ro0/d_ro1 are the robot–closest-obstacle distances before/after the move, d_rg0/d_rg1 the
    robot–goal distances (the paper's "d_rb(n+1)" is d_rg(n+1)). The paper's cases:

    ======================  =========================================================  ======
    transition              condition                                                  reward
    ======================  =========================================================  ======
    SZ → VZ, NZ → VZ                                                                    4
    NZ → SZ                                                                             1
    SZ → NZ                                                                             −1
    NZ → NZ                 d_ro fell, d_rg fell, d_ro(n+1) ≥ d_rg(n+1)                 3
    NZ → NZ                 d_ro fell, d_rg fell, d_ro(n+1) < d_rg(n+1)                 −3
    NZ → NZ                 d_ro fell, d_rg did not fall                                −2
    NZ → NZ                 d_ro did not fall, d_rg fell                                2
    NZ → NZ                 d_ro did not fall, d_rg did not fall                        −1
    SZ → SZ                                                                             0
    NZ → CZ                                                                             −4
    ======================  =========================================================  ======

    The paper leaves some transitions out; so that the reward is total they get (documented in
    docs/method.md): any move into VZ gives 4 and any move into CZ gives −4 (so SZ → CZ is −4);
    a move out of VZ is scored as a move out of SZ, and a move out of CZ as a move out of NZ.
    """
    if z1 == VICTORY:
        return 4.0
    if z1 == COLLISION:
        return -4.0
    from_danger = z0 == NOT_SAFE or z0 == COLLISION
    if z1 == SAFE:
        return 1.0 if from_danger else 0.0
    # z1 is the not-safe zone
    if not from_danger:
        return -1.0
    if d_ro1 < d_ro0:
        if d_rg1 < d_rg0:
            return 3.0 if d_ro1 >= d_rg1 else -3.0
        return -2.0
    if d_rg1 < d_rg0:
        return 2.0
    return -1.0


@njit(cache=True)
def escape_reward(z0: int, z1: int, d_ro0: float, d_ro1: float, d_rg0: float, d_rg1: float) -> float:
    """The reward of the ``escape`` task: leave the not-safe zone for the safe zone, never collide.

    ======================  ==============================================  ======
    transition              condition                                       reward
    ======================  ==============================================  ======
    → SZ or → VZ            escaped (or reached the escape point)           4
    → CZ                                                                    −4
    NZ → NZ                 d_ro rose and d_rg (to the escape point) fell   2
    NZ → NZ                 d_ro rose, d_rg did not fall                    1
    NZ → NZ                 d_ro fell                                       −2
    NZ → NZ                 d_ro unchanged (e.g. against a wall)            −1
    ======================  ==============================================  ======

    (z0 is not used: an escape episode is in the not-safe zone until it ends.)
    """
    if z1 == SAFE or z1 == VICTORY:
        return 4.0
    if z1 == COLLISION:
        return -4.0
    if d_ro1 > d_ro0:
        return 2.0 if d_rg1 < d_rg0 else 1.0
    if d_ro1 < d_ro0:
        return -2.0
    return -1.0


#: Task codes of the compiled learner, indexed like qlkb.params.TASKS.
GOTO_BALL = 0
ESCAPE = 1


@njit(cache=True)
def task_reward(task: int, z0: int, z1: int, d_ro0: float, d_ro1: float, d_rg0: float, d_rg1: float) -> float:
    """The reward of a move for ``task`` (GOTO_BALL: eq. 3; ESCAPE: :func:`escape_reward`)."""
    if task == ESCAPE:
        return escape_reward(z0, z1, d_ro0, d_ro1, d_rg0, d_rg1)
    return reward(z0, z1, d_ro0, d_ro1, d_rg0, d_rg1)


@njit(cache=True)
def band_reward(z0: int, z1: int, contact: bool, d_ro0: float, d_ro1: float, r: float) -> float:
    """The reward of a goto_ball move when the collision band is learned (``collision_band`` =
    'learn'): the episode then ends on contact, not in the collision zone, and the band's moves
    are scored by eq. 3's logic (docs/method.md "Learning the collision band"):

    ======================  ===================================  ======
    transition              condition                            reward
    ======================  ===================================  ======
    any → contact           centres within the contact distance  −4
    NZ or SZ → CZ           entering the band                    −3
    CZ → CZ                 d_ro fell                            −3
    CZ → CZ                 d_ro did not fall                    −2
    CZ → NZ or SZ           leaving the band                     1
    CZ → VZ                                                      4
    ======================  ===================================  ======

    Any other move keeps ``r``, eq. 3's reward (:func:`reward`).
    """
    if contact:
        return -4.0
    if z1 == VICTORY:
        return 4.0
    if z1 == COLLISION:
        if z0 != COLLISION:
            return -3.0
        return -3.0 if d_ro1 < d_ro0 else -2.0
    if z0 == COLLISION:
        return 1.0
    return r
