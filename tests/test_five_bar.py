"""Planar 2-DOF mechanisms written here as a user would: a five-bar, and a five-bar driven through a four-bar.

Five-bar: base joints A1 = (-d/2, 0, 0) and A2 = (d/2, 0, 0) (axes z,
actuated), proximal links l1 to the elbows B1, B2, distal links l2 meeting at
the end point P.  The "platform" is distal link 1 (tree layout, O' = P);
distal link 2 closes on it with a revolute closure at P.  Both limbs are
serial chains to the platform, so the limb and graph derivations must agree.

Geared five-bar: limb 1's proximal link is no longer driven at A1 but through
a four-bar inside the limb: an actuated crank at O_c drives a coupler whose end
closes (revolute) on the proximal link at Q.  The actuated crank is then on no
serial path to the platform: a loop inside a limb, the graph path only.

Oracle, the classical five-bar velocity equations: for each limb
``(P - B_i) . v_P = (P - B_i) . (z x (B_i - A_i)) thetadot_i``, i.e.
``J_x v_P = J_q thetadot``.  With the rows $0,10 $0,20 (the velocity of P along
the platform's own x0, y0), ``J_pa^-1 = R^T J_x^-1 J_q`` (2 x 2, R the platform's
rotation in the plane), so kappa(J_pa) = cond(J_x^-1 J_q).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import pkm_dhj

D, L1, L2 = 0.20, 0.25, 0.30  # base joint distance, proximal and distal links [m]


def _reference() -> tuple[np.ndarray, list[np.ndarray], np.ndarray]:
    """Base joints, elbows (out) and end point of the reference pose P = (0, 0.35)."""
    A = [np.array([-D / 2, 0.0, 0.0]), np.array([D / 2, 0.0, 0.0])]
    P = np.array([0.0, 0.35, 0.0])
    B = [_elbow(A[0], P, -1), _elbow(A[1], P, +1)]
    return A, B, P


def _elbow(A: np.ndarray, P: np.ndarray, side: int) -> np.ndarray:
    """Elbow of a limb from A to P (circle intersection), on the outer side."""
    d = np.linalg.norm(P - A)
    a = (L1**2 - L2**2 + d**2) / (2 * d)
    h = math.sqrt(L1**2 - a**2)
    u = (P - A) / d
    n = np.array([-u[1], u[0], 0.0])
    return A + a * u - side * h * n


def _urdf() -> str:
    A, B, P = _reference()

    def vec(v):
        return " ".join(f"{x:.15g}" for x in v)

    return f"""<?xml version="1.0"?>
<robot name="five_bar" xmlns:pkm="urn:pkm-dhj:1">
  <link name="base"/>
  <joint name="A1" type="revolute"><parent link="base"/><child link="proximal1"/>
    <origin xyz="{vec(A[0])}"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="proximal1"/>
  <joint name="B1" type="revolute"><parent link="proximal1"/><child link="distal1"/>
    <origin xyz="{vec(B[0] - A[0])}"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="distal1"/>
  <joint name="P_frame" type="fixed"><parent link="distal1"/><child link="end"/><origin xyz="{vec(P - B[0])}"/></joint>
  <link name="end"/>
  <joint name="A2" type="revolute"><parent link="base"/><child link="proximal2"/>
    <origin xyz="{vec(A[1])}"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="proximal2"/>
  <joint name="B2" type="revolute"><parent link="proximal2"/><child link="distal2"/>
    <origin xyz="{vec(B[1] - A[1])}"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="distal2"/>
  <joint name="tip2" type="fixed"><parent link="distal2"/><child link="tip2"/><origin xyz="{vec(P - B[1])}"/></joint>
  <link name="tip2"/>
  <pkm:closure name="P" type="revolute" frame1="tip2" frame2="end" axis="0 0 1"/>
  <pkm:actuated joint="A1"/><pkm:actuated joint="A2"/>
  <pkm:platform link="distal1" reference="end"/>
  <pkm:task coordinates="x y" orientation="rpy"/>
  <pkm:jacobian rows="$0,10 $0,20"/>
