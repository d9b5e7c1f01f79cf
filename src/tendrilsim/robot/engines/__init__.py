"""Robot engines: what moves the chain of modules, behind one protocol (:class:`Engine`).

The seam, its data types and the registry :data:`ENGINES` are in
:mod:`tendrilsim.robot.engines._protocol`; ``docs/architecture.md`` shows how to add an engine.
"""

# registers the statics hinge models
from tendrilsim.robot.engines import statics as _statics  # noqa: F401
from tendrilsim.robot.engines._protocol import (
    ENGINES,
    TORQUE_TERMS,
    ContactForce,
    Engine,
    EngineState,
    SpringSet,
)
from tendrilsim.robot.engines.kinematic import HINGES, KinematicEngine

__all__ = [
    "ENGINES",
    "HINGES",
    "TORQUE_TERMS",
    "ContactForce",
    "Engine",
    "EngineState",
    "KinematicEngine",
    "SpringSet",
]

# registers "mujoco" (MuJoCo itself is imported only when the engine is built)
from tendrilsim.robot.engines import mujoco as _mujoco  # noqa: F401
