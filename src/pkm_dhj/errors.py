"""One exception hierarchy for pkm_dhj.

Every error derives from :class:`PkmError`.  Messages name the file, the XML
element, the joint, frame or closure concerned, and say what to do.
"""

from __future__ import annotations


class PkmError(Exception):
    """Base class of every error raised by pkm_dhj.

    Errors pickle with their message and attributes whatever their constructor takes (a worker process's error
    reaches the process that started the work as it was raised).
    """

    def __reduce__(self):
        return _rebuilt, (type(self), self.args, self.__dict__)


def _rebuilt(cls, args, state):
    """An error of class ``cls`` with its ``args`` and attributes, its constructor not called (unpickling)."""
    error = cls.__new__(cls)
    error.args = args
    error.__dict__.update(state)
    return error


class ModelError(PkmError):
    """A mechanism description is invalid.

    Attributes:
        source: the file (or ``"<string>"``) the description came from.
        element: the XML element at fault, as text, or ``None``.
    """

    def __init__(self, message: str, source: str | None = None, element: str | None = None):
        self.source = source
        self.element = element
        where = ""
        if source is not None:
            where = f"{source}: "
        if element is not None:
            where += f"{element}: "
        super().__init__(where + message)


class NameNotFound(ModelError):
    """A link, joint or frame name that the model does not have."""

    def __init__(self, kind: str, name: str, available, source=None, element=None, note: str = ""):
        self.kind = kind
        self.name = name
        self.available = sorted(set(available))
        shown = ", ".join(self.available[:40])
        more = " ..." if len(self.available) > 40 else ""
        near = None if note else nearest(name, self.available)  # (a note says what the name is)
        why = f" ({note})" if note else ""
        if not self.available:  # (nothing to list, nor to suggest)
            listing = f"the model has no {plural(kind)}"
        else:
            listing = (f"did you mean '{near}'? The model has: " if near else "the model has: ") + shown + more
        super().__init__(f"no {kind} named '{name}'{why}; {listing}", source, element)


def plural(noun: str) -> str:
    """``joint`` -> ``joints``, ``body`` -> ``bodies``, ``axis`` -> ``axes`` (the last word of ``noun``)."""
    if noun.endswith("is"):
        return noun[:-2] + "es"
    if noun.endswith("y") and noun[-2:-1] not in tuple("aeiou"):
        return noun[:-1] + "ies"
    if noun.endswith(("s", "x", "ch", "sh")):
        return noun + "es"
    return noun + "s"


def did_you_mean(name: str, available, cutoff: float = 0.75) -> str:
    """``"did you mean 'z'? "`` for the :func:`nearest` name, or ``""`` where none is near."""
    near = nearest(name, available, cutoff)
    return f"did you mean '{near}'? " if near else ""


def nearest(name: str, available, cutoff: float = 0.75) -> str | None:
    """The available name closest to ``name`` (case aside), where one is close enough to be a typo (difflib's
    similarity ratio at least ``cutoff``)."""
    import difflib

    lowered = {str(a).lower(): str(a) for a in available}
    close = difflib.get_close_matches(str(name).lower(), list(lowered), n=1, cutoff=cutoff)
    return lowered[close[0]] if close else None


class TopologyError(ModelError):
    """The kinematic graph is not a parallel mechanism of serial limbs."""


class ClosureError(ModelError):
    """A loop closure is inconsistent (frames apart at q = 0, bad axis, ...)."""


class MobilityError(ModelError):
    """The number of actuators does not match the mobility of the mechanism."""


class OptionError(PkmError, ValueError):
    """An analysis option (method, rows, motion type, point set) is invalid."""


class CoordinateError(PkmError):
    """Task coordinates given by the user do not match the mechanism."""


class UnreachablePoseError(PkmError):
    """The closure equations could not be satisfied at a requested pose.

    Attributes:
        closure: name of the closure (or pose equation) with the largest residual.
        residual: that residual [m or rad].
    """

    def __init__(self, message: str, closure: str, residual: float):
        self.closure = closure
        self.residual = residual
        super().__init__(message)


class JointLimitError(UnreachablePoseError):
    """The closures hold, but a joint is outside its position limits (URDF ``<limit>``, MJCF ``range``).

    Attributes:
        joint: the joint's name; value, lower, upper [rad or m].
        remedy: how to ignore the limits, the last part of the message; a
            front end words it its own way with :meth:`with_remedy`.
    """

    REMEDY = "pass check_limits=False to ignore the limits"

    def __init__(self, message: str, joint: str, value: float, lower: float, upper: float, remedy: str = REMEDY):
        self.joint, self.value, self.lower, self.upper = joint, value, lower, upper
        self.problem, self.remedy = message, remedy
        super().__init__(f"{message}; {remedy}", closure="", residual=0.0)

    def with_remedy(self, remedy: str) -> JointLimitError:
        """The same error, its remedy worded for another front end (e.g. ``use --no-limits``)."""
        return JointLimitError(self.problem, self.joint, self.value, self.lower, self.upper, remedy)


class ModeChangeError(PkmError):
    """A pose solved from q = 0 lies in another working or assembly mode than the reference configuration's.

    The sign of det(J_pa) differs from the reference's, so the path from the
    reference crosses a singularity; no number is returned for it (a sweep
    flags such cells ``mode-change``).
    """


class ModeChangeWarning(UserWarning):
    """``solve_pose`` from the reference found the pose only in another working or assembly mode: the configuration
    is returned, its dexterity refused (:class:`ModeChangeError`).  Its own class, so that a caller that asks for
    the dexterity next (``pkm-dhj kappa``) can leave the error alone to say it."""


class SingularityError(PkmError):
    """The pose is (numerically) singular; no Jacobian inverse is returned.

    Attributes:
        kind: ``"constraint"``, ``"actuation"``, ``"limb"`` or ``"points"``.
    """

    def __init__(self, message: str, kind: str):
        self.kind = kind
        super().__init__(message)


class SweepFileError(PkmError):
    """A sweep file is missing, unreadable, not a sweep, or was made with another model.

    Attributes:
        path: the file.
    """

    def __init__(self, message: str, path: str | None = None):
        self.path = path
        super().__init__(f"{path}: {message}" if path is not None else message)


class ViewerError(PkmError):
    """The browser viewer could not start or draw (server, port, options)."""


class MixedActuationError(PkmError):
    """Prismatic and revolute actuators mixed: the method of the paper does not apply."""
