"""Bounded fuzzing of the readers: every failure is a pkm_dhj error (``PkmError``), never another exception.

Hypothesis, derandomized (the same examples on every run), about a minute in
all: the model loader (mutations of the bundled models: elements deleted,
duplicated or renamed, attributes deleted or given random numbers, random
bytes, truncation), the pose, actuator and grid parsers, the CSV pose reader
and the sweep reader (tampered datasets and corrupted bytes).
"""

from __future__ import annotations

import copy
import string
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lxml import etree

import pkm_dhj
from pkm_dhj import PkmError
from pkm_dhj.cli import parse_values, read_poses
from pkm_dhj.configuration import checked_task
from pkm_dhj.grid import check_axes, parse_axis
from pkm_dhj.results import open_sweep
from pkm_dhj.units import parse_pose

MODELS = Path(__file__).resolve().parent.parent / "models"
MODEL_NAMES = ("3rps", "3rps_tree", "tricept", "3rrr", "delta", "stewart", "3prs", "spm")
TEXTS = {name: (MODELS / f"{name}.urdf").read_text() for name in MODEL_NAMES}


def fuzz_settings(examples: int):
    return settings(
        derandomize=True,
        max_examples=examples,
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )


NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(-1e3, 1e3).map(lambda v: f"{v:.6g}"),
    st.sampled_from(["nan", "inf", "-inf", "1e309", "-0", "1e-320", "", " ", "abc", "0x10", "1_0", "1e300"]),
)
VALUE_TEXT = st.lists(NUMBERS, min_size=1, max_size=4).map(" ".join)
TAGS = ["link", "joint", "origin", "axis", "limit", "mimic", "parent", "child", "visual", "geometry", "foo"]
TAGS += [f"{{urn:pkm-dhj:1}}{t}" for t in ("closure", "actuated", "platform", "task", "jacobian")]


@st.composite
def mutated_model(draw):
    """A bundled model's text after one to three random edits, as text or as bytes."""
    name = draw(st.sampled_from(MODEL_NAMES))
    root = etree.fromstring(TEXTS[name].encode())
    edits = draw(st.integers(1, 3))
    tail: list[tuple] = []
    for _ in range(edits):
        elements = [e for e in root.iter() if isinstance(e.tag, str)][1:]
        element = elements[draw(st.integers(0, len(elements) - 1))]
        op = draw(st.sampled_from(["delete", "duplicate", "rename", "drop attribute", "number", "bytes", "truncate"]))
        if op == "delete":
            element.getparent().remove(element)
        elif op == "duplicate":
            element.addnext(copy.deepcopy(element))
        elif op == "rename":
            element.tag = draw(st.sampled_from(TAGS))
        elif op == "drop attribute" and element.attrib:
            del element.attrib[draw(st.sampled_from(sorted(element.attrib)))]
        elif op == "number" and element.attrib:
            element.set(draw(st.sampled_from(sorted(element.attrib))), draw(VALUE_TEXT))
        elif op in ("bytes", "truncate"):
            tail.append((op, draw(st.floats(0, 1)), draw(st.binary(min_size=1, max_size=8))))
    data = etree.tostring(root)
    for op, where, junk in tail:
        at = int(where * len(data))
        data = data[:at] + junk + data[at:] if op == "bytes" else data[:at]
    as_text = draw(st.booleans())
    return data.decode("utf-8", "replace") if as_text else data


@fuzz_settings(600)
@given(mutated_model())
def test_loader_fails_only_with_pkm_errors(model):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            mech = pkm_dhj.loads(model, source="fuzzed.urdf")
        except PkmError as exc:
            assert "fuzzed.urdf" in str(exc) or not isinstance(exc, pkm_dhj.ModelError)
            return
        pkm_dhj.make_spec(mech)


POSE_WORDS = st.text(alphabet=string.ascii_lowercase[:8] + "xyzpsithetaroll_" + "0123456789.eE+-=:, ", max_size=30)
ASSIGNMENT = st.one_of(
    POSE_WORDS,
    st.tuples(
        st.sampled_from(["z", "theta", "psi", "x", "yaw", "leg1_P", "leg2_P", "leg3_P", "q", ""]),
        st.one_of(NUMBERS, NUMBERS.map(lambda v: v + "deg"), NUMBERS.map(lambda v: v + "mm"), st.text(max_size=8)),
    ).map("=".join),
)


@fuzz_settings(600)
@given(st.lists(ASSIGNMENT, max_size=5), ASSIGNMENT)
def test_pose_and_grid_parsers_fail_only_with_pkm_errors(mechanisms, items, grid):
    mech = mechanisms["3rps"]
    try:
        checked_task(mech, parse_pose(items))
    except PkmError:
        pass
    try:
        parse_values(mech, items)
    except PkmError:
        pass
    try:
        axis = parse_axis(grid.replace(",", ":", 2))
        check_axes(mech, [axis])
    except PkmError:
        pass


