"""The meshcat viewer: scene contents, the loopback server, and what a real browser shows.

Scenes are built for the bundled models from small sweeps.  The scene graph is
checked twice: from what the Python side sent, and from the static HTML that
the server exports (its replayed commands).  A real headless Chromium
(SwiftShader WebGL) then opens the exported file and the live server page;
the screenshots must show a drawn canvas with the sweep's colour-scale colours
and the failed-cell colour, and a DOM probe checks that the animation steps the
mechanism through the solved poses with the kappa colours.
"""

from __future__ import annotations

import base64
import io
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import warnings
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

import pkm_dhj
from pkm_dhj import CoordinateError, viewer
from pkm_dhj.errors import SweepFileError
from pkm_dhj.rotations import rotation
from pkm_dhj.workspace import save, sweep

sys.path.insert(0, str(Path(__file__).resolve().parent))
import browser  # noqa: E402

MODELS = Path(__file__).resolve().parent.parent / "models"
GRIDS = {
    # 3 x 5 x 9; z = 1100 mm and part of z = 300 mm are beyond the joint limits (failed cells)
    "3rps": ["z=300mm:1100mm:3", "theta=0:40deg:5", "psi=0:360deg:9"],
    "3rps_tree": ["z=536.4mm:736.4mm:3", "theta=0:40deg:3", "psi=0:360deg:5"],
    "tricept": ["x=-500mm:500mm:5", "y=-500mm:500mm:5", "z=300mm:1200mm:3"],
}
# 6-D: the legend's "shown:" line names six coordinates and kappa
STEWART_GRID = [
    "x=-50mm:50mm:3",
    "y=-50mm:50mm:3",
    "z=580mm:660mm:3",
    "roll=-5deg:5deg:3",
    "pitch=0:0:1",
    "yaw=-10deg:10deg:3",
]
POSES = {
    "3rps": {"z": 0.6364, "theta": 0.349, "psi": 0.524},
    "3rps_tree": {"z": 0.6364, "theta": 0.349, "psi": 0.524},
    "tricept": {"x": 0.1, "y": -0.2, "z": 1.1},
}
NO_BROWSER = "no chromium binary on PATH: install the Debian package 'chromium' (.ci/run installs it)"


def need_chromium() -> None:
    """Skip where no browser is installed; in CI (CI set) a missing browser is a failure."""
    if browser.find_chromium() is None:
        if os.environ.get("CI"):
            pytest.fail(NO_BROWSER + "; CI must run the browser tests")
        pytest.skip(NO_BROWSER)


# ---------------------------------------------------------------------------
# fixtures
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def sweeps(mechanisms):
    return {name: sweep(mechanisms[name], grid) for name, grid in GRIDS.items()}


@pytest.fixture(scope="module")
def scene_3rps(mechanisms, sweeps):
    scene = viewer.show_sweep(mechanisms["3rps"], sweeps["3rps"])
    yield scene
    scene.close()


@pytest.fixture(scope="module")
def scene_tricept(mechanisms, sweeps):
    scene = viewer.show_sweep(mechanisms["tricept"], sweeps["tricept"])
    yield scene
    scene.close()


@pytest.fixture(scope="module")
def html_3rps(scene_3rps, tmp_path_factory):
    return scene_3rps.save_html(tmp_path_factory.mktemp("html") / "3rps.html")


# ---------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------


def floats(attribute: dict) -> np.ndarray:
    """A packed three.js attribute (meshcat wire form) as (N, itemSize) float32."""
    ext = attribute["array"]
    return np.frombuffer(ext.data, np.float32).reshape(-1, attribute["itemSize"])


def geometry(obj: dict) -> dict:
    return obj["geometries"][0]


def points_of(scene, path: str) -> tuple[np.ndarray, np.ndarray, dict]:
    obj = scene.record[path]["object"]
    assert obj["object"]["type"] == "Points", path
    attrs = geometry(obj)["data"]["attributes"]
    return floats(attrs["position"]), floats(attrs["color"]), obj["materials"][0]


def html_commands(html: str) -> list[dict]:
    """The meshcat commands a static HTML page replays."""
    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


def ok_cells(ds) -> np.ndarray:
    return (np.asarray(ds["status"].values).ravel() == 0) & np.isfinite(np.asarray(ds["kappa"].values).ravel())


def listening_addresses(port: int) -> list[str]:
    """Local addresses of the TCP sockets listening on ``port`` (IPv4 and IPv6)."""
    out = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table) as f:
            next(f)
            for line in f:
                fields = line.split()
                address, hexport = fields[1].rsplit(":", 1)
                if int(hexport, 16) == port and fields[3] == "0A":  # 0A: LISTEN
                    if len(address) == 8:
                        out.append(socket.inet_ntop(socket.AF_INET, bytes.fromhex(address)[::-1]))
                    else:
                        raw = b"".join(bytes.fromhex(address[i : i + 8])[::-1] for i in range(0, 32, 8))
                        out.append(socket.inet_ntop(socket.AF_INET6, raw))
    return out


