"""The trajectory floor: how the chain moves in time, under both behaviour and results.

- :mod:`tendrilsim.trajectory.circumnutation`: the circumnutation laws (one class per search
  mode, registered in :data:`SEARCH_MODES`) and the growth while searching;
- :func:`state_into`, :func:`tips_into`: the chain at any time from a run's compact record.

It imports only the maths floors (kinematics); the simulator (:mod:`tendrilsim.behaviour`) and
:class:`tendrilsim.result.Result` import it.
"""

from tendrilsim.trajectory._chain_state import ChainState
from tendrilsim.trajectory._state import FC_WIDTH, state_into, tips_into
from tendrilsim.trajectory.circumnutation import (
    LAW_WIDTH,
    SEARCH_MODES,
    Cone3D,
    Growth,
    SearchLaw,
    Sweep2D,
    base_rotation_into,
    length_at,
    register_mode,
)

__all__ = [
    "FC_WIDTH",
    "LAW_WIDTH",
    "SEARCH_MODES",
    "ChainState",
    "Cone3D",
    "Growth",
    "SearchLaw",
    "Sweep2D",
    "base_rotation_into",
    "length_at",
    "register_mode",
    "state_into",
    "tips_into",
]