</robot>
"""


def _oracle_parts(x: float, y: float):
    A, _, _ = _reference()
    P = np.array([x, y, 0.0])
    B = [_elbow(A[0], P, -1), _elbow(A[1], P, +1)]
    J_x = np.array([(P - B[i])[:2] for i in range(2)])
    z = np.array([0.0, 0.0, 1.0])
    J_q = np.diag([(P - B[i]) @ np.cross(z, B[i] - A[i]) for i in range(2)])
    return A, B, J_x, J_q


def _oracle(x: float, y: float) -> tuple[float, np.ndarray]:
    """kappa of J_x^-1 J_q at P = (x, y), elbows out, and the actuator angles [rad] from the reference."""
    A, B_ref, P_ref = _reference()
    P = np.array([x, y, 0.0])
    B = [_elbow(A[0], P, -1), _elbow(A[1], P, +1)]
    J_x = np.array([(P - B[i])[:2] for i in range(2)])
    z = np.array([0.0, 0.0, 1.0])
    J_q = np.diag([(P - B[i]) @ np.cross(z, B[i] - A[i]) for i in range(2)])
    angles = np.array([math.atan2(*(B[i] - A[i])[[1, 0]]) - math.atan2(*(B_ref[i] - A[i])[[1, 0]]) for i in range(2)])
    return float(np.linalg.cond(np.linalg.solve(J_x, J_q))), angles


@pytest.fixture(scope="module")
def five_bar():
    return pkm_dhj.loads(_urdf(), source="five_bar.urdf")


def test_five_bar_is_a_two_dof_mechanism(five_bar):
    assert five_bar.mobility == 2 and five_bar.idle == 0
    assert five_bar.task == ("x", "y")


def test_five_bar_against_the_classical_velocity_equations(five_bar):
    rng = np.random.default_rng(55)
    for _ in range(50):
        x, y = rng.uniform(-0.08, 0.08), rng.uniform(0.28, 0.42)
        conf = pkm_dhj.solve_pose(five_bar, x=x, y=y)
        kappa, angles = _oracle(x, y)
        assert conf.dexterity().kappa == pytest.approx(kappa, rel=1e-9), (x, y)
        got = np.array([conf.actuators["A1"], conf.actuators["A2"]])
        assert np.abs((got - angles + math.pi) % (2 * math.pi) - math.pi).max() < 1e-9


def test_five_bar_limb_and_graph_derivations_agree(five_bar):
    assert five_bar.topology == "limbs"
    conf = pkm_dhj.solve_pose(five_bar, x=0.03, y=0.31)
    limbs, graph = conf.dexterity(derivation="limbs"), conf.dexterity(derivation="graph")
    assert graph.kappa == pytest.approx(limbs.kappa, rel=1e-12)
    assert np.abs(graph.J_pa - limbs.J_pa).max() < 1e-12 * np.abs(limbs.J_pa).max()


# ---------------------------------------------------------------------------
# the five-bar driven through a four-bar inside limb 1
# ---------------------------------------------------------------------------

CRANK_PIVOT = np.array([-D / 2 - 0.15, 0.0, 0.0])  # O_c [m]
CRANK = 0.08  # crank length [m]


def _four_bar_reference() -> tuple[np.ndarray, np.ndarray, float]:
    """Crank tip K and rocker point Q at the reference, and the coupler length."""
    A, B, _ = _reference()
    Q = A[0] + 0.5 * (B[0] - A[0])
    K = CRANK_PIVOT + CRANK * np.array([0.0, 1.0, 0.0])
    return K, Q, float(np.linalg.norm(Q - K))


def _crank_tip(Q: np.ndarray, coupler: float) -> np.ndarray:
    """Crank tip: circle (O_c, crank) meets circle (Q, coupler), on the reference branch."""
    K_ref, Q_ref, _ = _four_bar_reference()
    side = np.sign(np.cross(Q_ref - CRANK_PIVOT, K_ref - CRANK_PIVOT)[2])
    d = np.linalg.norm(Q - CRANK_PIVOT)
    a = (CRANK**2 - coupler**2 + d**2) / (2 * d)
    h = math.sqrt(CRANK**2 - a**2)
    u = (Q - CRANK_PIVOT) / d
    n = np.array([-u[1], u[0], 0.0])
    for sign in (1, -1):
        K = CRANK_PIVOT + a * u + sign * h * n
        if np.sign(np.cross(Q - CRANK_PIVOT, K - CRANK_PIVOT)[2]) == side:
            return K
    raise AssertionError("no crank branch")


def _geared_urdf() -> str:
    text = _urdf().replace('<pkm:actuated joint="A1"/>', '<pkm:actuated joint="crank"/>')
    A, B, _ = _reference()
    K, Q, _ = _four_bar_reference()

    def vec(v):
        return " ".join(f"{x:.15g}" for x in v)

    four_bar = f"""
  <joint name="crank" type="revolute"><parent link="base"/><child link="crank"/>
    <origin xyz="{vec(CRANK_PIVOT)}"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="crank"/>
  <joint name="coupler" type="revolute"><parent link="crank"/><child link="coupler"/>
    <origin xyz="{vec(K - CRANK_PIVOT)}"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="coupler"/>
  <joint name="coupler_end" type="fixed"><parent link="coupler"/><child link="coupler_end"/>
    <origin xyz="{vec(Q - K)}"/></joint>
  <link name="coupler_end"/>
  <joint name="rocker_Q" type="fixed"><parent link="proximal1"/><child link="rocker_Q"/>
    <origin xyz="{vec(Q - A[0])}"/></joint>
  <link name="rocker_Q"/>
  <pkm:closure name="Q" type="revolute" frame1="coupler_end" frame2="rocker_Q" axis="0 0 1"/>
