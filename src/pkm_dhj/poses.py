"""Batches of poses and of solved poses (the values the pose solver produces)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .batch import Batch
from .kinematics import Placements


@dataclass
class PoseState(Batch):
    """Poses of a batch: joint values, platform placement and pose coordinates.

    ``theta`` (N, ndof) [rad, m]; ``R`` (N, 3, 3) orientation of R0 in R;
    ``p`` (N, 3) [m] position of O'; ``angles`` (N, 3) [rad] in the model's
    orientation convention.
    """

    theta: np.ndarray
    R: np.ndarray
    p: np.ndarray
    angles: np.ndarray

    @property
    def coords(self) -> np.ndarray:
        """The six pose coordinates (N, 6): x, y, z [m] and three angles [rad]."""
        return np.concatenate([self.p, self.angles], axis=1)


@dataclass
class SolveResult(Batch):
    """A batch of solved poses: the poses, their joint placements, residuals and flags.

    ``state`` the poses; ``placements`` the joint placements at them;
    ``residual`` (N,) the largest closure residual [m or rad], ``worst`` (N,)
    the name of the equation holding it, ``converged`` (N,) where it is below
    the tolerance; ``iterations`` the Newton iterations the batch took.
    """

    state: PoseState
    residual: np.ndarray
    worst: np.ndarray
    converged: np.ndarray
    iterations: int
    placements: Placements
    limit_violation: np.ndarray | None = None  # (N,) index of a joint outside its URDF limits, or -1
    flipped: np.ndarray | None = None  # (N,) converged only to a half-turn of an orientation constraint


__all__ = ["PoseState", "SolveResult"]