def refused(port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(2)
        return s.connect_ex((viewer.LOCALHOST, port)) != 0


def assert_rendered(pixels: np.ndarray, what: str) -> None:
    """The canvas is drawn: many colours, and a good share of pixels away from the light background."""
    assert browser.distinct_colours(pixels) > 300, f"{what}: the page looks blank"
    dark = (pixels.astype(int).min(axis=-1) < 180).mean()
    assert dark > 0.02, f"{what}: only {dark:.1%} of the pixels are drawn over the background"


def seen_colours(pixels: np.ndarray, colours: np.ndarray, tol: int = 6) -> float:
    """Share of the distinct colours (N, 3) in [0, 1] that appear in the screenshot."""
    distinct = np.unique(np.round(colours * 255).astype(int), axis=0) / 255.0
    return float(np.mean([browser.count_near(pixels, c, tol) >= 4 for c in distinct]))


# ---------------------------------------------------------------------------
# the server
# ---------------------------------------------------------------------------


def test_server_listens_on_loopback_only(scene_3rps):
    url = urlparse(scene_3rps.url)
    assert url.hostname == "127.0.0.1" and url.path == "/static/", scene_3rps.url
    zmq_port = int(scene_3rps._server.zmq_url.rsplit(":", 1)[1])
    for port in (url.port, zmq_port):
        addresses = listening_addresses(port)
        assert addresses == ["127.0.0.1"], f"port {port} listens on {addresses}, expected 127.0.0.1 only"


def test_close_stops_the_server_and_is_idempotent():
    scene = viewer.Scene()
    port = urlparse(scene.url).port
    assert scene.server_running and not refused(port)
    scene.close()
    scene.close()
    assert not scene.server_running
    assert refused(port), f"port {port} still answers after close()"
    with pytest.raises(pkm_dhj.errors.ViewerError, match="closed"):
        scene.html()


# ---------------------------------------------------------------------------
# scene contents
# ---------------------------------------------------------------------------


def test_sweep_scene_holds_links_points_failed_cells_and_legend(scene_3rps, mechanisms, sweeps):
    mech, ds = mechanisms["3rps"], sweeps["3rps"]
    objects = scene_3rps.objects()
    links = {f"{viewer.VISUALS}/{g.name}" for g in viewer.geometry_model(mech).geometryObjects}
    assert links <= set(objects), f"missing link visuals: {sorted(links - set(objects))}"
    for axis in "xyz":
        assert f"{viewer.PKM}/platform_frame/{axis}" in objects

    ok = ok_cells(ds)
    kappa = np.asarray(ds["kappa"].values).ravel()
    assert 0 < ok.sum() < ok.size, "the 3-RPS test grid should have solved and failed cells"
    positions, colours, material = points_of(scene_3rps, f"{viewer.PKM}/sweep/points")
    assert positions.shape == colours.shape == (ok.sum(), 3), "one point and one colour per solved pose"
    scale = scene_3rps.colour_scale
    assert (scale.cmap, scale.vmin, scale.vmax, scale.log) == ("viridis", kappa[ok].min(), kappa[ok].max(), False)
    np.testing.assert_allclose(colours, scale.rgb(kappa[ok]), atol=1e-6, err_msg="point colours are not kappa's")
    assert material["vertexColors"] in (True, 2), "points take their colours from the vertices"  # meshcat sends 2

    failed_positions, failed_colours, _ = points_of(scene_3rps, f"{viewer.PKM}/sweep/failed")
    assert failed_positions.shape[0] == (~ok).sum()
    np.testing.assert_allclose(failed_colours, np.tile(viewer.FAILED_RGB, ((~ok).sum(), 1)), atol=1e-6)
    assert (
        not np.isclose(scale.rgb(np.linspace(scale.vmin, scale.vmax, 256)), viewer.FAILED_RGB, atol=0.05)
        .all(axis=1)
        .any()
    ), "the failed colour must not be on the colour scale"

    legend = scene_3rps.record[viewer.LEGEND]["object"]
    assert legend["images"][0]["url"].startswith("data:image/png;base64,")
    text = "\n".join(scene_3rps.legend_lines)
    assert f"viridis, linear scale, κ = {scale.vmin:.4g} … {scale.vmax:.4g}" in text
    assert f"failed: {(~ok).sum()} of {ok.size} cells" in text and "joint-limit" in text
    assert "radius ∝ θ" in text and "angle = ψ" in text and "layers, bottom to top: z" in text


def test_3rps_map_draws_the_task_coordinates(scene_3rps, sweeps):
    """Radius ~ theta, angle = psi, layers stacked by z (the O' positions nearly coincide)."""
    ds, lay = sweeps["3rps"], scene_3rps.layout
    assert lay.kind == "map"
    names = ds["kappa"].dims
    cells = {n: np.asarray(ds[n].broadcast_like(ds["kappa"]).transpose(*names).values).ravel() for n in names}
    centre = lay.positions[cells["theta"] == 0].mean(axis=0)
    offset = lay.positions - centre
    R = np.linalg.norm(offset[:, :2], axis=1).max()
    np.testing.assert_allclose(
        np.linalg.norm(offset[:, :2], axis=1), R * cells["theta"] / cells["theta"].max(), atol=1e-9
    )
    tilted = cells["theta"] > 0
    np.testing.assert_allclose(
        np.cos(np.arctan2(offset[tilted, 1], offset[tilted, 0]) - cells["psi"][tilted]), 1.0, atol=1e-9
    )
    heights = [offset[cells["z"] == z, 2] for z in np.unique(cells["z"])]
    assert all(np.ptp(h) < 1e-12 for h in heights) and np.all(np.diff([h[0] for h in heights]) > 0)


def test_tricept_points_are_at_the_platform_reference_point(scene_tricept, mechanisms, sweeps):
    ds, lay = sweeps["tricept"], scene_tricept.layout
    assert lay.kind == "positions"
    ok = ok_cells(ds)
    O_prime = np.asarray(ds["pose"].values).reshape(-1, 6)[:, :3]
    positions, _, _ = points_of(scene_tricept, f"{viewer.PKM}/sweep/points")
    np.testing.assert_allclose(positions, O_prime[ok], atol=1e-6)
    failed, _, _ = points_of(scene_tricept, f"{viewer.PKM}/sweep/failed")
    assert failed.shape[0] == (~ok).sum() > 0


def joint_value(model: pin.Model, q: np.ndarray, name: str) -> float:
    """The value of a one-DOF joint in ``q``, read through Pinocchio's model (continuous joints: (cos, sin))."""
    joint = model.joints[model.getJointId(name)]
    if joint.nq == 1:
        return float(q[joint.idx_q])
    return math.atan2(q[joint.idx_q + 1], q[joint.idx_q])


@pytest.mark.parametrize("name", ["3rps", "3rps_tree", "tricept"])
def test_pinocchio_q_from_platform_pose_matches_configuration(mechanisms, name):
    """Pinocchio's own forward kinematics of ``pinocchio_q`` puts the platform where the solved pose says.

    Checked independently of the solver: the joint values read back by joint
    name, the platform frame O' placed by ``pinocchio.forwardKinematics``, and
    every loop closure holding in Pinocchio's kinematics (its two frames share
    their origin, and their relative orientation for a fixed closure).
    """
    mech = mechanisms[name]
    conf = pkm_dhj.solve_pose(mech, **POSES[name])
    q = viewer.pinocchio_q(mech, conf.theta, conf.R_world_platform, conf.p_world_Oprime)
    model, data = mech.model, mech.model.createData()
    assert q.shape == (model.nq,)
    for joint, value in conf.joints.items():
        assert joint_value(model, q, joint) == pytest.approx(value, abs=1e-12), f"{name}: joint {joint}"
    pin.forwardKinematics(model, data, q)
    platform = data.oMi[mech.platform.joint] * pin.SE3(mech.platform.R, mech.platform.p)
    np.testing.assert_allclose(platform.translation, conf.p_world_Oprime, atol=1e-9, err_msg=f"{name}: O'")
    np.testing.assert_allclose(platform.rotation, conf.R_world_platform, atol=1e-9, err_msg=f"{name}: R")
    np.testing.assert_allclose(
        platform.translation, [POSES[name].get(c, platform.translation[k]) for k, c in enumerate("xyz")], atol=1e-9
    )
    assert mech.closures, name
    for closure in mech.closures:
        one, two = (data.oMi[f.joint] * pin.SE3(f.R, f.p) for f in (closure.frame1, closure.frame2))
        assert closure.position_kind == "point", closure.name
        np.testing.assert_allclose(one.translation, two.translation, atol=1e-9, err_msg=f"{name}: {closure.name}")
        if closure.rotation_kind == "full":
            np.testing.assert_allclose(
                one.rotation.T @ two.rotation, closure.R12_ref, atol=1e-9, err_msg=f"{name}: {closure.name}"
            )


@pytest.mark.parametrize("name", ["3rps", "3rps_tree"])
def test_animation_frames_are_the_solved_poses(mechanisms, sweeps, scene_3rps, name):
    """Each key of the animation places the platform at the sweep's stored pose, in kappa's colour."""
    mech, ds = mechanisms[name], sweeps[name]
    scene = scene_3rps if name == "3rps" else viewer.show_sweep(mech, ds, legend=False)
    try:
        tracks = {a["path"]: {t["name"]: t for t in a["clip"]["tracks"]} for a in scene.animation["animations"]}
        cells = scene.animation_cells
        ok = ok_cells(ds)
        assert cells.size == ok.sum() and ok[cells].all(), "one frame per solved pose"
        pose = np.asarray(ds["pose"].transpose(*ds["kappa"].dims, "pose_coordinate").values).reshape(-1, 6)
        joints = np.asarray(ds["joints"].transpose(*ds["kappa"].dims, "joint").values).reshape(-1, mech.kinematics.ndof)
        kappa = np.asarray(ds["kappa"].values).ravel()
        frame_track = tracks[f"{viewer.PKM}/platform_frame"]
        data = mech.model.createData()
        M_joint_platform = pin.SE3(mech.platform.R, mech.platform.p)
        for k in range(0, cells.size, 7):
            i = cells[k]
            R = rotation(ds.attrs["orientation"], pose[i, 3:][None])[0]
            np.testing.assert_allclose(frame_track[".position"]["keys"][k]["value"], pose[i, :3], atol=1e-9)
            q = viewer.pinocchio_q(mech, joints[i], R, pose[i, :3])
            pin.forwardKinematics(mech.model, data, q)
            placement = data.oMi[mech.platform.joint] * M_joint_platform
            np.testing.assert_allclose(placement.translation, pose[i, :3], atol=1e-7, err_msg=f"{name} frame {k}")
            np.testing.assert_allclose(placement.rotation, R, atol=1e-7, err_msg=f"{name} frame {k}")
            colour = tracks[f"{viewer.VISUALS}/platform_0/<object>"][".material.color"]["keys"][k]["value"]
            np.testing.assert_allclose(colour, scene.colour_scale.rgb([kappa[i]])[0], atol=1e-9)
        for path, t in tracks.items():
            assert all(track["interpolation"] == 2300 for track in t.values()), f"{path}: frames must be discrete"
    finally:
        if scene is not scene_3rps:
            scene.close()


@pytest.mark.parametrize("name", ["3rps", "3rps_tree", "tricept"])
def test_pose_scene_shows_links_platform_frame_and_kappa(mechanisms, name):
    mech = mechanisms[name]
    conf = pkm_dhj.solve_pose(mech, **POSES[name])
    kappa = conf.dexterity().kappa
    with viewer.show_pose(mech, conf) as scene:
        objects = scene.objects()
        for g in viewer.geometry_model(mech).geometryObjects:
            assert objects.get(f"{viewer.VISUALS}/{g.name}") == "Mesh", g.name
        assert viewer.LEGEND in objects
        T = np.array(scene.record[f"{viewer.PKM}/platform_frame"]["transform"]).reshape(4, 4).T
        np.testing.assert_allclose(T, conf.T_world_platform.homogeneous, atol=1e-12)
        assert scene.kappa == pytest.approx(kappa, rel=1e-12)
        assert f"κ(J_pa) = {kappa:.5g}" in scene.legend_lines


def test_view_of_a_model_without_visuals_frames_the_joints(tmp_path, capsys):
    """``pkm-dhj view`` on a URDF without <visual> elements (it crashed in _mechanism_box): the camera and the
    floor are fitted to the joint placements, the platform frame and the sweep's points are drawn."""
    from pkm_dhj.cli import main

    text = re.sub(r"<visual>.*?</visual>", "", (MODELS / "3rps.urdf").read_text(), flags=re.S)
    assert "<visual" not in text
    urdf = tmp_path / "3rps_bare.urdf"
    urdf.write_text(text)
    html = tmp_path / "bare.html"
    assert main(["view", str(urdf), "--pose", "z=636.4mm", "theta=20deg", "psi=30deg", "--html", str(html)]) == 0
    assert html.exists() and f"wrote {html}" in capsys.readouterr().out

    mech = pkm_dhj.load(urdf)
    assert len(viewer.geometry_model(mech).geometryObjects) == 0
    conf = pkm_dhj.solve_pose(mech, **POSES["3rps"])
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, conf.pinocchio_q())
    joints = np.array([M.translation for M in data.oMi])
    with viewer.show_pose(mech, conf) as scene:
        assert not scene.objects(viewer.VISUALS)
        assert f"{viewer.PKM}/platform_frame/z" in scene.objects()
        assert any("no <visual>" in line for line in scene.legend_lines)
        # the orbit target (minus the scene shift) is inside the box of the joints, the floor just below them
        target = -np.array(scene.record[viewer.ROOT]["transform"]).reshape(4, 4).T[:3, 3]
        pad = 0.5 * mech.length_scale
        assert np.all(target > joints.min(axis=0) - pad) and np.all(target < joints.max(axis=0) + pad), target
        floor = floats(geometry(scene.record[f"{viewer.PKM}/floor"]["object"])["data"]["attributes"]["position"])
        assert np.ptp(floor[:, 2]) == 0 and joints[:, 2].min() - 0.01 < floor[0, 2] < joints[:, 2].min()

    ds = sweep(mech, GRIDS["3rps_tree"])
    with viewer.show_sweep(mech, ds, legend=False) as scene:
        positions, _, _ = points_of(scene, f"{viewer.PKM}/sweep/points")
        assert positions.shape[0] == ok_cells(ds).sum() > 0
        assert scene.animation_cells.size == ok_cells(ds).sum()


