"""The loaded mechanism: an immutable description plus what the loader derived from it."""

from __future__ import annotations

from dataclasses import dataclass, field

import pinocchio as pin

from .assembly import Assembly
from .closure import Closure, FrameRef
from .graph import LoopStructure
from .kinematics import TreeKinematics
from .limbs import Limb
from .options import Independent, Method, Mode, Orientation, Topology
from .rotations import ORIENTATIONS
from .solve import PoseSystem, SolveResult
from .sources import Overrides

POSITION_NAMES = ("x", "y", "z")


@dataclass(frozen=True)
class JacobianSettings:
    """How J_pa is formed for this mechanism (``<pkm:jacobian>``)."""

    method: Method = "eq12"
    motion: str | None = None
    rows: tuple[str, ...] | None = None
    radius: float | None = None
    angles: tuple[float, ...] | None = None
    independent: Independent = "translation"


@dataclass(frozen=True)
class Mechanism:
    """A loaded, validated parallel mechanism (immutable).

    Besides the description read from the file (model, closures, limbs,
    actuators, task), the loader stores what follows from it: ``structure``,
    the generic dimensions of the loop velocity equations (mobility, idle
    mobilities, METHOD.md sec. 7), and ``reference``, the solved reference
    configuration q = 0 (joint placements included).  Pose solvers are built
    on first use by :meth:`system`.
    """

    name: str
    source: str
    xml: str
    model: pin.Model
    kinematics: TreeKinematics
    platform: FrameRef
    floating: bool
    closures: list[Closure]
    limbs: list[Limb]
    actuators: tuple[int, ...]
    task: tuple[str, ...]
    orientation: Orientation
    jacobian: JacobianSettings
    length_scale: float
    platform_link: str = ""
    mobility: int = 0
    topology: Topology = "limbs"
    topology_note: str = ""
    overrides: Overrides = field(default_factory=lambda: Overrides())
    assembly: Assembly | None = None  # how the reference configuration was assembled (set by the loader)
    misfit: float = 0.0  # closure residual of the least-squares reference [m]: > 0 for CAD models closing to ~um
    _structure: LoopStructure | None = field(default=None, repr=False)
    _reference: SolveResult | None = field(default=None, repr=False)
    _systems: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def label(self) -> str:
        """``3rps (models/3rps.urdf)``: the model's name, then its file, as messages name the model."""
        return self.name if self.source in ("", self.name) else f"{self.name} ({self.source})"

    @property
    def structure(self) -> LoopStructure:
        """Generic dimensions of the loop velocity equations (mobility, idle mobilities), found by the loader."""
        if self._structure is None:
            raise RuntimeError(f"{self.name}: the loop structure is computed by the loader; use pkm_dhj.load")
        return self._structure

    @property
    def reference(self) -> SolveResult:
        """The solved reference configuration q = 0 (one pose), found by the loader."""
        if self._reference is None:
            raise RuntimeError(f"{self.name}: the reference configuration is solved by the loader; use pkm_dhj.load")
        return self._reference

    @property
    def stall_tolerance(self) -> float:
        """Closure residual accepted where Newton stalls [m or rad]: 0 for exact models, else ten times the
        misfit (the least-squares residual of the reference), at most the CAD tolerance."""
        from .assembly import CAD_TOLERANCE

        return min(10.0 * self.misfit, CAD_TOLERANCE * self.length_scale) if self.misfit > 0 else 0.0

    @property
    def rank_tolerance(self) -> float:
        """Relative singular value below which a direction is lost in the structure found at load time
        (RANK_TOL; INEXACT_RANK_TOL for CAD models, whose near-misses are structural)."""
        from .graph import INEXACT_RANK_TOL, RANK_TOL

        return INEXACT_RANK_TOL if self.misfit > 0 else RANK_TOL

    @property
    def pose_rank_tolerance(self) -> float:
        """The same at each pose: RANK_TOL, or for CAD models ten times the relative misfit (so near-singular
        poses keep their kappa; the near-miss directions are already left out of the generic structure)."""
        from .graph import RANK_TOL

        return max(RANK_TOL, 10.0 * self.misfit / self.length_scale)

    @property
    def loaded(self) -> bool:
        """Whether the loader has completed this mechanism (structure and reference known)."""
        return self._structure is not None and self._reference is not None

    def system(self, mode: Mode) -> PoseSystem:
        """The pose solver of this mechanism for ``mode`` (``"inverse"``, ``"forward"`` or ``"velocity"``)."""
        if mode not in self._systems:
            if mode not in ("inverse", "forward", "velocity"):
                raise ValueError(f"mode must be 'inverse', 'forward' or 'velocity', not '{mode}'")
            self._systems[mode] = PoseSystem(self, mode)
        return self._systems[mode]

    @property
    def digest(self) -> str:
        """SHA-256 of the model text (with the load options and the robot.yaml read with it, where there is one):
        sweeps record it, so a sweep is never shown with another model."""
        import hashlib

        from .conventions import robot_yaml_bytes
        from .memo import per_object

        memo = per_object(self)
        if "digest" in memo:  # (the robot.yaml as it was when first asked: editing it later changes no digest)
            return memo["digest"]
        given = self.overrides.as_kwargs()
        text = self.xml if not given else self.xml + "\n<!-- load options: " + repr(sorted(given.items())) + " -->"
        digest = hashlib.sha256(text.encode("utf-8"))
        yaml = robot_yaml_bytes(self.source)
        if yaml:
            digest.update(b"\n<!-- robot.yaml -->\n" + yaml)
        memo["digest"] = digest.hexdigest()
        return memo["digest"]

    # ----- names -----------------------------------------------------------
    @property
    def pose_coordinates(self) -> tuple[str, ...]:
        """The six pose coordinates: x, y, z of O' [m] and three angles [rad]."""
        return POSITION_NAMES + ORIENTATIONS[self.orientation]

    @property
    def parasitic(self) -> tuple[str, ...]:
        """Pose coordinates that are not task coordinates."""
        return tuple(c for c in self.pose_coordinates if c not in self.task)

    @property
    def dof_names(self) -> tuple[str, ...]:
        """The one-DOF joints' names, in the order of ``theta`` (a tuple: the mechanism is immutable)."""
        return tuple(self.kinematics.dof_names)

    @property
    def actuator_names(self) -> list[str]:
        return [self.kinematics.dof_names[d] for d in self.actuators]

    @property
    def actuator_kinds(self) -> list[str]:
        return [self.kinematics.dof_kind[d] for d in self.actuators]

    @property
    def f(self) -> int:
        """Degrees of freedom of the mechanism (number of actuators)."""
        return len(self.actuators)

    @property
    def idle(self) -> int:
        """Number of internal (idle) mobilities: joint motions that move neither the platform nor an actuator."""
        return self.structure.idle

    def __repr__(self) -> str:
        parts = f"limbs={len(self.limbs)}" if self.topology == "limbs" else "graph"
        idle = f", idle={self.idle}" if self.idle else ""
        return (
            f"Mechanism('{self.name}', f={self.f}, {parts}{idle}, "
            f"task={' '.join(self.task)}, layout={'floating' if self.floating else 'tree'})"
        )


__all__ = ["Mechanism", "JacobianSettings", "POSITION_NAMES"]


def require_mechanism(mech, what: str) -> None:
    """Refuse, as a TypeError naming ``what``, a first argument that is not a loaded :class:`Mechanism`."""
    if not isinstance(mech, Mechanism):
        raise TypeError(
            f"{what}: the mechanism must be a Mechanism (mech = pkm_dhj.load('model.urdf')), not "
            f"{type(mech).__name__} {mech!r:.60}"
        )
