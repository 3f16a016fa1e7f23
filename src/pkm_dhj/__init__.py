"""pkm_dhj: dimensionally homogeneous Jacobians of parallel manipulators.

Liu, Huang and Chetwynd's method (IEEE T-RO 27(1), 2011) on Pinocchio: load a
parallel mechanism described as a URDF tree plus loop closures, solve its
poses, form the generalized Jacobian J = [J_a; J_c] (eq. 8) and the f x f
dimensionally homogeneous Jacobian J_pa (eqs. 12, 14), and map its condition
number over a workspace.

    import pkm_dhj
    mech = pkm_dhj.load("models/3rps.urdf")
    pose = pkm_dhj.solve_pose(mech, z=0.6364, theta=0.349, psi=0.524)   # [m, rad]
    pose.dexterity().kappa                                                 # 1.2036...
"""

from .analysis import DhjSpec, make_spec
from .configuration import Configuration, Dexterity, solve_forward, solve_pose
from .errors import (
    ClosureError,
    CoordinateError,
    JointLimitError,
    MixedActuationError,
    MobilityError,
    ModeChangeError,
    ModeChangeWarning,
    ModelError,
    NameNotFound,
    OptionError,
    PkmError,
    SingularityError,
    SweepFileError,
    TopologyError,
    UnreachablePoseError,
)
from .homogeneous import CANDIDATE_ROWS, MOTION_ROWS
from .model import Mechanism, load, loads

__version__ = "0.1.0"

__all__ = [
    "CANDIDATE_ROWS",
    "MOTION_ROWS",
    "ClosureError",
    "Configuration",
    "CoordinateError",
    "JointLimitError",
    "Dexterity",
    "DhjSpec",
    "Mechanism",
    "MixedActuationError",
    "MobilityError",
    "ModeChangeError",
    "ModeChangeWarning",
    "ModelError",
    "NameNotFound",
    "OptionError",
    "PkmError",
    "SingularityError",
    "SweepFileError",
    "TopologyError",
    "UnreachablePoseError",
    "load",
    "loads",
    "make_spec",
    "solve_forward",
    "solve_pose",
]
