"""A solved pose of a mechanism, and the Jacobians at it.

A :class:`Configuration` is read-only: it holds every joint value, the
platform pose and the closure residual of one pose, computed once.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .analysis import STATUS, DhjBatch, DhjSpec, evaluate, make_spec, reference_mode, spec_for
from .errors import (
    CoordinateError,
    JointLimitError,
    ModeChangeError,
    ModeChangeWarning,
    SingularityError,
    UnreachablePoseError,
)
from .kinematics import PRISMATIC
from .mechanism import require_mechanism
from .memo import per_object
from .options import Derivation, Method, Mode
from .solve import POSE_EQUATION, PoseState, SolveResult, system, task_array
from .units import coordinate_kind, reduce_angle, value_problem

if TYPE_CHECKING:
    from .jacobian import GeneralizedJacobian
    from .mechanism import Mechanism


@dataclass(frozen=True)
class Dexterity:
    """J_pa at one pose and what it means.

    Attributes:
        J_pa: (f, f) dimensionally homogeneous Jacobian, ``J_pa v_pa = qdot_a``.
        singular_values: (f,) descending.
        kappa: condition number of J_pa.
        rows: candidate rows used (eq. 12), empty for eq. 14.
        method: ``"eq12"`` or ``"eq14"``.
        spec: the full specification (p, beta, how the rows were chosen, units).
    """

    J_pa: np.ndarray
    singular_values: np.ndarray
    kappa: float
    rows: tuple[str, ...]
    method: Method
    spec: DhjSpec

    def __post_init__(self):
        for array in (self.J_pa, self.singular_values):  # (read-only, as the result is)
            array.setflags(write=False)

    @property
    def dimensionless(self) -> bool:
        return self.spec.units.dimensionless


class Configuration:
    """One solved pose: joint values, platform pose, residual.

    Built by :func:`solve_pose` (task coordinates -> joints) or
    :func:`solve_forward` (actuator values -> pose).
    """

    def __init__(self, mech: Mechanism, result: SolveResult, index: int = 0, from_reference: bool = False):
        self.mechanism = mech
        self.from_reference = from_reference  # reached by continuation from q = 0 (its mode is checked)
        self._result = result
        self._index = index
        self._default_batch: DhjBatch | None = None  # the model's own spec's J_pa, where solving found it already
        state = result.state
        self._theta, self._R, self._p = (a[index].copy() for a in (state.theta, state.R, state.p))
        for array in (self._theta, self._R, self._p):
            array.flags.writeable = False
        self.residual = float(result.residual[index])

    @property
    def theta(self) -> np.ndarray:
        """Every one-DOF joint value (ndof,) [rad or m], displacement from q = 0 (read-only)."""
        return self._theta

    @property
    def R_world_platform(self) -> np.ndarray:
        """The platform frame's orientation in the base frame (3, 3) (read-only)."""
        return self._R

    @property
    def p_world_Oprime(self) -> np.ndarray:
        """O' in the base frame (3,) [m] (read-only)."""
        return self._p

    @property
    def coordinates(self) -> dict[str, float]:
        """All six pose coordinates [m, rad], task and parasitic."""
        coords = np.concatenate([self.p_world_Oprime, self._result.state.angles[self._index]])
        return dict(zip(self.mechanism.pose_coordinates, map(float, coords)))

    @property
    def task_coordinates(self) -> dict[str, float]:
        coords = self.coordinates
        return {c: coords[c] for c in self.mechanism.task}

    @property
    def joints(self) -> dict[str, float]:
        """Every one-DOF joint value by name [rad or m] (displacement from q = 0)."""
        return dict(zip(self.mechanism.dof_names, map(float, self.theta)))

    @property
    def actuators(self) -> dict[str, float]:
        mech = self.mechanism
        return {mech.dof_names[d]: float(self.theta[d]) for d in mech.actuators}

    @property
    def T_world_platform(self) -> pin.SE3:
        return pin.SE3(self.R_world_platform, self.p_world_Oprime)

    def pinocchio_q(self) -> np.ndarray:
        """Pinocchio configuration vector of this pose (for visualisation)."""
        return pinocchio_configuration(self.mechanism, self.theta, self.R_world_platform, self.p_world_Oprime)

    def _one(self) -> SolveResult:
        return self._result.take(slice(self._index, self._index + 1))

    def generalized_jacobian(self, derivation: Derivation | None = None) -> GeneralizedJacobian:
        """J = [J_a; J_c] (eq. 8) at O' in world axes.

        ``derivation``: ``"limbs"`` (the limbs' screw systems and their bases,
        METHOD.md sec. 2), ``"graph"`` (the loop velocity equations, sec. 7), or
        None for the mechanism's own (limbs where it has serial limbs).
        """
        from .jacobian import jacobian_at

        return jacobian_at(self.mechanism, self._one(), derivation=derivation)

    def dexterity(self, spec: DhjSpec | None = None, derivation: Derivation | None = None, **options) -> Dexterity:
        """J_pa, its singular values and kappa (eq. 12 or 14).

        Keyword options (``method``, ``rows``, ``motion``, ``p``, ``beta``,
        ``independent``) override the model's ``<pkm:jacobian>`` settings.
        ``derivation`` (``"limbs"`` or ``"graph"``) chooses how J is formed
        (default: the mechanism's own, see :meth:`generalized_jacobian`).

        A configuration solved from task coordinates by continuation from
        q = 0 must lie in the reference configuration's working and assembly
        mode (as in sweeps); one started from a given configuration, or solved
        from actuator values, keeps its own.

        Raises:
            SingularityError: the pose is singular; ``kind`` says which.
            ModeChangeError: the pose was reached only in another mode than the reference's.
        """
        mech = self.mechanism
        own = spec is None and not options and derivation is None  # (the model's own spec and J: as solved)
        if spec is None and not options and (derivation is None or type(derivation) is str):
            spec, mode = _default_spec_and_mode(mech, derivation, self.from_reference)
        else:
            spec = spec_for(mech, spec, options)
            mode = reference_mode(mech, spec, derivation) if self.from_reference else None
        # the one-pose result itself: evaluate only reads the solved poses, and what it returns is new arrays
        result = self._result
        solved = result if self._index == 0 and result.state.theta.shape[0] == 1 else self._one()
        if own and self._default_batch is not None:
            batch = self._default_batch
        else:
            batch = evaluate(mech, spec, solved, check_limits=False, derivation=derivation, reference_mode=mode)
        status = STATUS[batch.code[0]]
        if status == "mode-change":
            hint = ""
            if mech.structure.reference_singular:  # (the reference's mode is then a generic neighbour's)
                hint = (
                    "; the reference configuration q = 0 is singular, so the reference mode is that of a generic "
                    "configuration next to it: give a reference in the mode wanted (reference_q=..., --reference-q) "
                    "or solve from a start configuration"
                )
            elif mech.assembly is not None and mech.assembly.needed and not mech.assembly.start:
                hint = (
                    "; the reference mode is that of the configuration assembled nearest the file's q = 0 (the "
                    "load warning says how far it moved): if that is not the configuration meant, give it "
                    "(reference_q=..., --reference-q)"
                )
            raise ModeChangeError(f"{mech.label}: at {self._describe()} the pose is {batch.reasons[0]}{hint}")
        if status != "ok":
            raise SingularityError(f"{mech.label}: {batch.reasons[0]} at {self._describe()}", status.split("-")[-1])
        return Dexterity(batch.J_pa[0], batch.singular_values[0], float(batch.kappa[0]), spec.rows, spec.method, spec)

    def _describe(self) -> str:
        return pose_text(self.task_coordinates)

    def __repr__(self) -> str:
        return f"Configuration({self.mechanism.name}: {self._describe()}, residual={self.residual:.2g})"