TETRAHEDRON_STL = """solid part
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0.05 0 0
vertex 0 0.05 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 0 0 0.05
vertex 0.05 0 0
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0.05 0
vertex 0 0 0.05
endloop
endfacet
facet normal 0.577 0.577 0.577
outer loop
vertex 0.05 0 0
vertex 0 0 0.05
vertex 0 0.05 0
endloop
endfacet
endsolid part
"""


def _rps_with_meshes(path: Path, filenames: list[str], attributes: str = "") -> Path:
    """The 3-RPS with a visual mesh on each of platform_A1..A3 (``filenames``, in order), written to ``path``."""
    text = (MODELS / "3rps.urdf").read_text()
    for k, filename in enumerate(filenames, start=1):
        link = f"platform_A{k}"
        assert f'<link name="{link}"/>' in text
        visual = f'<visual><geometry><mesh filename="{filename}"{attributes}/></geometry></visual>'
        text = text.replace(f'<link name="{link}"/>', f'<link name="{link}">{visual}</link>')
    path.write_text(text)
    return path


def _mesh_warnings_of_view(urdf: Path, html: Path, capsys) -> list[str]:
    """``pkm-dhj view URDF --pose ... --html HTML``, which must write the page: the lines of stderr about meshes."""
    from pkm_dhj.cli import main

    assert main(["view", str(urdf), "--pose", "z=636.4mm", "theta=20deg", "psi=30deg", "--html", str(html)]) == 0
    captured = capsys.readouterr()
    assert html.exists() and f"wrote {html}" in captured.out
    return [line for line in captured.err.splitlines() if "mesh" in line]


