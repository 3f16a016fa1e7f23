"""Forward kinematics of a Pinocchio tree, batched over poses.

Pinocchio parses the URDF and holds the model (joint placements, axes, frames);
this module evaluates the same tree for many configurations at once with
stacked numpy arrays, which is what makes workspace sweeps fast.  Its results
are checked against ``pinocchio.forwardKinematics`` when a mechanism is loaded
and in the tests.

Joint variables: every one-DOF joint (revolute, continuous, prismatic) has one
value ``theta`` [rad or m], in Pinocchio's velocity order.  A free-flyer joint
(the platform of the floating layout) is not a variable here: its placement is
set from the platform pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .batch import Batch
from .rotations import skew

REVOLUTE, PRISMATIC, FREEFLYER = "revolute", "prismatic", "freeflyer"


def joint_kind_and_axis(model: pin.Model, data: pin.Data, j: int) -> tuple[str, np.ndarray | None]:
    """Classify Pinocchio joint ``j``: (kind, unit axis in the joint frame).

    One-DOF joints are read from their motion subspace (``data`` after forward
    kinematics), so any axis of revolute, continuous and prismatic joints works.
    """
    joint = model.joints[j]
    if joint.shortname() == "JointModelFreeFlyer":
        return FREEFLYER, None
    if joint.nv != 1:
        raise ValueError(f"joint '{model.names[j]}' ({joint.shortname()}) has {joint.nv} degrees of freedom")
    S = np.asarray(data.joints[j].S, float).reshape(6)
    linear, angular = S[:3], S[3:]
    if np.linalg.norm(angular) > 1e-12 and np.linalg.norm(linear) < 1e-12:
        return REVOLUTE, angular / np.linalg.norm(angular)
    if np.linalg.norm(linear) > 1e-12 and np.linalg.norm(angular) < 1e-12:
        return PRISMATIC, linear / np.linalg.norm(linear)
    raise ValueError(f"joint '{model.names[j]}' ({joint.shortname()}) is neither revolute nor prismatic")


@dataclass
class Placements(Batch):
    """World placements of every Pinocchio joint for N poses.

    ``R[:, j]`` (N, J, 3, 3) and ``p[:, j]`` (N, J, 3) [m] are the orientation and
    origin of joint frame ``j`` (index 0: the universe).  ``axis[:, j]`` is the
    unit joint axis in world axes (zero for joints without one).  ``frames``,
    when set, holds the world placements of the two frames of every closure
    equation, ``((R1, p1), (R2, p2))`` each (N, 3, 3), (N, 3), as the pose
    solver evaluated them (so its Jacobian need not recompute them).
    """

    R: np.ndarray
    p: np.ndarray
    axis: np.ndarray
    frames: tuple | None = None


class TreeKinematics:
    """Batched forward kinematics of a ``pinocchio.Model``."""

    def __init__(self, model: pin.Model):
        self.model = model
        self.njoints = model.njoints
        self.kind: list[str | None] = [None]
        self.local_axis: list[np.ndarray | None] = [None]
        self.dof_of_joint: list[int] = [-1]
        self.joint_of_dof: list[int] = []
        self.freeflyer: int | None = None
        data = model.createData()
        pin.forwardKinematics(model, data, pin.neutral(model))
        for j in range(1, model.njoints):
            kind, axis = joint_kind_and_axis(model, data, j)
            self.kind.append(kind)
            self.local_axis.append(axis)
            if kind == FREEFLYER:
                if self.freeflyer is not None:
                    raise ValueError(
                        f"more than one floating joint ('{model.names[self.freeflyer]}' and '{model.names[j]}')"
                    )
                self.freeflyer = j
                self.dof_of_joint.append(-1)
            else:
                self.dof_of_joint.append(len(self.joint_of_dof))
                self.joint_of_dof.append(j)
        self.ndof = len(self.joint_of_dof)
        self.parent = [int(p) for p in model.parents]
        self.R_place = [np.asarray(model.jointPlacements[j].rotation).copy() for j in range(model.njoints)]
        self.p_place = [np.asarray(model.jointPlacements[j].translation).copy() for j in range(model.njoints)]
        self.K = [None if a is None else skew(a) for a in self.local_axis]
        self.K2 = [None if k is None else k @ k for k in self.K]
        self.place_identity = [bool(np.allclose(Rp, np.eye(3), rtol=0, atol=0)) for Rp in self.R_place]
        self.RK = [None if k is None else Rp @ k for Rp, k in zip(self.R_place, self.K)]
        self.RK2 = [None if k is None else Rp @ k for Rp, k in zip(self.R_place, self.K2)]
        self.dof_names = [model.names[j] for j in self.joint_of_dof]
        self.dof_kind: list[str] = [str(self.kind[j]) for j in self.joint_of_dof]

    def forward(
        self,
        theta: np.ndarray,
        freeflyer_R: np.ndarray | None = None,
        freeflyer_p: np.ndarray | None = None,
    ) -> Placements:
        """World placements of all joints.

        Args:
            theta: joint values (N, ndof) [rad or m].
            freeflyer_R, freeflyer_p: world placement of the free-flyer joint
                frame (N, 3, 3), (N, 3), when the model has one.
        """
        n = theta.shape[0]
        J = self.njoints
        R = np.empty((n, J, 3, 3))
        p = np.empty((n, J, 3))
        axis = np.zeros((n, J, 3))
        R[:, 0] = np.eye(3)
        p[:, 0] = 0.0
        for j in range(1, J):
            parent = self.parent[j]
            kind = self.kind[j]
            if kind == FREEFLYER:
                R[:, j] = freeflyer_R
                p[:, j] = freeflyer_p
                continue
            value = theta[:, self.dof_of_joint[j]]
            local_axis = self.local_axis[j]
            assert local_axis is not None  # every joint but the free-flyer has an axis
            if parent == 0:  # the joint frame at theta = 0 is fixed in the world
                Rp, K, K2 = self.R_place[j], self.RK[j], self.RK2[j]
                origin, axis_world = self.p_place[j], self.R_place[j] @ local_axis
            else:
                Rpar = R[:, parent]
                Rp = Rpar if self.place_identity[j] else Rpar @ self.R_place[j]
                origin = (
                    p[:, parent] + np.einsum("nij,j->ni", Rpar, self.p_place[j])
                    if self.p_place[j].any()
                    else p[:, parent]
                )
                axis_world = np.einsum("nij,j->ni", Rp, local_axis)
            axis[:, j] = axis_world
            if kind == REVOLUTE:
                s = np.sin(value)[:, None, None]
                c = np.cos(value)[:, None, None]
                if parent == 0:
                    R[:, j] = Rp + s * K + (1.0 - c) * K2
                else:
                    R[:, j] = Rp + Rp @ (s * self.K[j] + (1.0 - c) * self.K2[j])
                p[:, j] = origin
            else:
                R[:, j] = Rp
                p[:, j] = origin + value[:, None] * axis_world
        return Placements(R, p, axis)

    def reference(self) -> Placements:
        """Placements at q = 0 (one pose), the free-flyer at its URDF placement."""
        theta = np.zeros((1, self.ndof))
        if self.freeflyer is None:
            return self.forward(theta)
        j = self.freeflyer
        return self.forward(theta, np.asarray(self.R_place[j])[None], self.p_place[j][None])

    def pin_configuration(self, theta: np.ndarray, freeflyer_q: np.ndarray | None = None) -> np.ndarray:
        """Pinocchio configuration vector ``q`` of one pose (theta (ndof,))."""
        q = pin.neutral(self.model)
        for d, j in enumerate(self.joint_of_dof):
            jm = self.model.joints[j]
            if jm.nq == 1:
                q[jm.idx_q] = theta[d]
            else:  # continuous joint stored as (cos, sin)
                q[jm.idx_q] = np.cos(theta[d])
                q[jm.idx_q + 1] = np.sin(theta[d])
        if self.freeflyer is not None and freeflyer_q is not None:
            jm = self.model.joints[self.freeflyer]
            q[jm.idx_q : jm.idx_q + 7] = freeflyer_q
        return q