"""
    return text.replace("  <pkm:closure", four_bar + "  <pkm:closure", 1)


def _geared_oracle(x: float, y: float) -> tuple[float, float]:
    """kappa and the crank angle [rad] from the reference: J_x v_P = J_q diag(ratio, 1) [crank rate, A2 rate]."""
    A, B, J_x, J_q = _oracle_parts(x, y)
    _, _, coupler = _four_bar_reference()
    Q = A[0] + 0.5 * (B[0] - A[0])
    K = _crank_tip(Q, coupler)
    z = np.array([0.0, 0.0, 1.0])
    ratio = ((Q - K) @ np.cross(z, K - CRANK_PIVOT)) / ((Q - K) @ np.cross(z, Q - A[0]))  # rocker rate per crank rate
    K_ref, _, _ = _four_bar_reference()
    angle = math.atan2(*(K - CRANK_PIVOT)[[1, 0]]) - math.atan2(*(K_ref - CRANK_PIVOT)[[1, 0]])
    return float(np.linalg.cond(np.linalg.solve(J_x, J_q @ np.diag([ratio, 1.0])))), angle


def test_four_bar_inside_a_limb():
    mech = pkm_dhj.loads(_geared_urdf(), source="geared_five_bar.urdf")
    assert mech.topology == "graph" and mech.mobility == 2 and mech.idle == 0
    assert "closure 'Q'" in mech.topology_note and "does not run from the base to the platform" in mech.topology_note
    rng = np.random.default_rng(56)
    for _ in range(50):
        x, y = rng.uniform(-0.06, 0.06), rng.uniform(0.3, 0.4)
        conf = pkm_dhj.solve_pose(mech, x=x, y=y)
        kappa, angle = _geared_oracle(x, y)
        assert conf.dexterity().kappa == pytest.approx(kappa, rel=1e-9), (x, y)
        assert abs((conf.actuators["crank"] - angle + math.pi) % (2 * math.pi) - math.pi) < 1e-9


def test_working_mode_is_the_elbows_side(five_bar):
    """The working mode is read where the elbows bend: poses whose elbows are on the reference's sides are ok
    however far the elbows turn (the platform limb's screws, read in platform axes, changed sign where elbow 1
    had turned a right angle from the reference: (0.2, 0.46) and (0, 0.54) were refused as mode changes), and a
    sweep's ok cells are all in the reference mode (elbows out: the classical oracle's joints and kappa; cells
    reached with elbow 1 in were reported ok)."""
    from pkm_dhj.errors import ModeChangeError
    from pkm_dhj.workspace import sweep

    for x, y in [(0.2, 0.40), (0.2, 0.455), (0.2, 0.46), (0.0, 0.54), (-0.2, 0.46)]:
        kappa, angles = _oracle(x, y)
        conf = pkm_dhj.solve_pose(five_bar, x=x, y=y)
        assert conf.dexterity().kappa == pytest.approx(kappa, rel=1e-9), (x, y)
    # continuation from the reference ends with elbow 1 in: the solve says so, and returns the configuration
    with pytest.warns(UserWarning, match="another working or assembly mode.*dexterity is refused"):
        elbow_in = pkm_dhj.solve_pose(five_bar, x=-0.06, y=-0.04)
    with pytest.raises(ModeChangeError):
        elbow_in.dexterity()
    ds = sweep(five_bar, ["x=-300mm:300mm:25", "y=-100mm:600mm:29"], progress=False)
    status = ds["status"].values
    ok = np.argwhere(status == 0)
    from pkm_dhj.analysis import STATUS

    assert len(ok) > 200 and (status == STATUS.index("mode-change")).any()  # (some cells change mode)
    names = list(ds["joint"].values)
    actuated = [names.index("A1"), names.index("A2")]
    A, _, _ = _reference()
    checked = 0
    for i, j in ok:
        x, y = float(ds["x"].values[i]), float(ds["y"].values[j])
        reach = [np.linalg.norm(np.array([x, y, 0.0]) - a) for a in A]
        if not all(L2 - L1 + 1e-9 < d < L1 + L2 - 1e-9 for d in reach):
            continue  # (a grid point on a fold or a stretch of a limb: singular, no elbow side)
        checked += 1
        kappa, angles = _oracle(x, y)
        got = ds["joints"].values[i, j][actuated]
        assert np.abs((got - angles + math.pi) % (2 * math.pi) - math.pi).max() < 1e-6, (x, y, got, angles)
        assert float(ds["kappa"].values[i, j]) == pytest.approx(kappa, rel=1e-6), (x, y)
    assert checked > 200


@pytest.mark.parametrize("which", ["compiled", "numpy"])
def test_a_folded_platform_limb_is_a_singular_limb(five_bar, which):
    """Limb 1 carries the platform: folded (|P - A1| = l2 - l1) or stretched out (l1 + l2) it cannot move P
    along every task coordinate, a serial singularity: ``singular-limb``, not a finite kappa (its joint screws,
    two parallel axes, stay independent, so the screw rank test alone gave kappa 1e5-1e6 there)."""
    from contextlib import nullcontext

    from pkm_dhj import compiled
    from pkm_dhj.errors import SingularityError

    A, _, _ = _reference()
    with compiled.disabled() if which == "numpy" else nullcontext():
        for d, angle in [(L2 - L1, 90.0), (L2 - L1, 60.0), (L1 + L2, 70.0)]:
            x, y = A[0][0] + d * math.cos(math.radians(angle)), d * math.sin(math.radians(angle))
            conf = pkm_dhj.solve_pose(five_bar, x=x, y=y)
            with pytest.raises(SingularityError, match="limb") as info:
                conf.dexterity()
            assert info.value.kind == "limb", (x, y)
            near = d + (1e-3 if d < L1 else -1e-3)  # a millimetre inside the workspace: regular, the oracle's
            x, y = A[0][0] + near * math.cos(math.radians(angle)), near * math.sin(math.radians(angle))
            kappa, _ = _oracle(x, y)
            assert pkm_dhj.solve_pose(five_bar, x=x, y=y).dexterity().kappa == pytest.approx(kappa, rel=1e-9)


def test_kappa_of_a_pose_in_another_mode_says_so_once(tmp_path, capsys):
    """``pkm-dhj kappa`` at a pose continuation reaches with elbow 1 in: one line, the error (status 2), not the
    solve's warning before it saying the same; ``solve`` keeps the warning (it prints the joints found)."""
    from pkm_dhj.cli import main

    path = tmp_path / "five_bar.urdf"
    path.write_text(_urdf())
    assert main(["kappa", str(path), "--pose", "x=-60mm", "y=-40mm"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pkm-dhj: error: ") and "another working" in lines[0], lines
    assert main(["solve", str(path), "--pose", "x=-60mm", "y=-40mm"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("pkm-dhj: warning: ") and "dexterity is refused (ModeChangeError)" in err
    with pytest.warns(pkm_dhj.ModeChangeWarning):
        pkm_dhj.solve_pose(pkm_dhj.load(path), x=-0.06, y=-0.04)