def test_view_draws_links_whose_mesh_is_missing_without_it(tmp_path, capsys):
    """``pkm-dhj view`` on a URDF one of whose meshes does not exist (it crashed in pin.buildGeomFromUrdfString,
    as for every CAD export whose package:// meshes are not installed): the page is written, one warning names
    the file, the links and the missing meshes, and the mesh that exists (relative to the URDF) is drawn."""

    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "part.stl").write_text(TETRAHEDRON_STL)
    meshes = ["meshes/nothere.stl", "meshes/part.stl", "package://rps_description/meshes/platform_A3.STL"]
    urdf = _rps_with_meshes(tmp_path / "3rps_meshes.urdf", meshes)
    warned = _mesh_warnings_of_view(urdf, tmp_path / "meshes.html", capsys)
    assert len(warned) == 1 and warned[0].startswith(f"pkm-dhj: warning: {urdf}: 2 visual meshes not found"), warned
    for name in ("'meshes/nothere.stl' of link 'platform_A1'", "'package://rps_description/meshes/platform_A3.STL'"):
        assert name in warned[0]
    assert "part.stl" not in warned[0]

    mech = pkm_dhj.load(urdf)
    conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=0.349, psi=0.524)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = viewer.show_pose(mech, conf)
    with scene:
        assert [str(w.message).count("not found") for w in caught] == [1], [str(w.message) for w in caught]
        geometry = {g.name: g for g in scene.robot.visual_model.geometryObjects}
        assert Path(geometry["platform_A2_0"].meshPath) == (tmp_path / "meshes" / "part.stl").resolve()
        assert not any(name.startswith(("platform_A1", "platform_A3")) for name in geometry)
        objects = scene.objects(viewer.VISUALS)
        assert objects.get(f"{viewer.VISUALS}/platform_A2_0") == "Mesh"
        assert set(objects) == {f"{viewer.VISUALS}/{name}" for name in geometry}
        assert len(objects) == len(viewer.geometry_model(pkm_dhj.load(MODELS / "3rps.urdf")).geometryObjects) + 1
        assert "2 mesh files not found: their links are drawn without" in scene.legend_lines


