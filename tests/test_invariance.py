"""What J_pa must not depend on, and what the raw Jacobian does depend on.

(a) the representatives of the actuation and constraint wrenches (METHOD.md sec. 4);
(b) the unit of length (sec. 5);
(c) eq. 12 with the rows of O' against eq. 14 on the Tricept (sec. 3);
(d) the systematic rule picks $1,20 $2,20 $3,20 for the 3-RPS at its home pose;
(e) the motion-type table (every 2-6 DOF motion type): full rank and near-best
    conditioning for every entry, and the spellings `canonical_motion` accepts.

Eq. 12 and the systematic rule are re-implemented here from METHOD.md, with the
point rows of the conftest oracle, as independent checks of the package.
"""

from __future__ import annotations

import itertools
import math
import re
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

import pkm_dhj
from pkm_dhj.homogeneous import MOTION_ROWS, MOTION_TWISTS, best_rows, candidate_wrenches, canonical_motion

NAMESPACE = "urn:pkm-dhj:1"
MODELS = Path(__file__).resolve().parent.parent / "models"
CANDIDATES = ("$0,10", "$0,20", "$0,30", "$1,10", "$1,20", "$2,10", "$2,20", "$3,10", "$3,20", "$4,10", "$4,20")
PAPER_BETA = tuple(11 * math.pi / 6 - (i - 1) * 2 * math.pi / 3 for i in (1, 2, 3))
TRICEPT_ROWS_O = ("$0,10", "$0,20", "$0,30")

POSES = {
    "3rps": [
        dict(z=0.6364, theta=0.349, psi=0.524),
        dict(z=0.55, theta=0.6, psi=2.0),
        dict(z=0.72, theta=0.1, psi=4.5),
    ],
    "tricept": [dict(x=0.3, y=-0.2, z=1.1), dict(x=-0.45, y=0.1, z=1.0), dict(x=0.05, y=0.4, z=1.18)],
}
POSES["3rps_tree"] = POSES["3rps"]


def block_rotation(R: np.ndarray) -> np.ndarray:
    """``Ad^T = [[R^T, 0], [0, R^T]]``: twist in world axes -> platform axes (eq. 10)."""
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = R.T
    return out


def eq12(J: np.ndarray, J_a: np.ndarray, rows_R0: np.ndarray, R: np.ndarray) -> np.ndarray:
    """``J_pa = [J_pa0 Ad^T (J^T J)^-1 J_a^T]^-1`` (eq. 12)."""
    twist_per_rate = np.linalg.solve(J.T @ J, J_a.T)  # (6, f): $t = (J^T J)^-1 J_a^T qdot_a
    return np.linalg.inv(rows_R0 @ block_rotation(R) @ twist_per_rate)


def eq14(J_a: np.ndarray, J_c: np.ndarray) -> np.ndarray:
    """``J_pa = J_vv - J_vw J_ww^-1 J_wv`` (eq. 14, translations independent)."""
    return J_a[:, :3] - J_a[:, 3:] @ np.linalg.solve(J_c[:, 3:], J_c[:, :3])


def dexterity_options(model: str) -> dict:
    # the Tricept defaults to eq. 14; (a) needs eq. 12 there too
    return {"method": "eq12", "rows": TRICEPT_ROWS_O} if model == "tricept" else {}


def case_ids(cases):
    return [f"{model}-{k}" for model, k in cases]


CASES = [(model, k) for model in ("3rps", "3rps_tree", "tricept") for k in range(3)]


# ---------------------------------------------------------------------------
# (a) basis invariance
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(("model", "k"), CASES, ids=case_ids(CASES))
def test_eq12_matches_independent_implementation(mechanisms, oracle, model, k):
    mech = mechanisms[model]
    conf = pkm_dhj.solve_pose(mech, **POSES[model][k])
    d = conf.dexterity(**dexterity_options(model))
    gj = conf.generalized_jacobian()
    rows = oracle.point_rows(d.rows, d.spec.p, d.spec.beta)
    mine = eq12(gj.J[0], gj.J_a[0], rows, conf.R_world_platform)
    np.testing.assert_allclose(d.J_pa, mine, rtol=0, atol=1e-9 * np.abs(mine).max())


