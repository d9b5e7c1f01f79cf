"""The statics: every hinge of the chain in quasi-static balance each control period.

- :mod:`._hinge`: the hinge model (loads, torque terms, what a hinge needs and has);
- :mod:`._problem`: one period's contact problem as arrays (Jacobians, normals, cones);
- :mod:`._solver`: the convex program handed to Clarabel, its status and residuals;
- :mod:`._convex`: the ``statics-friction`` hinge model that steps them, period by period;
- :mod:`._legacy`: the ``statics`` hinge model (the default): an active-set Newton method,
  frictionless contacts.
"""

from tendrilsim.robot.engines.statics._convex import FrictionStaticsHinge
from tendrilsim.robot.engines.statics._hinge import HingeModel
from tendrilsim.robot.engines.statics._legacy import ActiveSetHinge

__all__ = ["ActiveSetHinge", "FrictionStaticsHinge", "HingeModel"]