LFS_POINTER_TEXT = """version https://git-lfs.github.com/spec/v1
oid sha256:4d7a214614ab2935c943f9e0ff69d22eadbb8f32b1258daaa5e2ca24d17e2393
size 12345
"""


def test_view_draws_links_whose_mesh_is_unreadable_without_it(tmp_path, capsys):
    """``pkm-dhj view`` on a URDF whose mesh files exist but cannot be read (a Git LFS pointer, not pulled; an empty
    file; it crashed in pin.buildGeomFromUrdfString): the page is written, one warning names the files and why, and
    the mesh that can be read and the other visuals are drawn."""

    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "part.stl").write_text(TETRAHEDRON_STL)
    (tmp_path / "meshes" / "lfs.stl").write_text(LFS_POINTER_TEXT)
    (tmp_path / "meshes" / "empty.stl").write_bytes(b"")
    meshes = ["meshes/lfs.stl", "meshes/part.stl", "meshes/empty.stl"]
    urdf = _rps_with_meshes(tmp_path / "3rps_lfs.urdf", meshes, ' scale="0.001 0.001 0.001"')
    warned = _mesh_warnings_of_view(urdf, tmp_path / "lfs.html", capsys)
    assert len(warned) == 1 and warned[0].startswith(f"pkm-dhj: warning: {urdf}: 2 visual meshes unreadable"), warned
    assert "'meshes/lfs.stl' of link 'platform_A1' (a Git LFS pointer, not the mesh: run git lfs pull)" in warned[0]
    assert "'meshes/empty.stl' of link 'platform_A3' (an empty file)" in warned[0]
    assert "part.stl" not in warned[0] and "not found" not in warned[0]

    mech = pkm_dhj.load(urdf)
    conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=0.349, psi=0.524)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = viewer.show_pose(mech, conf)
    with scene:
        assert [str(w.message).count("meshes unreadable") for w in caught] == [1], [str(w.message) for w in caught]
        assert [(link, name) for link, name, _ in scene.unreadable_meshes] == [
            ("platform_A1", "meshes/lfs.stl"),
            ("platform_A3", "meshes/empty.stl"),
        ]
        assert scene.missing_meshes == ()
        geometry = {g.name: g for g in scene.robot.visual_model.geometryObjects}
        assert Path(geometry["platform_A2_0"].meshPath) == (tmp_path / "meshes" / "part.stl").resolve()
        assert not any(name.startswith(("platform_A1", "platform_A3")) for name in geometry)
        objects = scene.objects(viewer.VISUALS)
        assert objects.get(f"{viewer.VISUALS}/platform_A2_0") == "Mesh"
        assert set(objects) == {f"{viewer.VISUALS}/{name}" for name in geometry}
        assert len(objects) == len(viewer.geometry_model(pkm_dhj.load(MODELS / "3rps.urdf")).geometryObjects) + 1
        assert "2 mesh files unreadable: their links are drawn without" in scene.legend_lines