def _default_spec_and_mode(mech: Mechanism, derivation, from_reference: bool) -> tuple[DhjSpec, int | None]:
    """The model's own spec and (for a pose reached from q = 0) its reference mode, looked up once per
    mechanism."""
    memo = per_object(mech)
    key = ("dexterity defaults", derivation, from_reference)
    defaults = memo.get(key)
    if defaults is None:
        spec = make_spec(mech)
        defaults = memo[key] = spec, reference_mode(mech, spec, derivation) if from_reference else None
    return defaults


def pose_text(coordinates: dict[str, float]) -> str:
    """``z=0.6364 m, theta=0.349066 rad``: task coordinates for messages, SI with their units."""
    return ", ".join(f"{k}={v:.6g} {'m' if coordinate_kind(k) == 'length' else 'rad'}" for k, v in coordinates.items())


def pinocchio_configuration(mech: Mechanism, theta, R_world_platform, p_world_Oprime) -> np.ndarray:
    """Pinocchio configuration vector from one-DOF joint values and the platform pose.

    ``theta`` (ndof,) [rad or m] are displacements from q = 0; ``R_world_platform``
    (3, 3) and ``p_world_Oprime`` (3,) [m] the pose of the platform frame O'.  In
    the floating layout the free-flyer is placed from that pose.
    """
    kin = mech.kinematics
    freeflyer = None
    if mech.floating:
        assert kin.freeflyer is not None
        plat = mech.platform
        T_world_platform = pin.SE3(np.asarray(R_world_platform, float), np.asarray(p_world_Oprime, float))
        M_world_joint = T_world_platform * pin.SE3(plat.R, plat.p).inverse()
        M_q = pin.SE3(kin.R_place[kin.freeflyer], kin.p_place[kin.freeflyer]).inverse() * M_world_joint
        freeflyer = pin.SE3ToXYZQUAT(M_q)
    return kin.pin_configuration(np.asarray(theta, float), freeflyer)


