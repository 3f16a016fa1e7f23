"""Compiling the kernels ahead of use, and knowing cheaply whether they are compiled.

numba compiles a kernel on its first call and caches it on disk; compiling
them all from scratch takes :data:`COMPILE_ESTIMATE` (2-core
machine), loading them from the cache about half a second.  :func:`warm`
runs every kernel on a tiny five-bar (written here, so that it works from an
installed package without the bundled models), then writes a marker file
beside numba's cache files.  The marker's name holds a hash of the package
version, the numba and Python versions and the files that define the kernels
(contents, sizes and times, which numba's own cache check reads), so that it is missing
whenever numba will compile: before the first use of an installation, and
after any edit of a kernel file.

numba checks a cached kernel against the source file that defines it only, not
against the files of the helpers it calls: after an edit of ``linalg.py`` the
kernels of ``pose.py`` would load stale from the cache.  :func:`warm`
therefore deletes this package's cache files whenever the marker is missing,
and compiles everything again.
"""

from __future__ import annotations

import hashlib
import os
import sys
import time
from pathlib import Path
from typing import TextIO

# measured from an empty cache: 70-85 s on the 2-core development machine, 130-170 s on a slower host of its kind
COMPILE_ESTIMATE = "one to three minutes"
NOTICE = f"compiling the kernels (once per installation, {COMPILE_ESTIMATE} on 2 cores)..."
# the files whose numba cache entries are this package's
MODULES = ("linalg", "svd", "pose", "dexterity", "bordered", "loops", "sweeps")
MARKER_PREFIX = "pkm_dhj-kernels-"

# A planar five-bar (2 DOF): base joints A1 = (-0.1, 0), A2 = (0.1, 0), elbows (-0.2, 0.2) and (0.2, 0.2),
# end point P = (0, 0.3) [m]; the second distal link closes on the first at P (a revolute closure).
FIVE_BAR = """<?xml version="1.0"?>
<robot name="warm_up_five_bar" xmlns:pkm="urn:pkm-dhj:1">
  <link name="base"/>
  <link name="crank1"/><link name="rod1"/><link name="end"/>
  <link name="crank2"/><link name="rod2"/><link name="tip2"/>
  <joint name="a1" type="revolute"><parent link="base"/><child link="crank1"/><origin xyz="-0.1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="b1" type="revolute"><parent link="crank1"/><child link="rod1"/><origin xyz="-0.1 0.2 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="end" type="fixed"><parent link="rod1"/><child link="end"/><origin xyz="0.2 0.1 0"/></joint>
  <joint name="a2" type="revolute"><parent link="base"/><child link="crank2"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="b2" type="revolute"><parent link="crank2"/><child link="rod2"/><origin xyz="0.1 0.2 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="tip2" type="fixed"><parent link="rod2"/><child link="tip2"/><origin xyz="-0.2 0.1 0"/></joint>
  <pkm:closure name="P" type="revolute" frame1="tip2" frame2="end" axis="0 0 1"/>
  <pkm:actuated joint="a1"/><pkm:actuated joint="a2"/>
  <pkm:platform link="rod1" reference="end"/>
  <pkm:task coordinates="x y" orientation="rpy"/>
  <pkm:jacobian rows="$0,10 $0,20"/>
</robot>
"""


def kernels() -> list:
    """The compiled entry points (numba dispatchers), in the order :func:`warm` first runs them."""
    from . import dexterity, loops, pose, sweeps

    return [
        pose.newton,
        pose.continuation,
        pose.walk,
        dexterity.evaluate_limbs,
        loops.evaluate_graph,
        sweeps.extrapolate_slices,
        sweeps.warm_checks,
        sweeps.store_cells,
    ]


def cache_folder() -> Path | None:
    """Where numba keeps the kernels' cache files (the package's ``__pycache__``, or below
    ``NUMBA_CACHE_DIR`` / the user's cache folder where that is not writable); None if unknown."""
    try:
        return Path(kernels()[0].stats.cache_path)
    except Exception:  # caching unavailable, or numba's internals changed
        return None