CSV_FIELD = st.one_of(NUMBERS, st.sampled_from(["z", "theta", "psi", "x", ""]), st.text(max_size=6))
CSV_TEXT = st.lists(st.lists(CSV_FIELD, max_size=5).map(",".join), max_size=6).map("\n".join)


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@pytest.mark.filterwarnings("ignore:.*are not task coordinates")  # (columns of random names, warned of)
@fuzz_settings(400)
@given(
    st.one_of(
        st.tuples(st.just("z,theta,psi\n"), CSV_TEXT).map("".join).map(str.encode),
        CSV_TEXT.map(str.encode),
        st.binary(max_size=200),
        st.tuples(st.just(b"\xef\xbb\xbfz,theta,psi\n"), st.binary(max_size=40)).map(b"".join),
    )
)
def test_csv_reader_fails_only_with_pkm_errors(mechanisms, scratch, data):
    path = scratch / "poses.csv"
    path.write_bytes(data)
    try:
        poses = read_poses(mechanisms["3rps"], str(path))
    except PkmError as exc:
        assert str(path) in str(exc)
        return
    assert poses.ndim == 2 and poses.shape[1] == 3 and np.all(np.isfinite(poses))


@pytest.fixture(scope="module")
def small_sweep(scratch):
    from pkm_dhj.workspace import save, sweep

    path = scratch / "good.nc"
    save(sweep(pkm_dhj.load(MODELS / "3rps.urdf"), ["z=0.55:0.65:3", "theta=0:0.2:2", "psi=0:0:1"]), path)
    with xr.open_dataset(path) as ds:
        return path, ds.load()


@st.composite
def tampered_sweep(draw, ds):
    ds = ds.copy(deep=True)
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["drop", "drop attribute", "attribute", "values", "cell", "dtype", "transpose"]))
        names = sorted(map(str, ds.variables))
        if op == "drop" and names:
            ds = ds.drop_vars(draw(st.sampled_from(names)))
        elif op == "drop attribute" and ds.attrs:
            del ds.attrs[draw(st.sampled_from(sorted(ds.attrs)))]
        elif op == "attribute":
            key = draw(st.sampled_from(["model_sha256", "orientation", "method", "p", "beta", "task_coordinates"]))
            ds.attrs[key] = draw(st.one_of(NUMBERS, st.floats(allow_nan=True), st.text(max_size=8)))
        elif op in ("values", "cell", "dtype", "transpose"):
            data_names = sorted(map(str, ds.data_vars))
            if not data_names:
                continue
            name = draw(st.sampled_from(data_names))
            values = np.array(ds[name].values)
            if op == "values" and values.dtype.kind in "fiu":
                values = np.full(values.shape, draw(st.floats(allow_nan=True, allow_infinity=True)))
            elif op == "cell" and values.dtype.kind in "fiu" and values.size:
                flat = values.reshape(-1).astype(float)
                flat[draw(st.integers(0, flat.size - 1))] = draw(st.floats(allow_nan=True, allow_infinity=True))
                values = flat.reshape(values.shape)  # integer codes become floating point: also a tampering
            elif op == "dtype":
                with np.errstate(invalid="ignore"):  # NaN cast to integers: whatever comes out is a tampering
                    values = values.astype(draw(st.sampled_from(["float64", "int8", "int64", "U3"])), copy=True)
            elif op == "transpose" and values.ndim > 1:
                ds[name] = ds[name].transpose(*reversed(ds[name].dims))
                continue
            ds[name] = (ds[name].dims, values, ds[name].attrs)
    return ds


@fuzz_settings(150)
@given(st.data())
def test_sweep_reader_refuses_tampered_sweeps_with_pkm_errors(small_sweep, scratch, data):
    _, good = small_sweep
    ds = data.draw(tampered_sweep(good))
    path = scratch / "tampered.nc"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ds.to_netcdf(path)
    except Exception:  # a dataset netCDF cannot store is no test of the reader
        return
    try:
        open_sweep(path)
    except PkmError as exc:
        assert str(path) in str(exc)


@fuzz_settings(100)
@given(st.lists(st.tuples(st.floats(0, 1, exclude_max=True), st.integers(0, 255)), min_size=1, max_size=20))
def test_sweep_reader_fails_on_corrupted_files_only_with_pkm_errors(small_sweep, scratch, flips):
    good, _ = small_sweep
    data = bytearray(good.read_bytes())
    for where, value in flips:
        data[int(where * len(data))] = value
    path = scratch / "corrupted.nc"
    path.write_bytes(bytes(data))
    try:
        open_sweep(path)
    except PkmError as exc:
        assert str(path) in str(exc)