def _raise_unreachable(
    mech: Mechanism, result: SolveResult, what: str | Callable[[], str], check_limits: bool = True
) -> None:
    """Raise when ``result`` (one pose) is not a usable solution; ``what`` (or what it returns) names the pose."""
    converged = bool(result.converged[0])
    flipped = result.flipped is not None and bool(result.flipped[0])
    outside = check_limits and converged and result.limit_violation is not None and result.limit_violation[0] >= 0
    if converged and not flipped and not outside:
        return  # the common case: the message is not needed
    if callable(what):
        what = what()
    if outside:
        assert result.limit_violation is not None
        d = int(result.limit_violation[0])
        lower, upper = system(mech, "inverse").limits
        name, value = mech.dof_names[d], float(result.state.theta[0, d])
        unit = "m" if mech.kinematics.dof_kind[d] == PRISMATIC else "rad"
        raise JointLimitError(
            f"{mech.label}: {what} puts joint '{name}' at {value:.6g} {unit}, outside its {limits_named(mech)} "
            f"[{_limit_shown(lower[d])}, {_limit_shown(upper[d])}] {unit}",
            name,
            value,
            float(lower[d]),
            float(upper[d]),
        )
    if flipped:
        raise UnreachablePoseError(
            f"{mech.label}: at {what} the closure equations only hold with a closure turned half a turn from its "
            "reference orientation (a spurious solution); start from a configuration nearer to the pose",
            str(result.worst[0]),
            float(result.residual[0]),
        )
    if not converged:
        closure, residual = str(result.worst[0]), float(result.residual[0])
        where = "the platform's pose" if closure == POSE_EQUATION else f"closure '{closure}'"  # (not a closure)
        singular = mech.loaded and mech.structure.reference_singular
        hint = (
            "; the reference configuration is singular (stretched out or folded), and continuation from it or its "
            "generic neighbour may fail on the way: give a reference configuration nearer the pose (reference_q=..., "
            "--reference-q) or solve from a start configuration"
            if singular
            else ""
        )
        raise UnreachablePoseError(
            f"{mech.label}: cannot reach {what}: {where} keeps a residual of {residual:.3g} "
            f"(m or rad) after {result.iterations} iterations; the pose is outside the workspace or the "
            f"starting configuration is too far from it{hint}",
            closure,
            residual,
        )


def solve_pose(mech: Mechanism, start: Configuration | None = None, check_limits: bool = True, **task) -> Configuration:
    """Inverse problem: the configuration at given task coordinates [m, rad].

    Example: ``solve_pose(mech, z=0.6364, theta=0.349, psi=0.524)``.

    Without ``start``, the pose is reached by continuation from q = 0 and so
    lies in the reference configuration's assembly mode: along the straight path in task
    space, or where that ends in another working mode, along a path moving one task
    coordinate at a time that ends in the reference one (:mod:`pkm_dhj.paths`).  Where no
    such path does (each crosses a singularity), the configuration found is returned with a
    warning that it lies in another working mode; its ``.dexterity()`` raises ModeChangeError.

    Raises:
        UnreachablePoseError: no configuration closes the loops (names the closure).
        JointLimitError: one does, but a joint leaves its URDF limits.
    """
    require_mechanism(mech, "solve_pose")
    task = checked_task(mech, task, "pose")

    def text() -> str:
        return pose_text(task)

    # task coordinates only (numbers, as checked_task made them): formatted only for an error message; other
    # names are formatted at once, as a value that is no number fails to format before task_array refuses them
    what = text if all(name in mech.task for name in task) else text()
    return _solve_one(mech, "inverse", task_array(mech, task), start, what, check_limits)


def _limit_shown(value: float) -> str:
    """A joint limit for a message: ``0`` for the 1e-300 of a joint locked at 0 (``urdf_checks._lock``)."""
    return f"{0.0 if abs(value) < 1e-200 else value + 0.0:.6g}"