def sources_key() -> str:
    """Hash of what decides whether numba's cached kernels are current (the files that define kernels and
    their helpers; the tables they take are checked by numba, through the argument types)."""
    import numba

    from .. import __version__

    h = hashlib.sha256(f"{__version__} numba {numba.__version__} {sys.version}".encode())
    for module in MODULES:
        path = Path(__file__).with_name(f"{module}.py")
        stat = path.stat()
        h.update(f"{path.name} {stat.st_size} {stat.st_mtime}".encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:20]


def marker() -> Path | None:
    """The marker file written after a complete warm-up of the current sources (None: no cache folder)."""
    folder = cache_folder()
    return None if folder is None else folder / f"{MARKER_PREFIX}{sources_key()}.ready"


def ready() -> bool:
    """Whether every kernel of the current sources is in numba's disk cache (the warm-up marker exists)."""
    path = marker()
    return path is not None and path.is_file()


def _forget(folder: Path) -> None:
    """Delete this package's numba cache files and old markers in ``folder`` (see the module docstring)."""
    for path in folder.glob("*"):
        stale_kernel = path.suffix in (".nbi", ".nbc") and path.name.split(".", 1)[0] in MODULES
        if stale_kernel or path.name.startswith(MARKER_PREFIX):
            try:
                path.unlink()
            except OSError:
                pass


def warm(stream: TextIO | None = None) -> float:
    """Compile every kernel, or load it from numba's disk cache, on a tiny model; returns the seconds taken.

    With a ``stream``, one line is written to it before a compilation (not
    before a load from the cache) and one after it, with the time.  Where the
    cache folder is not writable the kernels still run, compiled again in
    every session; the line after says so.
    """
    return _warm(stream)[0]


def command() -> int:
    """``pkm-dhj compile``: compile the kernels now (or load them), one line before and one after."""
    from . import enabled

    if not enabled():
        print("the compiled path is off (numba is missing or PKM_DHJ_COMPILED=0): nothing to compile")
        return 0
    elapsed, compiled_now = _warm(sys.stdout)
    if not compiled_now:
        print(f"the kernels are compiled already: loaded from the cache in {elapsed:.1f} s ({cache_folder()})")
    return 0


def _warm(stream: TextIO | None) -> tuple[float, bool]:
    """:func:`warm`; also whether it compiled (rather than loaded from the cache)."""
    from .. import compiled

    compiled._checked = True  # (this is the process's check: the first kernel call must not warm up again)
    import pkm_dhj

    from ..workspace import sweep
    from . import enabled

    if not enabled():
        return 0.0, False
    path = marker()
    compiling = path is None or not path.is_file()
    if compiling:
        if path is not None and not any(kernel.signatures for kernel in kernels()):
            _forget(path.parent)  # (not under kernels this process has already loaded)
        if stream is not None:
            print(NOTICE, file=stream, flush=True)
    t0 = time.perf_counter()
    mech = pkm_dhj.loads(FIVE_BAR, source="pkm_dhj.compiled.warmup.FIVE_BAR")
    conf = pkm_dhj.solve_pose(mech, x=0.01, y=0.31)  # continuation from q = 0
    conf.dexterity()
    conf.dexterity(derivation="graph")  # J from the loop equations (loops.evaluate_graph)
    pkm_dhj.solve_pose(mech, start=conf, x=0.012, y=0.311)  # Newton from a given pose
    sweep(mech, ["x=10mm:12mm:2", "y=310mm:311mm:2"], progress=False)  # warm-started batches (a sweep)
    for kernel in kernels():
        if not kernel.signatures:
            raise RuntimeError(f"the warm-up did not reach the kernel {kernel.py_func.__name__}")
    elapsed = time.perf_counter() - t0
    if compiling:
        problem = _write(path)
        if stream is not None:
            where = f"cached in {path.parent}" if problem is None and path is not None else problem
            print(f"compiled the kernels in {elapsed:.0f} s ({where})", file=stream, flush=True)
    return elapsed, compiling


def _write(path: Path | None) -> str | None:
    """Write the marker; a sentence on what went wrong, or None."""
    if path is None:
        return "numba cannot cache them here: they will be compiled in every session"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(f"pkm_dhj kernels compiled {time.strftime('%Y-%m-%d %H:%M:%S')} by pid {os.getpid()}\n")
    except OSError as exc:
        return f"the cache folder {path.parent} is not writable ({exc.strerror}): set NUMBA_CACHE_DIR to a writable one"
    return None