@pytest.mark.parametrize(("model", "k"), CASES, ids=case_ids(CASES))
def test_jpa_independent_of_wrench_representatives(mechanisms, oracle, model, k):
    """Add constraint wrenches to the actuation rows, re-mix and rescale the constraint rows: same J_pa."""
    mech = mechanisms[model]
    conf = pkm_dhj.solve_pose(mech, **POSES[model][k])
    d = conf.dexterity(**dexterity_options(model))
    gj = conf.generalized_jacobian()
    J_a, J_c = gj.J_a[0], gj.J_c[0]
    R = conf.R_world_platform
    rows = oracle.point_rows(d.rows, d.spec.p, d.spec.beta)
    rng = np.random.default_rng(100 + k)

    # 1. each actuation row plus a combination of its own limb's constraint wrenches Wc
    J_a_own = J_a.copy()
    for limb, bases in zip(mech.limbs, gj.limbs, strict=True):
        if limb.actuated is None:
            continue
        row = mech.actuators.index(limb.dofs[limb.actuated])
        Wc, Ta = bases.Wc[0], bases.Ta[0]
        np.testing.assert_allclose(J_a[row], bases.Wa[0], atol=1e-12)
        J_a_own[row] = J_a[row] + Wc @ rng.uniform(-5.0, 5.0, Wc.shape[1])
        # the normalisation is untouched: unit work on the actuated joint, none on the others
        work = J_a_own[row] @ Ta
        expected = np.zeros(Ta.shape[1])
        expected[limb.actuated] = 1.0
        np.testing.assert_allclose(work, expected, atol=1e-9)
    # 2. each actuation row plus any combination of all constraint rows
    J_a_any = J_a + rng.uniform(-5.0, 5.0, (J_a.shape[0], J_c.shape[0])) @ J_c
    # 3. constraint rows rescaled, and re-mixed by a random invertible matrix
    J_c_scaled = np.diag(rng.uniform(0.01, 100.0, J_c.shape[0])) @ J_c
    mix = rng.normal(size=(J_c.shape[0], J_c.shape[0])) + 3 * np.eye(J_c.shape[0])
    J_c_mixed = mix @ J_c

    assert np.abs(J_a_any - J_a).max() > 0.1  # the test changes J for real
    if model != "tricept":  # Tricept: the actuated UPS limbs have no constraint wrenches of their own
        assert np.abs(J_a_own - J_a).max() > 0.1
    for label, A, C in [
        ("own-limb Wc added", J_a_own, J_c),
        ("any Wc added", J_a_any, J_c),
        ("J_c rescaled", J_a, J_c_scaled),
        ("J_c mixed", J_a, J_c_mixed),
        ("all at once", J_a_any, J_c_mixed),
    ]:
        J_pa = eq12(np.vstack([A, C]), A, rows, R)
        np.testing.assert_allclose(J_pa, d.J_pa, rtol=0, atol=1e-8 * np.abs(d.J_pa).max(), err_msg=label)
        if model == "tricept":  # and eq. 14, with the same modified J
            J_pa14 = conf.dexterity().J_pa
            np.testing.assert_allclose(eq14(A, C), J_pa14, rtol=0, atol=1e-8 * np.abs(J_pa14).max(), err_msg=label)


# ---------------------------------------------------------------------------
# (b) unit of length
# ---------------------------------------------------------------------------


def _scale_numbers(text: str, factor: float) -> str:
    return " ".join(repr(float(v) * factor) for v in text.split())


def rescale_model(xml: str, factor: float) -> str:
    """Every length of a model multiplied by ``factor`` (origins, geometry, slider limits, point radius)."""
    root = etree.fromstring(xml.encode())
    for el in root.iter("origin"):
        if el.get("xyz") is not None:
            el.set("xyz", _scale_numbers(el.get("xyz"), factor))
    for tag, attrs in (("cylinder", ("radius", "length")), ("sphere", ("radius",)), ("box", ("size",))):
        for el in root.iter(tag):
            for attr in attrs:
                el.set(attr, _scale_numbers(el.get(attr), factor))
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if joint.get("type") == "prismatic" and limit is not None:
            for attr in ("lower", "upper"):
                limit.set(attr, _scale_numbers(limit.get(attr), factor))
    for el in root.iter(f"{{{NAMESPACE}}}jacobian"):
        if el.get("radius") is not None:
            el.set("radius", _scale_numbers(el.get("radius"), factor))
    return etree.tostring(root, encoding="unicode")


LENGTHS = {"x", "y", "z"}
SCALE_CASES = [("3rps", 0), ("3rps", 1), ("3rps_tree", 2), ("tricept", 0), ("tricept", 1), ("3rps_radius", 1)]