def _number(mech: Mechanism, name: str, value, what: str, kind: str) -> float:
    """A coordinate's or actuator's value [SI]: a number, or a text with a unit that suits ``kind`` ("length" or
    "angle": ``"636.4mm"``, ``"20deg"``), as the command line takes it."""
    if isinstance(value, (bool, np.bool_)):  # (True is 1 to float(): no coordinate means that)
        raise CoordinateError(f"{mech.source}: {what} {name}={value!r} is not a number")
    if isinstance(value, str):
        from .units import parse_kind

        try:
            return parse_kind(value.strip(), kind, name)
        except ValueError as exc:
            raise CoordinateError(f"{mech.source}: {what} {exc}") from None
    try:
        return float(value)
    except (TypeError, ValueError):
        raise CoordinateError(f"{mech.source}: {what} {name}={value!r:.40} is not a number") from None


def checked_task(mech: Mechanism, task, what: str = "pose") -> dict:
    """Task coordinates [m, rad] checked against the model's scale, orientation angles reduced modulo a turn.

    Lengths beyond :data:`~pkm_dhj.units.LENGTH_LIMIT` times ``mech.length_scale``
    and angles beyond :data:`~pkm_dhj.units.ANGLE_LIMIT_TURNS` turns are refused
    (CoordinateError naming the coordinate and the model file); an orientation
    angle beyond a full turn is the same orientation as that angle less whole
    turns, and is reduced so, to [-180 deg, 180 deg] (370 deg -> 10 deg, see
    :func:`~pkm_dhj.units.reduce_angle`).  Names that are not task coordinates
    are passed on unchanged (for the caller to refuse).
    """
    out = {}
    for name, raw in task.items():
        if name not in mech.task:
            out[name] = raw
            continue
        kind = coordinate_kind(name)
        value = _number(mech, name, raw, what, kind)
        problem = value_problem(value, kind, mech.length_scale)
        if problem is not None:
            raise CoordinateError(f"{mech.source}: {what} {name}: {problem}")
        out[name] = reduce_angle(value) if kind == "angle" else value
    return out


def checked_actuators(mech: Mechanism, actuators, what: str = "actuator value") -> dict:
    """Actuator values checked as :func:`checked_task` checks task coordinates (revolute ones reduced modulo a turn)."""
    kinds = dict(zip(mech.actuator_names, mech.actuator_kinds))
    out = {}
    for name, raw in actuators.items():
        if name not in kinds:
            out[name] = raw
            continue
        kind = "length" if kinds[name] == "prismatic" else "angle"
        value = _number(mech, name, raw, what, kind)
        problem = value_problem(value, kind, mech.length_scale)
        if problem is not None:
            raise CoordinateError(f"{mech.source}: {what} {name}: {problem}")
        out[name] = reduce_angle(value) if kind == "angle" else value
    return out


def solve_forward(
    mech: Mechanism, start: Configuration | None = None, check_limits: bool = True, **actuators
) -> Configuration:
    """Forward problem: the configuration at given actuator values [m or rad].

    Actuator values are displacements from q = 0, keyed by joint name.
    """
    require_mechanism(mech, "solve_forward")
    if start is not None and not isinstance(start, Configuration):
        raise TypeError(
            f"solve_forward: start must be a Configuration, not {type(start).__name__}; give the actuator values as "
            "keywords (solve_forward(mech, leg1_P=0.1, ...) or solve_forward(mech, **values))"
        )
    names = mech.actuator_names
    actuators = checked_actuators(mech, actuators)
    missing = [n for n in names if n not in actuators]
    extra = [n for n in actuators if n not in names]
    if missing or extra:
        problems = ([f"missing {' '.join(missing)}"] if missing else []) + (
            [f"not actuators: {' '.join(extra)}"] if extra else []
        )
        raise CoordinateError(f"{mech.label}: the actuators are {' '.join(names)}; {'; '.join(problems)}")
    values = np.array([[float(actuators[n]) for n in names]])
    if not np.all(np.isfinite(values)):
        raise CoordinateError(f"{mech.label}: actuator values must be finite, got {actuators}")
    if check_limits:
        _check_actuator_limits(mech, values[0])

    def text() -> str:  # numbers only (checked above), formatted only for an error message
        units = {n: "m" if k == "prismatic" else "rad" for n, k in zip(mech.actuator_names, mech.actuator_kinds)}
        return "actuator values " + ", ".join(f"{k}={v:.6g} {units[k]}" for k, v in actuators.items())

    return _solve_one(mech, "forward", values, start, text, check_limits)


def limits_named(mech: Mechanism) -> str:
    """What messages call a joint's limits, in the words of the model's file: ``URDF limits``, or ``range in the
    MJCF file`` for a MuJoCo model (read from the file once per mechanism)."""
    memo = per_object(mech)
    if "limits named" not in memo:
        from .mjcf import is_mjcf

        memo["limits named"] = "range in the MJCF file" if is_mjcf(mech.source) else "URDF limits"
    return memo["limits named"]


