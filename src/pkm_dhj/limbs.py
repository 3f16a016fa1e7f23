"""Serial limbs: the mechanism as chains from the base to the platform (METHOD.md sec. 2).

Where every limb is a serial chain of one-DOF joints from the base to the
platform, ending in a closure (an implicit joint) or carrying the platform in
the tree, with at most one actuator, J comes from the limbs' screw systems
(:mod:`pkm_dhj.jacobian`).  Any other mechanism is analysed as a graph.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .closure import Closure, FrameRef
from .kinematics import FREEFLYER, TreeKinematics


@dataclass(frozen=True)
class Limb:
    """A serial chain from the base to the platform.

    Attributes:
        name: the closure's name, or the platform link's parent chain name.
        dofs: indices of the limb's one-DOF tree joints (base to platform order).
        signs: +1 where a joint is traversed from its parent to its child on the
            way to the platform, -1 where it is traversed backwards.
        closure: the implicit joint at the end of the limb (None for the limb
            that carries the platform in the tree layout).
        actuated: position of the actuated joint in ``dofs`` or None (passive).
        attachment: frame whose origin is the limb's joint centre on the platform: its closure's frame, or the
            origin of its joint next to the platform (below it, or the last one where the limb carries the
            platform in the tree or carries a part of it welded on by a fixed closure).
        mode_basis: (m, n_t) fixed basis, set by the loader at the reference
            configuration, on which the limb's working mode is read (see
            :func:`pkm_dhj.jacobian.limb_mode_matrix`); None until then.
        mode_rows: for the limb that carries the platform, where every task
            coordinate is a position of O' and the limb has as many joints: the
            rows of its twists at O' that are the task coordinates' rates (its
            working mode is read on that square Jacobian); None otherwise.
    """

    name: str
    dofs: tuple[int, ...]
    signs: tuple[int, ...]
    closure: Closure | None
    actuated: int | None
    attachment: FrameRef | None
    mode_basis: np.ndarray | None = field(default=None, compare=False, repr=False)
    mode_rows: tuple[int, ...] | None = field(default=None, compare=False, repr=False)

    @property
    def connectivity(self) -> int:
        """Number of one-DOF joints n_i, implicit closure joints included."""
        return len(self.dofs) + (self.closure.n_permissions if self.closure else 0)


class NotSerial(Exception):
    """The mechanism is not a set of serial limbs: it is analysed as a graph (METHOD.md sec. 7)."""


def serial_limbs(
    model: pin.Model, kin: TreeKinematics, platform: FrameRef, closures: list[Closure], actuated: dict[int, int]
) -> list[Limb]:
    """The mechanism as serial limbs from the base to the platform, each with at most one actuator.

    Raises :class:`NotSerial` (saying why) when it is not such a mechanism; it is then analysed as a
    graph (:mod:`pkm_dhj.graph`).
    """
    supports = [list(model.supports[j]) for j in range(model.njoints)]
    jP = platform.joint
    platform_chain = set(supports[jP]) - {0}

    def movable(joints):
        return [j for j in joints if j != 0 and kin.kind[j] != FREEFLYER]

    limbs: list[tuple[str, list[int], list[int], Closure | None, FrameRef | None]] = []
    tree_chain = movable(supports[jP])
    if tree_chain:
        last = tree_chain[-1]
        att = FrameRef(model.names[last], last, np.eye(3), np.zeros(3))
        limbs.append(
            (f"{model.names[tree_chain[0]]}..{model.names[last]}", tree_chain, [1] * len(tree_chain), None, att)
        )
    for c in closures:
        in1, in2 = jP in supports[c.frame1.joint], jP in supports[c.frame2.joint]
        if in1 == in2:
            where = "both on" if in1 else "both off"
            raise NotSerial(
                f"closure '{c.name}': frames '{c.frame1.name}' and '{c.frame2.name}' are {where} the "
                "platform side (a loop that does not run from the base to the platform)"
            )
        ground, plat = (c.frame2, c.frame1) if in1 else (c.frame1, c.frame2)
        ground_chain = supports[ground.joint]
        shared = [j for j in ground_chain if j in platform_chain]
        if shared:
            raise NotSerial(
                f"closure '{c.name}': the limb through '{ground.name}' shares joint "
                f"'{model.names[shared[-1]]}' with the limb carrying the platform"
            )
        down = [j for j in supports[plat.joint] if j not in supports[jP]]
        joints = movable(ground_chain) + movable(reversed(down))
        signs = [1] * len(movable(ground_chain)) + [-1] * len(movable(down))
        # the limb meets the platform at the first joint below the platform, or at the closure frame; through a
        # weld (a fixed closure: a part of the platform carried by the limb) at the limb's last joint
        first_below = next(iter(movable(down)), None)
        last_up = (movable(ground_chain) or [None])[-1]
        if first_below is not None:
            att = FrameRef(model.names[first_below], first_below, np.eye(3), np.zeros(3))
        elif c.n_permissions == 0 and last_up is not None:
            att = FrameRef(model.names[last_up], last_up, np.eye(3), np.zeros(3))
        else:
            att = plat
        limbs.append((c.name, joints, signs, c, att))
    owner: dict[int, str] = {}
    for name, joints, *_ in limbs:
        for j in joints:
            if j in owner:
                raise NotSerial(f"joint '{model.names[j]}' belongs to limbs '{owner[j]}' and '{name}'")
            owner[j] = name
    for j in kin.joint_of_dof:
        if j not in owner:
            raise NotSerial(f"joint '{model.names[j]}' lies on no serial path from the base to the platform")
    out = []
    declared = set(actuated.values())
    for name, joints, signs, closure, attachment in limbs:
        dofs = [kin.dof_of_joint[j] for j in joints]
        act = [k for k, d in enumerate(dofs) if d in declared]
        if len(act) > 1:
            names = [kin.dof_names[dofs[k]] for k in act]
            raise NotSerial(f"limb '{name}' has more than one actuated joint: {names}")
        limb = Limb(name, tuple(dofs), tuple(signs), closure, act[0] if act else None, attachment)
        if limb.connectivity > 6:
            raise NotSerial(f"limb '{name}' has {limb.connectivity} one-DOF joints (closure included)")
        out.append(limb)
    return out


__all__ = ["Limb", "NotSerial", "serial_limbs"]