def test_sweep_of_another_model_is_refused(mechanisms, sweeps, tmp_path):
    """A sweep made with another model is a SweepFileError naming the file (issue 12: not a CoordinateError)."""
    with pytest.raises(SweepFileError, match="another model .'3rps'"):
        viewer.show_sweep(mechanisms["tricept"], sweeps["3rps"])
    save(sweeps["3rps"], tmp_path / "3rps.nc")
    with pytest.raises(SweepFileError, match="3rps.nc: the sweep was made with another model") as info:
        viewer.build_scene(MODELS / "tricept.urdf", sweep_path=tmp_path / "3rps.nc")
    assert info.value.path == str(tmp_path / "3rps.nc")
    # same joint names, other geometry: refused by the model digest the sweep records
    text = mechanisms["3rps"].xml.replace('xyz="0 0 0.6364"', 'xyz="0 0 0.7364"')
    taller = pkm_dhj.loads(text.replace("0.6364", "0.7364"), source="3rps_tall")
    assert taller.dof_names == mechanisms["3rps"].dof_names
    with pytest.raises(SweepFileError, match="files differ"):
        viewer.show_sweep(taller, sweeps["3rps"])


def test_a_failed_redraw_keeps_the_callers_scene(mechanisms, sweeps):
    scene = viewer.show_pose(mechanisms["3rps"])
    try:
        with pytest.raises(pkm_dhj.OptionError, match="colormap"):
            viewer.show_sweep(mechanisms["3rps"], sweeps["3rps"], scene=scene, cmap="no_such_map")
        assert scene.server_running
        viewer.show_sweep(mechanisms["3rps"], sweeps["3rps"], scene=scene)
    finally:
        scene.close()


def test_colour_scale_and_pose_parsing(mechanisms):
    assert not viewer.colour_scale([1.0, 2.0, np.nan]).log
    wide = viewer.colour_scale([1.0, 500.0])
    assert wide.log and "log scale" in wide.describe()
    np.testing.assert_allclose(wide.rgb([np.nan])[0], viewer.FAILED_RGB)
    pose = viewer.parse_pose(mechanisms["3rps"], ["z=636.4mm", "theta=20deg", "psi=0.5"])
    assert pose == pytest.approx({"z": 0.6364, "theta": math.radians(20), "psi": 0.5})
    with pytest.raises(CoordinateError, match="missing"):
        viewer.parse_pose(mechanisms["3rps"], {"z": 0.6})


def test_legend_shows_row_names_as_written():
    """J_pa rows are named ``$1,10 $1,20 ...``: an even number of ``$`` must not turn the legend into math text."""
    import matplotlib
    from matplotlib.text import Text

    from pkm_dhj.viewer.legend import legend_figure

    how = "eq12, rows $1,10 $1,20 $2,10 $2,20 $3,10 $3,20"
    fig = legend_figure("stewart at x = 0 mm", [how], scale=viewer.colour_scale([1.0, 2.0]), big="κ(J_pa) = 2.5")
    drawn = [t for t in fig.findobj(Text) if t.get_text()]
    assert how in [t.get_text() for t in drawn]
    as_math = [t.get_text() for t in drawn if t.get_parse_math() and matplotlib.cbook.is_math_text(t.get_text())]
    assert not as_math, as_math


def test_legend_lines_fit_the_legend_box(mechanisms):
    """The Stewart legend's ``shown: x = 0 mm, ..., yaw = 0°, κ = ...`` line ran past the box: the yaw value
    was cut off in the page.  Lines are wrapped to the box as drawn: the legend image the page shows has no
    text in its right margin, every text of the legend lies inside it, and the shown line is there whole."""
    from matplotlib.text import Text
    from PIL import Image

    from pkm_dhj.viewer import legend

    mech = mechanisms["stewart"]
    with viewer.show_sweep(mech, sweep(mech, STEWART_GRID), animate=False) as scene:
        url = scene.record[viewer.LEGEND]["object"]["images"][0]["url"]
        lines, scale = scene.legend_lines, scene.colour_scale
    shown = next(line for line in lines if line.startswith("shown: "))
    assert "yaw = 0°, κ = " in shown, shown
    with Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))) as image:
        pixels = np.asarray(image.convert("RGB")).astype(int)
    h, w, _ = pixels.shape
    margin = int(legend.MARGIN * legend.LEGEND_DPI)  # [px] free right of the texts, inside the box's border
    strip = pixels[4 : h - 4, w - margin + 3 : w - 4]
    assert not (strip.max(axis=-1) < 100).any(), "text runs into the legend's right margin (cut at the box edge)"

    assert lines[1] == scale.describe()  # (the colour bar's line, drawn with the bar)
    fig = legend.legend_figure(lines[0], lines[2:], scale=scale)
    fig.canvas.draw()
    drawn = [t for t in fig.findobj(Text) if t.get_text() and t.get_visible()]
    renderer = fig.canvas.get_renderer()
    for text in drawn:
        box = text.get_window_extent(renderer)
        assert 0 <= box.x0 and box.x1 <= fig.bbox.x1 - margin / 2, (text.get_text(), box.x1, fig.bbox.x1)
    assert shown in " ".join(" ".join(t.get_text().split()) for t in fig.texts)