@pytest.mark.filterwarnings("ignore:.* m across:UserWarning")  # (a model in mm read as metres: on purpose)
@pytest.mark.parametrize(("model", "k"), SCALE_CASES, ids=case_ids(SCALE_CASES))
def test_metres_to_millimetres(model_text, model, k):
    text = model_text(model.removesuffix("_radius"))
    if model == "3rps_radius":  # an explicit point-set radius must be rescaled with the model
        old = '<pkm:jacobian method="eq12" motion="1T2R"/>'
        assert old in text
        text = text.replace(old, '<pkm:jacobian method="eq12" motion="1T2R" radius="0.2"/>')
    text_mm = rescale_model(text, 1000.0)
    assert text_mm.count("<origin") == text.count("<origin")
    mech_m = pkm_dhj.loads(text, source=f"{model}_m")
    mech_mm = pkm_dhj.loads(text_mm, source=f"{model}_mm")
    task = POSES[model.removesuffix("_radius")][k]
    conf_m = pkm_dhj.solve_pose(mech_m, **task)
    conf_mm = pkm_dhj.solve_pose(mech_mm, **{c: v * 1000.0 if c in LENGTHS else v for c, v in task.items()})
    np.testing.assert_allclose(conf_mm.p_world_Oprime, 1000.0 * conf_m.p_world_Oprime, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(conf_mm.R_world_platform, conf_m.R_world_platform, atol=1e-9)

    d_m, d_mm = conf_m.dexterity(), conf_mm.dexterity()
    assert d_m.dimensionless and d_mm.dimensionless
    assert d_mm.spec.p == pytest.approx(1000.0 * d_m.spec.p, rel=1e-12)
    if model == "3rps_radius":
        assert d_m.spec.p == pytest.approx(0.2)
    assert d_mm.kappa == pytest.approx(d_m.kappa, rel=1e-8)
    np.testing.assert_allclose(d_mm.singular_values, d_m.singular_values, rtol=1e-8)
    np.testing.assert_allclose(d_mm.J_pa, d_m.J_pa, rtol=0, atol=1e-8 * np.abs(d_m.J_pa).max())

    # the raw Jacobian mixes forces and moments [m]: its condition number depends on the unit
    cond_m = np.linalg.cond(conf_m.generalized_jacobian().J[0])
    cond_mm = np.linalg.cond(conf_mm.generalized_jacobian().J[0])
    assert abs(cond_mm / cond_m - 1.0) > 1.0, (cond_m, cond_mm)


# ---------------------------------------------------------------------------
# (c) Tricept: eq. 12 with the rows of O' against eq. 14
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("k", range(3))
def test_tricept_eq12_rows_of_O_equal_eq14(mechanisms, k):
    mech = mechanisms["tricept"]
    conf = pkm_dhj.solve_pose(mech, **POSES["tricept"][k])
    d14 = conf.dexterity()
    assert d14.method == "eq14"
    d12 = conf.dexterity(method="eq12", rows=TRICEPT_ROWS_O)
    np.testing.assert_allclose(d12.singular_values, d14.singular_values, rtol=1e-9)
    assert d12.kappa == pytest.approx(d14.kappa, rel=1e-9)
    # J_pa14 v = qdot with v in world axes; eq. 12 measures v along the platform axes, v0 = R^T v,
    # so J_pa12 R^T v = qdot, i.e. J_pa12 = J_pa14 R
    R = conf.R_world_platform
    scale = np.abs(d14.J_pa).max()
    np.testing.assert_allclose(d12.J_pa, d14.J_pa @ R, rtol=0, atol=1e-9 * scale)
    assert np.abs(d12.J_pa - R @ d14.J_pa).max() > 1e-3 * scale  # the other product does not hold
    # and eq. 14 itself, from J_a and J_c
    gj = conf.generalized_jacobian()
    np.testing.assert_allclose(eq14(gj.J_a[0], gj.J_c[0]), d14.J_pa, rtol=0, atol=1e-9 * scale)


# ---------------------------------------------------------------------------
# (d) the systematic rule
# ---------------------------------------------------------------------------


def subset_values(twists_R0_p: np.ndarray, beta, oracle, f: int) -> dict[tuple[str, ...], float]:
    """Smallest singular value of every f-subset of the 11 rows (p = 1) on an orthonormalised twist basis."""
    basis, _ = np.linalg.qr(twists_R0_p)
    rows = oracle.point_rows(CANDIDATES, 1.0, beta) @ basis
    return {
        tuple(CANDIDATES[i] for i in subset): float(np.linalg.svd(rows[list(subset)], compute_uv=False)[-1])
        for subset in itertools.combinations(range(len(CANDIDATES)), f)
    }


@pytest.mark.parametrize("model", ["3rps", "3rps_tree"])
def test_systematic_rule_picks_the_papers_rows_for_3rps(model_text, oracle, model):
    text, count = re.subn(r"<pkm:jacobian[^>]*/>", "", model_text(model))
    assert count == 1
    mech = pkm_dhj.loads(text, source=f"{model}_no_jacobian")
    spec = pkm_dhj.make_spec(mech, motion=None, rows=None)
    assert spec.chosen_by == "systematic rule"
    assert spec.rows == ("$1,20", "$2,20", "$3,20")
    # the default point set: the platform joint circle, at the limbs' angles
    assert spec.p == pytest.approx(0.25, rel=1e-9)
    np.testing.assert_allclose(np.cos(spec.beta), np.cos(PAPER_BETA), atol=1e-9)
    np.testing.assert_allclose(np.sin(spec.beta), np.sin(PAPER_BETA), atol=1e-9)

    # independent oracle: permitted twists at the home pose = null space of J_c, in R0, lengths in units of p
    conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=0.0, psi=0.0)
    J_c = conf.generalized_jacobian().J_c[0]
    _, s, Vt = np.linalg.svd(J_c)
    assert s[-1] > 1e-6 * s[0]  # rank 3
    N = Vt[J_c.shape[0] :].T  # (6, 3)
    R = conf.R_world_platform
    twists = np.vstack([R.T @ N[:3] / spec.p, R.T @ N[3:]])
    values = subset_values(twists, spec.beta, oracle, mech.f)
    ranked = sorted(values, key=values.get, reverse=True)
    assert ranked[0] == ("$1,20", "$2,20", "$3,20")
    assert values[ranked[0]] > values[ranked[1]] + 1e-6  # a clear winner, not a tie broken by order


