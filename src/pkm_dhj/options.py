"""The named choices of the package, as ``Literal`` types (checked by mypy, validated at run time where read)."""

from __future__ import annotations

from typing import Literal

Method = Literal["eq12", "eq14"]  # J_pa by point rows (eq. 12) or the partitioned form (eq. 14)
Independent = Literal["translation", "rotation"]  # eq. 14: the independent coordinates
Derivation = Literal["limbs", "graph"]  # J from the limbs' screw systems (sec. 2) or the loop equations (sec. 7)
Topology = Literal["limbs", "graph"]  # a mechanism of serial limbs, or any other
Mode = Literal["inverse", "forward", "velocity"]  # what a pose system solves for
Orientation = Literal["zxz", "rpy"]  # the platform's orientation angles

__all__ = ["Method", "Independent", "Derivation", "Topology", "Mode", "Orientation"]
