"""From solved poses to J_pa, kappa and a status per pose, batched.

:class:`DhjSpec` fixes, once per analysis, how J_pa is formed: the method
(eq. 12 or eq. 14), the point rows and the point-set size p.  :func:`evaluate`
then turns a batch of solved poses into J_pa, its singular values, its
condition number and a status (``ok``, ``unreachable``, or a singularity kind)
for each pose.  No number is reported for a pose whose status is not ``ok``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .batched import det
from .closure import FrameRef
from .errors import ModelError, OptionError
from .homogeneous import (
    DEFAULT_BETA,
    MOTION_ROWS,
    Units,
    best_rows,
    candidate_wrenches,
    canonical_motion,
    check_distinct,
    dhj_eq14,
    inverse_dhj_eq12,
    row_indices,
    rows_measure,
    units_verdict,
)
from .jacobian import GeneralizedJacobian, jacobian_at
from .memo import per_object
from .options import Derivation, Independent, Method
from .solve import SolveResult

if TYPE_CHECKING:
    from .mechanism import Mechanism

SINGULAR_TOL = 1e-10  # relative singular value of the (unit-normalised) J at a singularity
KAPPA_MAX = 1e10  # condition numbers above this are reported as a singularity

STATUS = (
    "ok",
    "unreachable",
    "singular-limb",
    "singular-constraint",
    "singular-actuation",
    "singular-points",
    "joint-limit",
    "mode-change",
)


@dataclass(frozen=True)
class DhjSpec:
    """How J_pa is formed.

    Attributes:
        method: ``"eq12"`` (point rows) or ``"eq14"`` (partitioned form).
        rows: candidate rows used with eq. 12, e.g. ``("$1,20", "$2,20", "$3,20")``.
        p: size of the point set [m] (circumradius and height of the tetrahedron).
        beta: position angles of P_1..P_3 [rad].
        independent: for eq. 14, ``"translation"`` or ``"rotation"``.
        chosen_by: ``"user"``, ``"motion type 1T2R"``, ``"systematic rule"``...
        units: the units verdict.
        beta_from: where beta came from (``"user"``, ``"model file"``, the
            platform joint centres' angles, or the paper's angles and why).
    """

    method: Method
    rows: tuple[str, ...]
    p: float
    beta: tuple[float, ...]
    independent: Independent
    chosen_by: str
    units: Units
    beta_from: str = ""

    @cached_property
    def J_pa0(self) -> np.ndarray:
        """The chosen rows in R0, (f, 6), read-only (the spec of a mechanism is shared by its analyses)."""
        rows = candidate_wrenches(self.p, self.beta)[row_indices(self.rows)]
        rows.setflags(write=False)
        return rows


def reference_solution(mech: Mechanism) -> SolveResult:
    """The reference configuration q = 0 as a one-pose solve result (solved by the loader)."""
    return mech.reference


def attachment_points(mech: Mechanism) -> np.ndarray:
    """Platform-side joint centres in R0 at q = 0, (k, 3) [m].

    Serial limbs: each limb's joint centre on the platform.  Otherwise, on the
    platform's rigid body (its link and the parts welded to it by fixed
    closures, :func:`platform_parts`): the origins of the other closures' frames,
    of the joints hanging from it that are part of a loop, and of the joints that
    carry it (the platform link's in the tree layout, each welded part's).
    """
    ref = reference_solution(mech)
    fk, R, p = ref.placements, ref.state.R[0], ref.state.p[0]
    if mech.topology == "limbs":
        frames = [limb.attachment for limb in mech.limbs]
    else:
        body = mech.platform.joint
        parts = platform_parts(mech)
        frames = [fr for c in mech.closures if c.n_permissions for fr in (c.frame1, c.frame2) if fr.joint in parts]
        model = mech.model
        frames += [
            FrameRef(model.names[j], j, np.eye(3), np.zeros(3))
            for j in range(1, model.njoints)
            if (model.parents[j] in parts and j not in parts and _holds_closure(mech, j))
            or (j == body and not mech.floating)
            or (j in parts and j != body)
        ]
    out = []
    for frame in frames:
        if frame is None:
            continue
        _, pw = frame.world(fk.R[:, frame.joint], fk.p[:, frame.joint])
        out.append(R.T @ (pw[0] - p))
    return np.array(out).reshape(-1, 3)


def platform_parts(mech: Mechanism) -> set[int]:
    """The joints (Pinocchio indices) whose bodies are the platform's: its link's, and those welded to it by
    fixed closures, directly or through other welded parts (the base, 0, excluded)."""
    parts = {mech.platform.joint}
    welds = [(c.frame1.joint, c.frame2.joint) for c in mech.closures if c.n_permissions == 0]
    grown = True
    while grown:
        grown = False
        for a, b in welds:
            for inside, other in ((a, b), (b, a)):
                if inside in parts and other not in parts and other != 0:
                    parts.add(other)
                    grown = True
    return parts


def _holds_closure(mech: Mechanism, joint: int) -> bool:
    """Whether a closure frame lies on the subtree of ``joint`` (the joint is part of a loop)."""
    frames = {fr.joint for c in mech.closures for fr in (c.frame1, c.frame2)}
    return any(joint in mech.model.supports[k] for k in frames)


def default_points(mech: Mechanism) -> tuple[float | None, tuple[float, ...], str]:
    """Point-set size p (platform joint circle radius) and angles beta from the attachments.

    p is the mean in-plane distance from O' of the platform-side joint centres
    (those off O', :func:`attachment_points`); beta are their position angles
    when there are exactly three of them, else the paper's 11 pi/6 - (i - 1) 2 pi/3.
    p is None when no joint centre lies off O' (a serial arm, a wrist with
    every joint at its centre): the caller must give it.  The third value
    says where beta came from, for the output.
    """
    points = attachment_points(mech)
    radius = np.hypot(points[:, 0], points[:, 1])
    off = radius > 1e-6 * mech.length_scale
    paper = "the paper's default, 11 pi/6 - 2 pi (i - 1)/3"
    if not off.any():
        return None, DEFAULT_BETA, f"{paper} (no platform joint centre off O')"
    p = float(radius[off].mean())
    if off.sum() == 3:
        beta = tuple(float(math.atan2(y, x)) for x, y in points[off, :2])
        return p, beta, "the angles of the three platform joint centres"
    k = int(off.sum())
    return p, DEFAULT_BETA, f"{paper} (the platform has {k} joint centre{'' if k == 1 else 's'} off O', not 3)"


TILTED_CENTRES = math.radians(25.0)  # the platform joint centres' plane this far from O''s xy-plane: warned of


def centre_plane_tilt(points: np.ndarray, length_scale: float) -> float | None:
    """About how far [rad] the plane of the platform joint centres ``points`` (k, 3), in the axes of O', is
    tilted from the xy-plane of O', as that plane sees them: the arc cosine of the ratio of their second
    principal spread in the xy-plane to their second one in space (a plane tilted by a from the xy-plane
    foreshortens one direction of a round set of centres by cos a; centres off a plane through O', such as
    a central limb's below it, leave the ratio at 1).  None where they do not span a plane."""
    if len(points) < 3:
        return None
    centred = points - points.mean(axis=0)
    spread_space = np.linalg.svd(centred, compute_uv=False)
    spread_plane = np.linalg.svd(centred[:, :2], compute_uv=False)
    if not spread_space[1] > 1e-6 * length_scale:
        return None
    return float(math.acos(min(1.0, spread_plane[1] / spread_space[1])))


def _warn_tilted_centres(mech: Mechanism, points: np.ndarray) -> None:
    """Warn (once per mechanism) where the platform joint centres lie in a plane tilted from O''s xy-plane: the
    default point set (p, beta) is laid out in that xy-plane, taken as the platform's (a CAD part frame with
    its y or x along the platform's normal gives a point set across the platform and an unintended kappa)."""
    tilt = centre_plane_tilt(points, mech.length_scale)
    memo = per_object(mech)
    if tilt is None or tilt <= TILTED_CENTRES or memo.get("tilted centres warned"):
        return
    memo["tilted centres warned"] = True
    import warnings

    reference = mech.platform.name
    warnings.warn(
        f"{mech.source}: the platform's joint centres lie in a plane tilted about {math.degrees(tilt):.0f} deg from "
        f"the xy-plane of O' (frame '{reference}'), in which the default point set of J_pa (p, beta) is laid out: "
        "give O' a frame whose z is normal to the platform (<pkm:platform reference=...>, --reference FRAME), "
        "or the points (p and beta) yourself",
        stacklevel=4,
    )


def permitted_twists_at_reference(mech: Mechanism) -> np.ndarray:
    """A basis (6, f) of the platform twists the loops permit, at O' in R0 axes.

    Taken at the reference configuration, or at the generic configuration next
    to it when the reference is singular (METHOD.md sec. 7): the range of
    ``T N`` (the same space as the null space of J_c for serial limbs).
    """
    return permitted_twists(mech, mech.structure.sample)


def permitted_twists(mech: Mechanism, solved: SolveResult) -> np.ndarray:
    """A basis (6, f) of the platform twists the loops permit at one solved configuration, at O' in R0 axes."""
    from .graph import feasible_motions, loop_equations

    st = mech.structure
    eq = loop_equations(mech, solved.state, solved.placements)
    N, _ = feasible_motions(eq.K, st.n_feasible)
    U, _, _ = np.linalg.svd((eq.T @ N)[0])  # unit-free platform twists of the feasible motions
    basis = U[:, : st.mobility] / eq.twist_scale[:, None]  # their span, with units back
    R = solved.state.R[0]
    return np.concatenate([R.T @ basis[:3], R.T @ basis[3:]])


def make_spec(
    mech: Mechanism, method=None, rows=None, motion=None, p=None, beta=None, independent=None, systematic: bool = False
) -> DhjSpec:
    """Resolve how J_pa is formed: arguments first, then ``<pkm:jacobian>``, then defaults.

    Rows come from an explicit list, else a motion type (:data:`MOTION_ROWS`),
    else the systematic rule at q = 0 (p = 1 in units of the point set);
    ``systematic=True`` asks for the rule whatever the model says.  Choosing
    rows, a motion type or the rule implies eq. 12.

    Raises:
        OptionError: unknown method, rows or motion type, contradicting choices, p <= 0.
    """
    from .mechanism import require_mechanism

    require_mechanism(mech, "make_spec")
    rows, p, beta = _given_forms(rows, p, beta)
    if systematic or any(option is not None for option in (method, rows, motion, p, beta, independent)):
        return _make_spec(mech, method, rows, motion, p, beta, independent, systematic)
    memo = per_object(mech)  # the model's own spec, resolved once per mechanism (the rule solves poses)
    if "default spec" not in memo:
        memo["default spec"] = _make_spec(mech)
    return memo["default spec"]


def _given_forms(rows, p, beta):
    """Rows, p and beta as :func:`make_spec` works with them: texts read as ``<pkm:jacobian>`` writes them
    (``"$1,20 $2,20"``, ``"100mm"``, ``"330deg 210deg 90deg"``, or each angle a text), other values checked for
    their type (OptionError otherwise)."""
    import numbers

    from .units import ANGLE_LIMIT, parse_kind

    def number(value, what: str, kind: str) -> float:
        if isinstance(value, str):
            return parse_kind(value, kind, what)
        if isinstance(value, np.ndarray) and value.ndim == 0:
            value = value.item()
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
            raise OptionError(f"{what} must be a number or a text with a unit, not {value!r:.60}")
        return float(value)

    try:
        if isinstance(rows, str):
            rows = tuple(rows.replace(";", " ").split())
        elif rows is not None:
            if isinstance(rows, bytes) or not all(isinstance(r, str) for r in rows):
                raise OptionError(
                    f"rows must be row names ('$1,20 $2,20 $3,20' or a sequence of them), not {rows!r:.60}"
                )
            rows = tuple(rows)
        if p is not None:
            p = number(p, "p (the size of the point set, m)", "length")
        if isinstance(beta, str):
            beta = tuple(parse_kind(t, "angle", "beta") for t in beta.replace(",", " ").split())
        elif beta is not None:
            beta = tuple(number(b, "an angle of beta (rad)", "angle") for b in beta)
    except (TypeError, ValueError) as exc:
        raise OptionError(f"rows, p or beta: {exc}") from None
    if beta is not None and not all(np.isfinite(b) for b in beta):
        raise OptionError(f"beta needs three finite angles, got {beta}")
    if beta is not None and not all(abs(b) <= ANGLE_LIMIT for b in beta):
        raise OptionError(f"beta {beta} has an angle beyond 100 turns")
    return rows, p, beta


def _make_spec(
    mech: Mechanism, method=None, rows=None, motion=None, p=None, beta=None, independent=None, systematic: bool = False
) -> DhjSpec:
    """:func:`make_spec`, computed."""
    settings = mech.jacobian
    chooses_rows = rows is not None or motion is not None or systematic
    if sum((rows is not None, motion is not None, bool(systematic))) > 1:
        raise OptionError("give at most one of: rows, a motion type, the systematic rule")
    if chooses_rows and method == "eq14":
        raise OptionError("rows, motion types and the systematic rule choose the point rows of eq. 12, not eq. 14")
    method = method or ("eq12" if chooses_rows else settings.method)
    independent = independent or settings.independent
    if method not in ("eq12", "eq14"):
        raise OptionError(f"method must be 'eq12' or 'eq14', not '{method}'")
    if independent not in ("translation", "rotation"):
        raise OptionError(f"independent must be 'translation' or 'rotation', not '{independent}'")
    units = units_verdict(mech.actuator_kinds, method, independent, mech.actuator_names, mech.label)
    p_default, beta_default, beta_note = (
        default_points(mech)
        if (p is None and settings.radius is None) or (beta is None and settings.angles is None)
        else (None, None, "")
    )
    p = p if p is not None else settings.radius if settings.radius is not None else p_default
    if p is None:
        raise ModelError(
            "no platform-side joint centre lies off O' in the platform plane, so there is no default size of the "
            "point set: give it with <pkm:jacobian radius=...>, the p option (--p), or in Python "
            "p=... (make_spec(mech, p=0.1), sweep(mech, grid, p=0.1), conf.dexterity(p=0.1))",
            mech.source,
        )
    if not (np.isfinite(p) and p > 0):
        raise OptionError(f"the size p of the point set must be a positive length, got {p}")
    from .units import LENGTH_LIMIT

    if p > LENGTH_LIMIT * mech.length_scale:
        raise OptionError(
            f"the size p = {p:.3g} m of the point set is beyond {LENGTH_LIMIT:.0e} times the model size "
            f"({mech.length_scale:.3g} m) of {mech.label}"
        )
    beta_from = "user" if beta is not None else "model file" if settings.angles is not None else beta_note
    beta = tuple(beta) if beta is not None else settings.angles if settings.angles is not None else beta_default
    if len(beta) != 3 or not np.all(np.isfinite(beta)):
        where = f" (<pkm:jacobian angles=...> in {mech.source})" if beta_from == "model file" else ""
        raise OptionError(f"beta{where} needs three finite angles, got {beta}")
    if method == "eq14":
        if mech.f != 3:
            raise OptionError(f"eq. 14 needs a 3-DOF mechanism; {mech.label} has f = {mech.f}")
        wanted = ("x", "y", "z") if independent == "translation" else tuple(mech.pose_coordinates[3:])
        if sorted(mech.task) != sorted(wanted):
            raise OptionError(
                f"eq. 14 with {independent} coordinates needs the task coordinates {' '.join(wanted)}; "
                f"{mech.label} has {' '.join(mech.task)} (use eq. 12 with point rows)"
            )
        return DhjSpec("eq14", (), float(p), beta, independent, "partitioned form", units, beta_from)
    if rows is not None:
        rows, chosen, where = tuple(rows), "user", "the rows option"
    elif motion is not None or (not systematic and settings.rows is None and settings.motion is not None):
        name = canonical_motion(str(motion or settings.motion))
        rows, chosen = MOTION_ROWS[name], f"motion type {name}"
        where = "the motion option" if motion is not None else f"<pkm:jacobian motion=...> in {mech.source}"
        if len(rows) != mech.f:
            raise OptionError(
                f"motion type {name} ({where}) has {len(rows)} degrees of freedom; {mech.label} has f = {mech.f}"
            )
        where = f"motion type {name}, {where}"
    elif not systematic and settings.rows is not None:
        rows, chosen, where = settings.rows, "model file", f"<pkm:jacobian rows=...> in {mech.source}"
    else:
        rows, _ = best_rows(_twists_in_units_of(mech, p), mech.f, beta)
        chosen, where = "systematic rule", ""
    row_indices(rows)
    check_distinct(rows)
    if len(rows) != mech.f:
        raise OptionError(f"{len(rows)} rows given ({' '.join(rows)}) for {mech.label}, which has f = {mech.f}")
    if chosen != "systematic rule":
        _check_rows_measure(mech, tuple(rows), float(p), beta, where)
    laid_out = (p_default is not None and p == p_default) or beta_from == beta_note
    if laid_out and any(not r.startswith("$0,") for r in rows):  # (rows at O' alone need no point set)
        _warn_tilted_centres(mech, attachment_points(mech))
    return DhjSpec("eq12", tuple(rows), float(p), beta, independent, chosen, units, beta_from)


def spec_for(mech: Mechanism, spec: DhjSpec | None, options: dict) -> DhjSpec:
    """The spec an analysis of ``mech`` uses: ``spec`` (checked as :func:`make_spec` checks its options, since it
    may have been made for another mechanism), or ``make_spec(mech, **options)``; not both."""
    known = ("method", "rows", "motion", "p", "beta", "independent", "systematic")
    for name in options:
        if name not in known:
            from .errors import did_you_mean

            guess = did_you_mean(name, known, cutoff=0.6)
            raise TypeError(f"unknown option '{name}'; {guess}the options of J_pa are {', '.join(known)}")
    if spec is None:
        return make_spec(mech, **options)
    if options:
        raise OptionError(f"give either spec or make_spec's options ({', '.join(sorted(options))}), not both")
    if not isinstance(spec, DhjSpec):
        raise TypeError(f"spec must be a DhjSpec (pkm_dhj.make_spec(mech, ...)), not {type(spec).__name__}")
    memo = per_object(mech).setdefault("specs checked", {})
    key = (spec.method, tuple(spec.rows), spec.p, tuple(spec.beta), spec.independent)
    if key not in memo:
        if spec.method == "eq14":
            checked = make_spec(mech, method="eq14", p=spec.p, beta=spec.beta, independent=spec.independent)
        else:
            checked = make_spec(mech, rows=tuple(spec.rows), p=spec.p, beta=spec.beta)
        # (this mechanism's units verdict, with the given spec's account of its choices)
        memo[key] = dataclasses.replace(checked, chosen_by=spec.chosen_by, beta_from=spec.beta_from)
    return memo[key]


MEASURE_TOL = 1e-9  # a measure of the permitted twists below this share of the largest: a motion the rows miss


def _reference_twists(mech: Mechanism) -> np.ndarray:
    """:func:`permitted_twists_at_reference`, found once per mechanism."""
    memo = per_object(mech)
    if "permitted twists" not in memo:
        memo["permitted twists"] = permitted_twists_at_reference(mech)
    return memo["permitted twists"]


def _twists_in_units_of(mech: Mechanism, p: float) -> np.ndarray:
    """:func:`_reference_twists` with its lengths in units of p."""
    B = _reference_twists(mech)
    return np.concatenate([B[:3] / p, B[3:]])


def _check_rows_measure(mech: Mechanism, rows: tuple[str, ...], p: float, beta, where: str) -> None:
    """Refuse point rows (given, or of a motion type) that cannot measure every motion the platform has at the
    reference configuration and at configurations next to it: J_pa would be singular at every pose (each one
    ``singular-points``).

    Structural blindness does not depend on p: the rank is read with lengths in units of the model's size L and
    the points at radii 1/2, 1 and 2 (in L), relative to the largest measure (at least 1: a unit twist moves
    such points by about 1), so that the round-off of the twists' zero components is not scaled up by p or 1/p;
    the largest of the three is the rows' rank.
    """
    L = mech.length_scale

    def rank_at(twists: np.ndarray) -> int:
        B = np.concatenate([twists[:3] / L, twists[3:]])
        ranks = [0]
        for radius in (0.5, 1.0, 2.0):
            s = rows_measure(B, rows, beta, radius)
            ranks.append(int(np.sum(s > MEASURE_TOL * max(float(s[0]), 1.0))))  # (unit twists move points ~1 L)
        return max(ranks)

    rank = rank_at(_reference_twists(mech))
    if rank == mech.f:
        return
    # (blind at the reference only, e.g. O' rows at a symmetric home pose: fine once the platform moves)
    from .graph import samples_near_generic

    samples = samples_near_generic(mech)
    if not samples:
        return  # (no configuration next to the reference to tell: the poses will say)
    rank = max([rank] + [rank_at(permitted_twists(mech, sample)) for sample in samples])
    if rank == mech.f:
        return
    best, _ = best_rows(_twists_in_units_of(mech, p), mech.f, beta)
    raise OptionError(
        f"{mech.label}: the point rows {' '.join(rows)} ({where}) cannot measure every motion the platform has "
        f"(they see at most {rank} of its {mech.f} degrees of freedom at the reference configuration and next to "
        f"it), so J_pa would be singular at every pose; the systematic rule picks {' '.join(best)} (give no rows "
        "and no motion type to use it), or choose the rows of the platform's own motion type"
    )


@dataclass
class DhjBatch:
    """J_pa and its indices at N poses.

    ``J_pa`` (N, f, f); ``singular_values`` (N, f), descending; ``kappa`` (N,);
    ``code`` (N,) index into :data:`STATUS`; ``reasons`` {pose index: why it is
    not ok}.  Entries of poses that are not ``ok`` are NaN.
    """

    J_pa: np.ndarray
    singular_values: np.ndarray
    kappa: np.ndarray
    code: np.ndarray
    reasons: dict
    jacobian: GeneralizedJacobian | None = None
    mode: np.ndarray | None = None  # (N,) mode code (see evaluate), -1 where not ok or undetermined

    def put(self, idx: np.ndarray, other: DhjBatch) -> None:
        """Rows ``idx`` of kappa, the singular values, the status codes and the modes from ``other``'s rows (a
        batch of poses solved again; J_pa and the reasons are left as they are)."""
        for name in ("kappa", "singular_values", "code", "mode"):
            target = getattr(self, name)
            if target is not None:
                target[idx] = getattr(other, name)

    @property
    def status(self) -> np.ndarray:
        """Status names (N,), see :data:`STATUS`."""
        return np.array(STATUS, dtype=object)[self.code]

    @property
    def message(self) -> np.ndarray:
        out = np.full(self.code.shape, "", dtype=object)
        for k, text in self.reasons.items():
            out[k] = text
        return out


GRAM_KAPPA_MAX = 10.0  # singular values from the Gram matrix's eigenvalues below this condition number


def singular_values(M: np.ndarray) -> np.ndarray:
    """Singular values (N, k) of square matrices M (N, k, k), descending.

    From the eigenvalues of M^T M where the condition number is below
    :data:`GRAM_KAPPA_MAX` (the error of s_min^2 is about eps s_max^2, so s_min
    keeps a relative accuracy of eps kappa^2 / 2, 1e-14 at kappa = 10), by SVD
    elsewhere.
    """
    eig = np.linalg.eigvalsh(np.swapaxes(M, 1, 2) @ M)[:, ::-1]
    s = np.sqrt(np.maximum(eig, 0.0))
    rough = ~(s[:, -1] * GRAM_KAPPA_MAX > s[:, 0])
    if rough.any():
        s[rough] = np.linalg.svd(M[rough], compute_uv=False)
    return s


def _unit_free(J: np.ndarray, length: float) -> np.ndarray:
    """J with its linear-velocity columns scaled by a model length and unit rows.

    The rank tests below then do not depend on the unit of length.
    """
    Jn = J.copy()
    Jn[:, :, :3] *= length
    norms = np.linalg.norm(Jn, axis=2, keepdims=True)
    return Jn / np.where(norms > 0, norms, 1.0)


def _maybe_singular(J: np.ndarray, length: float) -> np.ndarray:
    """Poses where J (N, m, 6) may have a relative singular value below SINGULAR_TOL.

    Let Jn be J made unit-free (:func:`_unit_free`).  With unit rows every
    singular value of Jn is at most sqrt(m), so ``sqrt(det(Jn^T Jn)) = prod(s)
    >= 1e3 * SINGULAR_TOL * sqrt(m)^6`` guarantees ``s_min / s_max > SINGULAR_TOL``;
    only the other poses need an SVD.  For square J the determinant of Jn is
    that of J times the row and column scale factors.
    """
    m = J.shape[1]
    if m == 6:
        rows = np.sqrt(
            length**2 * np.einsum("nij,nij->ni", J[:, :, :3], J[:, :, :3])
            + np.einsum("nij,nij->ni", J[:, :, 3:], J[:, :, 3:])
        )
        det = np.abs(np.linalg.det(J)) * length**3 / np.prod(np.where(rows > 0, rows, 1.0), axis=1)
    else:
        Jn = _unit_free(J, length)
        det = np.sqrt(np.abs(np.linalg.det(np.swapaxes(Jn, 1, 2) @ Jn)))
    candidates = det < 1e3 * SINGULAR_TOL * m**3
    out = np.zeros(J.shape[0], bool)
    if candidates.any():
        s = np.linalg.svd(_unit_free(J[candidates], length), compute_uv=False)
        out[candidates] = s[:, -1] < SINGULAR_TOL * s[:, 0]
    return out


def evaluate(
    mech: Mechanism,
    spec: DhjSpec,
    solved: SolveResult,
    keep_jacobian: bool = False,
    want_J_pa: bool = True,
    check_limits: bool = True,
    derivation: Derivation | None = None,
    reference_mode: int | None = None,
) -> DhjBatch:
    """J_pa (eq. 12 or 14), singular values, kappa and status at solved poses.

    With ``want_J_pa=False`` only the singular values and kappa are computed
    (J_pa is left NaN), which is what sweeps store.  ``derivation`` chooses how
    J is formed (:func:`pkm_dhj.jacobian.jacobian_at`).

    The working / assembly mode of each pose (``DhjBatch.mode``, a code) is
    read from signs that change only across singularities: the sign of
    det(J_pa), which flips across a serial or an actuation singularity and
    does not depend on the arbitrary bases (METHOD.md sec. 4), and, for
    serial limbs, each limb's branch sign (:func:`pkm_dhj.jacobian.limb_mode_matrix`:
    an elbow up or down), so that a flip of one limb is seen even when det(J_pa)
    keeps its sign.  With ``reference_mode`` (see :func:`reference_mode`) a
    pose of another mode is flagged ``mode-change``: it was reached only in
    another mode than the reference configuration's.  -1 means undetermined
    (a sign was zero); such poses are not flagged.
    """
    n = solved.state.theta.shape[0]
    f = mech.f
    code = np.zeros(n, np.int8)
    reasons: dict[int, str] = {}

    def flag(idx, name: str, text) -> None:
        code[idx] = STATUS.index(name)
        for k in np.atleast_1d(idx):
            reasons[int(k)] = text(int(k)) if callable(text) else text

    unreachable = np.flatnonzero(~solved.converged)
    if unreachable.size:  # (flagging no pose changes nothing)
        flag(
            unreachable,
            "unreachable",
            lambda k: f"closure '{solved.worst[k]}' residual {solved.residual[k]:.3g} after solving",
        )
    if check_limits and solved.limit_violation is not None:
        names = mech.dof_names
        outside = np.flatnonzero((solved.limit_violation >= 0) & (code == 0))
        if outside.size:
            from .configuration import limits_named

            limits = limits_named(mech)
            flag(outside, "joint-limit", lambda k: f"joint '{names[solved.limit_violation[k]]}' outside its {limits}")
    if not keep_jacobian:  # the compiled path, where it covers the mechanism (pkm_dhj.compiled)
        from . import compiled

        fast = compiled.evaluate(mech, spec, solved, code, reasons, want_J_pa, derivation, reference_mode)
        if fast is not None:
            return fast
    gj = jacobian_at(mech, solved, with_twists=keep_jacobian, derivation=derivation)
    for mask, status, text in gj.flags:
        flag(np.flatnonzero(mask & (code == 0)), status, text)
    J = gj.J
    L = mech.length_scale
    singular = np.flatnonzero(_maybe_singular(J, L) & (code == 0))
    if singular.size:
        rc = 6 - f
        lost = np.zeros(len(singular), bool)
        if gj.J_c.shape[1] and rc > 0:
            s_c = np.linalg.svd(_unit_free(gj.J_c[singular], L), compute_uv=False)
            lost = s_c[:, min(rc, s_c.shape[1]) - 1] / s_c[:, 0] < SINGULAR_TOL
        flag(singular[lost], "singular-constraint", CONSTRAINT_LOST)
        flag(singular[~lost], "singular-actuation", ACTUATION_LOST)
    ok = code == 0
    J_pa = np.full((n, f, f), np.nan)
    sv = np.full((n, f), np.nan)
    kappa = np.full(n, np.nan)
    mode = np.full(n, -1, np.int64)
    if ok.any():
        sel = slice(None) if ok.all() else ok  # avoid copies in the common all-ok case
        if spec.method == "eq12":
            M = inverse_dhj_eq12(J[sel], gj.J_a[sel], spec.J_pa0, solved.state.R[sel])
            s_m = singular_values(M)
            good = s_m[:, -1] > s_m[:, 0] / KAPPA_MAX
            J_ok = np.full_like(M, np.nan)
            if want_J_pa:
                J_ok[good] = np.linalg.inv(M[good])
            with np.errstate(divide="ignore"):  # (an exactly singular M: s_ok inf, and the pose not good)
                s_ok = 1.0 / s_m[:, ::-1]
            sign = np.sign(np.linalg.det(M)).astype(np.int8)  # (LU: a closed form loses the sign near singularities)
        else:
            if J.shape[1] != 6:
                raise OptionError(f"eq. 14 needs a square J; {mech.label} has {J.shape[1]} rows (use eq12)")
            cols = slice(3, 6) if spec.independent == "translation" else slice(0, 3)
            s_w = np.linalg.svd(gj.J_c[sel][:, :, cols], compute_uv=False)
            invertible = s_w[:, -1] > 1e-12 * s_w[:, 0]
            J_ok = np.full((int(ok.sum()), f, f), np.nan)
            J_ok[invertible] = dhj_eq14(gj.J_a[sel][invertible], gj.J_c[sel][invertible], spec.independent)
            s_ok = np.full((int(ok.sum()), f), np.nan)
            s_ok[invertible] = singular_values(J_ok[invertible])
            good = invertible & (s_ok[:, -1] > s_ok[:, 0] / KAPPA_MAX)
            sign = np.zeros(int(ok.sum()), np.int8)
            sign[invertible] = np.sign(det(J_ok[invertible])).astype(np.int8)
        idx = np.flatnonzero(ok)
        code_ok = _mode_code(sign, [b.mode[sel] if b.mode is not None else None for b in gj.limbs])
        mode[idx[good]] = code_ok[good]
        other = np.zeros(len(idx), bool)
        if reference_mode is not None and reference_mode >= 0:
            other = good & (code_ok >= 0) & (code_ok != reference_mode)
            flag(idx[other], "mode-change", MODE_CHANGE)
            good = good & ~other
        J_pa[idx[good]] = J_ok[good]
        sv[idx[good]] = s_ok[good]
        kappa[idx[good]] = s_ok[good, 0] / s_ok[good, -1]
        if spec.method == "eq12":
            flag(idx[~good & ~other], "singular-points", POINTS_SINGULAR)
        else:
            flag(idx[~good & ~other], "singular-actuation", EQ14_SINGULAR)
    return DhjBatch(J_pa, sv, kappa, code, reasons, gj if keep_jacobian else None, mode)


CONSTRAINT_LOST = "constraint singularity: the constraint wrenches J_c lose rank"
ACTUATION_LOST = "actuation singularity: J loses rank while J_c keeps full rank"
POINTS_SINGULAR = "the chosen point rows cannot measure the platform motion here"
EQ14_SINGULAR = "J_ww (or J_vv) is singular: the chosen coordinates are not independent here"
MODE_CHANGE = (
    "reached from the reference configuration only in another working or assembly mode than its own (along "
    "the straight path in task space and those moving one coordinate at a time, each crossing a singularity: "
    "det J_pa or a limb's branch has the other sign)"
)


def _mode_code(det_sign: np.ndarray, limb_signs: list) -> np.ndarray:
    """One integer per pose from the sign of det(J_pa) and the limbs' branch signs; -1 if any sign is 0."""
    code = (det_sign < 0).astype(np.int64)
    undetermined = det_sign == 0
    bit = 2
    for signs in limb_signs:
        if signs is None:
            continue
        code += bit * (signs < 0)
        undetermined |= signs == 0
        bit *= 2
    return np.where(undetermined, -1, code)


def reference_mode(mech: Mechanism, spec: DhjSpec, derivation: Derivation | None = None) -> int:
    """The mode code (see :func:`evaluate`) at the reference configuration (at the generic one next to it if
    q = 0 is singular); -1 when neither gives a regular J_pa (no mode check is then made).  Computed once per
    mechanism, spec and derivation."""
    memo = per_object(mech)
    key = ("reference mode", spec, derivation)
    if key not in memo:
        memo[key] = _reference_mode(mech, spec, derivation)
    return memo[key]


def _reference_mode(mech: Mechanism, spec: DhjSpec, derivation: Derivation | None) -> int:
    # (where cold solves start first: the generic configuration next to a singular reference, within the limits)
    first_sample = mech.system("inverse").starts_from_sample()
    for solved in (mech.structure.sample, mech.reference) if first_sample else (mech.reference, mech.structure.sample):
        batch = evaluate(mech, spec, solved, want_J_pa=False, check_limits=False, derivation=derivation)
        if batch.code[0] == 0 and batch.mode is not None and batch.mode[0] >= 0:
            return int(batch.mode[0])
    return -1