def test_model_settings_override_the_systematic_rule(mechanisms):
    spec = pkm_dhj.make_spec(mechanisms["3rps"], motion=None, rows=None)
    assert spec.chosen_by == "motion type 1T2R" and spec.rows == MOTION_ROWS["1T2R"]


# ---------------------------------------------------------------------------
# (e) the motion-type table
# ---------------------------------------------------------------------------


# the sets that do not attain the best smallest singular value (p = 1, default beta), with their ratio
BELOW_BEST = {"2T2R": 0.874}


@pytest.mark.parametrize("motion", list(MOTION_ROWS))
def test_motion_table_rows(oracle, motion):
    rows = MOTION_ROWS[motion]
    twists = MOTION_TWISTS[motion]
    f = len(twists)
    assert len(rows) == f and len(set(rows)) == f
    assert set(rows) <= set(CANDIDATES)
    basis = np.eye(6)[:, list(twists)]  # ideal twist space of the motion type, in R0, p = 1
    values = subset_values(basis, PAPER_BETA, oracle, f)
    best = max(values.values())
    value = values[tuple(sorted(rows, key=CANDIDATES.index))]
    assert value > 1e-6, f"{motion}: rows {rows} do not have full rank on its twists"
    assert value >= 0.85 * best, f"{motion}: {value:.4f} against the best {best:.4f}"
    # the documented verdict: the best, or the stated ratio
    assert value / best == pytest.approx(BELOW_BEST.get(motion, 1.0), abs=5e-4)
    # the package's systematic rule finds the same optimum
    _, package_best = best_rows(basis, f)
    assert package_best == pytest.approx(best, rel=1e-9)


def every_motion_type() -> set[str]:
    """All nT mR with n, m in 0..3 and 2 <= n + m <= 6, in canonical spelling."""
    names = set()
    for n in range(4):
        for m in range(4):
            if 2 <= n + m <= 6:
                names.add((f"{n}T" if n else "") + (f"{m}R" if m else ""))
    return names


def test_motion_table_covers_every_twist_space(oracle):
    assert set(MOTION_ROWS) == set(MOTION_TWISTS) == every_motion_type()
    for name, twists in MOTION_TWISTS.items():
        n = int(name[0]) if "T" in name else 0
        m = int(name[-2]) if "R" in name else 0
        assert len(twists) == n + m and len(set(twists)) == n + m
        assert sum(k < 3 for k in twists) == n and sum(k >= 3 for k in twists) == m
    assert pkm_dhj.CANDIDATE_ROWS == CANDIDATES
    for p, beta in ((1.0, PAPER_BETA), (0.3, (0.1, 2.0, 4.0))):
        np.testing.assert_allclose(candidate_wrenches(p, beta), oracle.point_rows(CANDIDATES, p, beta), atol=1e-15)
    for f in (2, 3, 4, 5, 6):
        assert any(len(t) == f for t in MOTION_TWISTS.values())