# ---------------------------------------------------------------------------
# the static HTML
# ---------------------------------------------------------------------------


def test_static_html_is_self_contained_and_holds_the_scene(html_3rps, mechanisms):
    html = html_3rps.read_text()
    assert re.search(r"<script[^>]+src=|<link[^>]+href=", html) is None, "the page loads external files"
    assert "MeshCat.Viewer" in html and "viewer.connect" not in html
    commands = html_commands(html)
    objects = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}
    for g in viewer.geometry_model(mechanisms["3rps"]).geometryObjects:
        assert f"{viewer.VISUALS}/{g.name}" in objects, g.name
    for path in (f"{viewer.PKM}/sweep/points", f"{viewer.PKM}/sweep/failed", viewer.LEGEND):
        assert path in objects, path
    kinds = [c["type"] for c in commands]
    assert kinds[-1] == "set_animation", "the animation must be replayed after the objects it animates"


# ---------------------------------------------------------------------------
# a real browser
# ---------------------------------------------------------------------------


def test_exported_html_renders_the_map_in_chromium(html_3rps, scene_3rps, sweeps, mechanisms, tmp_path):
    need_chromium()
    ds = sweeps["3rps"]
    ok = ok_cells(ds)
    scale = scene_3rps.colour_scale
    point_colours = scale.rgb(np.asarray(ds["kappa"].values).ravel()[ok])

    pixels = browser.screenshot(html_3rps.as_uri(), tmp_path / "3rps.png")
    assert_rendered(pixels, "exported 3-RPS sweep")
    top_left = pixels[: pixels.shape[0] // 2, : pixels.shape[1] // 2]
    for end in (0.0, 1.0):  # the legend's colour bar runs from vmin to vmax
        assert browser.count_near(top_left, scale.rgb([scale.vmin + end * (scale.vmax - scale.vmin)])[0]) > 20
    assert browser.count_near(pixels, viewer.FAILED_RGB) > 50, "failed cells are not visible"

    # without the legend, the colours on screen are the points' own
    with viewer.show_sweep(mechanisms["3rps"], ds, legend=False, animate=False) as bare:
        path = bare.save_html(tmp_path / "bare.html")
    pixels = browser.screenshot(path.as_uri(), tmp_path / "bare.png")
    assert_rendered(pixels, "3-RPS sweep without legend")
    share = seen_colours(pixels, point_colours)
    assert share >= 0.6, f"only {share:.0%} of the sweep's kappa colours are visible"
    assert browser.count_near(pixels, viewer.FAILED_RGB) > 50


def test_exported_tricept_and_pose_pages_render(scene_tricept, sweeps, mechanisms, tmp_path):
    need_chromium()
    ds = sweeps["tricept"]
    path = scene_tricept.save_html(tmp_path / "tricept.html")
    pixels = browser.screenshot(path.as_uri(), tmp_path / "tricept.png")
    assert_rendered(pixels, "exported tricept sweep")
    colours = scene_tricept.colour_scale.rgb(np.asarray(ds["kappa"].values).ravel()[ok_cells(ds)])
    assert seen_colours(pixels, colours) >= 0.5

    mech = mechanisms["3rps"]
    with viewer.show_pose(mech, pkm_dhj.solve_pose(mech, **POSES["3rps"])) as scene:
        path = scene.save_html(tmp_path / "pose.html")
    pixels = browser.screenshot(path.as_uri(), tmp_path / "pose.png")
    assert_rendered(pixels, "exported 3-RPS pose")
    assert browser.count_near(pixels, viewer.AXIS_RGB[2], tol=60) > 30, "the platform frame's z axis is not drawn"


PROBE = """
<pre id="probe">waiting</pre>
<script>
function probe_read() {
  const find = (p) => viewer.scene_tree.find(p).object;
  return {platform_rgb: find(%(platform)s).material.color.toArray(),
          marker: find(["meshcat", "pkm", "sweep", "current"]).position.toArray(),
          frame: find(["meshcat", "pkm", "platform_frame"]).position.toArray()};
}
const probe_timer = setInterval(() => {
  const a = viewer.animator;
  if (!a || a.actions.length == 0) return;
  clearInterval(probe_timer);
  const out = [];
  a.play();
  for (const k of %(frames)s) { a.seek((k + 0.5) / %(fps)s); out.push(probe_read()); }
  a.pause();
  document.getElementById("probe").textContent = JSON.stringify(out);
}, 50);
</script>
"""


def test_animation_steps_through_poses_in_chromium(html_3rps, scene_3rps, sweeps, tmp_path):
    need_chromium()
    ds = sweeps["3rps"]
    cells = scene_3rps.animation_cells
    frames = [0, cells.size // 2, cells.size - 1]
    probe = PROBE % {
        "platform": json.dumps(["meshcat", "pinocchio", "visuals", "platform_0", "<object>"]),
        "frames": json.dumps(frames),
        "fps": 4.0,
    }
    page = tmp_path / "probe.html"
    page.write_text(html_3rps.read_text().replace("</body>", probe + "</body>"))
    dom = browser.dump_dom(page.as_uri(), budget_ms=6000)
    found = re.search(r'<pre id="probe">(.*?)</pre>', dom, re.S)
    assert found and found.group(1) != "waiting", "the animation did not load in the page"
    readings = json.loads(found.group(1))
    kappa = np.asarray(ds["kappa"].values).ravel()
    pose = np.asarray(ds["pose"].values).reshape(-1, 6)
    for k, reading in zip(frames, readings, strict=True):
        i = cells[k]
        np.testing.assert_allclose(
            reading["platform_rgb"],
            scene_3rps.colour_scale.rgb([kappa[i]])[0],
            atol=1e-6,
            err_msg=f"platform colour at frame {k}",
        )
        np.testing.assert_allclose(reading["marker"], scene_3rps.layout.positions[i], atol=1e-5)
        np.testing.assert_allclose(reading["frame"], pose[i, :3], atol=1e-5)
    assert not np.allclose(readings[0]["frame"], readings[-1]["frame"]), "the mechanism did not move"


def test_view_serves_the_live_page_until_interrupted(mechanisms, sweeps, tmp_path):
    """``view(model, sweep_path=...)`` as the CLI runs it: URL printed, page renders, Ctrl-C stops everything."""
    need_chromium()
    nc = tmp_path / "sweep.nc"
    save(sweeps["3rps"], nc)
    code = (
        f"import sys; from pkm_dhj.viewer import view; "
        f"sys.exit(view({str(MODELS / '3rps.urdf')!r}, sweep_path={str(nc)!r}))"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        url = None
        for line in proc.stdout:
            found = re.search(r"http://127\.0\.0\.1:\d+/static/", line)
            if found:
                url = found.group(0)
                break
        assert url, f"no URL printed: {proc.stderr.read() if proc.poll() is not None else ''}"
        port = urlparse(url).port
        assert listening_addresses(port) == ["127.0.0.1"]
        pixels = browser.screenshot(url, tmp_path / "live.png", budget_ms=8000)
        assert_rendered(pixels, "live server page")
        scale = viewer.colour_scale(sweeps["3rps"]["kappa"].values)
        assert browser.count_near(pixels, viewer.FAILED_RGB) > 50, "failed cells are not visible"
        assert browser.count_near(pixels, scale.rgb([scale.vmin])[0]) > 20, "the colour scale is not visible"
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=20) == 0, proc.stderr.read()
        assert refused(port), f"the server on port {port} outlived view()"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_view_html_writes_the_file_and_leaves_no_server(sweeps, tmp_path):
    nc, out = tmp_path / "sweep.nc", tmp_path / "view.html"
    save(sweeps["tricept"], nc)
    printed = io.StringIO()
    before = _server_children()
    assert viewer.view(None, sweep_path=nc, html=out, out=printed) == 0  # the model comes from the sweep
    assert out.exists() and out.stat().st_size > 500_000
    assert f"wrote {out}" in printed.getvalue()
    assert _server_children() == before, "a meshcat server is still running after --html"


def _server_children() -> set[int]:
    """Live child processes of this one that run the viewer's server."""
    pids = set()
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()
        if int(fields[1]) == os.getpid() and fields[0] != "Z" and b"pkm_dhj.viewer" in cmdline:
            pids.add(int(entry.name))
    return pids


def test_pose_on_a_sweep_uses_the_sweeps_settings(mechanisms):
    """The kappa shown for a pose over a sweep is computed as the sweep's (same rows and point set)."""
    from pkm_dhj.analysis import make_spec

    mech = mechanisms["3rps"]
    ds = sweep(mech, ["z=536.4mm:736.4mm:3", "theta=0:40deg:3", "psi=0:360deg:5"], spec=make_spec(mech, p=0.1))
    conf = pkm_dhj.solve_pose(mech, z=0.6364, theta=math.radians(20), psi=math.pi)
    scene = viewer.show_sweep(mech, ds, conf=conf, animate=False)
    try:
        assert scene.legend_lines and any(f"{conf.dexterity(p=0.1).kappa:.4g}" in line for line in scene.legend_lines)
    finally:
        scene.close()


def test_a_sweep_of_the_same_xacro_file_with_other_arguments_says_so(tmp_path, capsys):
    """view --sweep of a sweep made from the same xacro file with other --arg values: the message says what can
    differ (the arguments, the load options, the file) and how the sweep was made, not that the files differ."""
    from pkm_dhj.cli import main

    xacro = str(MODELS / "3rps.urdf.xacro")
    out = tmp_path / "a.nc"
    grid = ["--grid", "z=636.4mm", "--grid", "theta=0", "--grid", "psi=0:90deg:2"]
    assert main(["sweep", xacro, "--arg", "a=0.3", *grid, "-o", str(out), "--no-progress"]) == 0
    capsys.readouterr()
    assert main(["view", xacro, "--sweep", str(out), "--html", str(tmp_path / "a.html")]) == 2
    err = capsys.readouterr().err
    assert "the model expanded with other arguments (--arg)" in err and "--arg a=0.3" in err
    assert "the files differ" not in err