def _check_actuator_limits(mech: Mechanism, values: np.ndarray) -> None:
    """Refuse an actuator value outside its joint's limits (no pose has it; the solver would only fail)."""
    sys = system(mech, "forward")
    lower, upper = sys.limits
    low, high = sys.limit_bounds()  # (the limits widened against round-off, as the solved joints are tested)
    for k, name in enumerate(mech.actuator_names):
        d = mech.dof_names.index(name)
        if not low[d] <= values[k] <= high[d]:
            unit = "m" if mech.kinematics.dof_kind[d] == PRISMATIC else "rad"
            raise JointLimitError(
                f"{mech.label}: actuator value {name}={values[k]:.12g} {unit} is outside the joint's "
                f"{limits_named(mech)} "
                f"[{lower[d]:.12g}, {upper[d]:.12g}] {unit}",
                name,
                float(values[k]),
                float(lower[d]),
                float(upper[d]),
            )


def _solve_one(
    mech: Mechanism, mode: Mode, values: np.ndarray, start, what: str | Callable[[], str], check_limits: bool
) -> Configuration:
    """Solve one pose from ``start`` (Newton) or from q = 0 (continuation), or raise."""
    if start is not None and not isinstance(start, Configuration):
        raise TypeError(f"start must be a Configuration (a solved pose), not {type(start).__name__}")
    if start is not None and start.mechanism is not mech and start.mechanism.digest != mech.digest:
        raise CoordinateError(
            f"{mech.label}: start is a configuration of {start.mechanism.label}; start from a pose of this mechanism"
        )
    if not isinstance(check_limits, (bool, np.bool_)):
        raise TypeError(f"check_limits must be True or False, not {check_limits!r:.40}")
    sys = system(mech, mode)
    batch = None
    if start is None:
        result = sys.solve_from_reference(values)
        if mode == "inverse" and bool(result.converged[0]):
            result, batch = _in_reference_mode(mech, values, result, bool(check_limits))
    else:
        state = _state_of(start)
        sys.set_targets(state, values)
        result = sys.solve(state)
    _raise_unreachable(mech, result, what, check_limits)
    if batch is not None and STATUS[batch.code[0]] == "mode-change":
        warnings.warn(
            f"{mech.label}: at {what() if callable(what) else what} the pose is {batch.reasons[0]}; the "
            "configuration found is returned, but its dexterity is refused (ModeChangeError): solve from a start "
            "configuration in the mode wanted",
            ModeChangeWarning,
            stacklevel=3,
        )
    # the working mode is checked for cold inverse solves; forward ones are pinned by the given actuator values
    conf = Configuration(mech, result, from_reference=start is None and mode == "inverse")
    conf._default_batch = batch  # (J_pa under the model's own spec, found with the mode: .dexterity()'s)
    return conf


def _in_reference_mode(
    mech: Mechanism, values: np.ndarray, result: SolveResult, check_limits: bool
) -> tuple[SolveResult, DhjBatch | None]:
    """A pose continuation from q = 0 reached only in another working mode (under the model's own spec), solved
    along the paths that move one task coordinate at a time where one reaches it in the reference mode
    (:mod:`pkm_dhj.paths`); else ``result`` as it is (``.dexterity()`` then says so).  Returns the solution and
    its J_pa batch under the model's own spec (as ``.dexterity()`` finds it), or None where the pose was
    solved again."""
    from .errors import PkmError
    from .paths import MODE_CHANGE, retry_mode_changes

    try:
        spec, mode = _default_spec_and_mode(mech, None, True)
    except PkmError:  # (no spec of its own, e.g. no default p: .dexterity(p=...) says so, and checks the mode)
        return result, None
    batch = evaluate(mech, spec, result, check_limits=False, reference_mode=mode)
    if mode is None or mode < 0 or batch.code[0] != MODE_CHANGE:
        return result, batch
    tol = system(mech, "inverse").tol
    retried = retry_mode_changes(mech, spec, lambda k: values[k], tol, mode, batch.code, check_limits)
    return (result, batch) if retried is None else (retried[1], None)


def _state_of(conf: Configuration) -> PoseState:
    coordinates = conf.coordinates
    angles = np.array([[coordinates[c] for c in conf.mechanism.pose_coordinates[3:]]])
    return PoseState(
        conf.theta[None].copy(), conf.R_world_platform[None].copy(), conf.p_world_Oprime[None].copy(), angles
    )