@pytest.mark.parametrize(
    "text, name",
    [
        ("2R2T", "2T2R"),
        ("1R1T", "1T1R"),
        ("1t1r", "1T1R"),
        ("3r", "3R"),
        ("2t", "2T"),
        ("2R", "2R"),
        (" 3 r ", "3R"),
        ("1r2t", "2T1R"),
        ("3R3T", "3T3R"),
    ],
)
def test_canonical_motion_accepts_any_order_and_case(text, name):
    assert canonical_motion(text) == name


@pytest.mark.parametrize("text", ["", "T", "1T", "1R", "4T", "0T3R", "2T0R", "1T1T", "1R2R", "12T", "3R1", "2X"])
def test_canonical_motion_refuses_unknown_types(text):
    with pytest.raises(pkm_dhj.OptionError, match="unknown motion type"):
        canonical_motion(text)


@pytest.mark.parametrize("motion", list(MOTION_ROWS))
def test_canonical_motion_round_trip(motion):
    assert canonical_motion(motion) == motion
    assert canonical_motion(motion.lower()) == motion
    swapped = motion[2:] + motion[:2] if len(motion) == 4 else motion
    assert canonical_motion(swapped) == motion


def test_attested_rows():
    """The rows the paper's text gives: 1T2R (3-RPS, eq. 18) and 2R2T (sec. III)."""
    assert MOTION_ROWS["1T2R"] == ("$1,20", "$2,20", "$3,20")
    assert MOTION_ROWS[canonical_motion("2R2T")] == ("$0,10", "$0,20", "$4,10", "$4,20")


# (the 3-RPS in the tree layout with its platform link's frame turned 90 deg about x, "y-up" as CAD parts often
# are: the same geometry, the sockets' offsets re-expressed; plus a frame O_up on the platform with z normal to it)
Y_UP = {  # (the bundled origin: the turned frame's)
    '<origin xyz="-0.216506350946 0.125 -0" rpy="0 0 0"/>': '<origin xyz="-0.216506350946 0.125 -0" rpy="RX 0 0"/>',
    '<origin xyz="0.216506350946 -0.125 0" rpy="0 0 0"/>': '<origin xyz="0.216506350946 0 0.125" rpy="-RX 0 0"/>',
    '<origin xyz="-0.216506350946 -0.125 0" rpy="0 0 0"/>': '<origin xyz="-0.216506350946 0 0.125" rpy="-RX 0 0"/>',
    '<origin xyz="1.53080849893e-17 0.25 0" rpy="0 0 0"/>': '<origin xyz="0 0 -0.25" rpy="-RX 0 0"/>',
}
O_UP = """  <link name="O_up"/>
  <joint name="O_up_fixed" type="fixed"><parent link="platform"/><child link="O_up"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/></joint>
</robot>"""


def test_a_platform_frame_not_normal_to_the_platform_is_warned_of_and_a_normal_reference_restores_kappa():
    """A platform frame whose z lies in the platform (y-up) lays the default point set across the platform:
    warned of at once, naming the frame and the fix; with O' given as a frame whose z is normal to the
    platform (``reference=``), no warning and the bundled file's kappa and joints at the same pose."""
    text = (MODELS / "3rps_tree.urdf").read_text()
    for old, new in Y_UP.items():
        assert text.count(old) == 1, old
        text = text.replace(old, new.replace("RX", repr(math.pi / 2)))
    text = text.replace("</robot>", O_UP)
    y_up = pkm_dhj.loads(text, "y_up.urdf")
    import warnings

    with warnings.catch_warnings():  # (rows at O' alone, $0,*: no point set is laid out, nothing to warn of)
        warnings.simplefilter("error")
        pkm_dhj.make_spec(y_up, rows=["$0,10", "$0,20", "$0,30"])
    with pytest.warns(UserWarning, match=r"y_up.urdf: .*tilted about 90 deg .*frame 'platform'.*--reference"):
        pkm_dhj.make_spec(y_up)
    bundled = pkm_dhj.load(MODELS / "3rps_tree.urdf")

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        normal = pkm_dhj.loads(text, "y_up.urdf", reference="O_up")
        pkm_dhj.make_spec(normal)
        for pose in POSES["3rps"]:
            mine = pkm_dhj.solve_pose(normal, **pose)
            theirs = pkm_dhj.solve_pose(bundled, **pose)
            np.testing.assert_allclose(mine.theta, theirs.theta, atol=1e-12)
            assert mine.dexterity().kappa == pytest.approx(theirs.dexterity().kappa, rel=1e-12)
