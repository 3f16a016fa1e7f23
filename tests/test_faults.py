"""Fault injection: interrupted, killed, crowded and starved runs never damage an existing output.

A real ``pkm-dhj sweep`` process is started over an existing good output file
and signalled either while it computes (synchronised on its progress bar) or
while it writes (synchronised on the appearance of its temporary file in the
output folder).  Afterwards the previous output must open and equal what it
was, and (except after SIGKILL, which nothing can clean up after) no
temporary file may remain.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pkm_dhj.results import open_sweep

MODEL = str(Path(__file__).resolve().parent.parent / "models" / "3rps.urdf")
SMALL = ["--grid", "z=0.6:0.65:2", "--grid", "theta=0:10deg:2", "--grid", "psi=0:90deg:2"]
LARGE = ["--grid", "z=536.4mm:736.4mm:41", "--grid", "theta=0:40deg:81", "--grid", "psi=0:360deg:91"]  # 302k poses


def _run(args, **kw):
    return subprocess.run([sys.executable, "-m", "pkm_dhj", *args], capture_output=True, text=True, timeout=600, **kw)


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture
def good_output(tmp_path):
    """A folder with a finished small sweep ``out.nc`` and its digest."""
    out = tmp_path / "out.nc"
    done = _run(["sweep", MODEL, *SMALL, "-o", str(out), "--no-progress"])
    assert done.returncode == 0, done.stderr
    return out, _digest(out)


def _temporaries(folder: Path) -> list[Path]:
    return [p for p in folder.iterdir() if ".part" in p.name]


def _start_large(out: Path, progress: bool) -> subprocess.Popen:
    args = [sys.executable, "-m", "pkm_dhj", "sweep", MODEL, *LARGE, "-o", str(out)]
    args.append("--progress" if progress else "--no-progress")
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for_progress(proc: subprocess.Popen) -> None:
    """Block until the sweep has reported progress on its bar (it is computing)."""
    assert proc.stderr is not None
    seen = ""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        ch = proc.stderr.read(1)
        if not ch:
            break
        seen += ch
        if "pose/s" in seen or "kpose" in seen:
            return
    raise AssertionError(f"no progress seen: {seen[-500:]}")


def _wait_for_write(proc: subprocess.Popen, folder: Path) -> None:
    """Block until the sweep's temporary output file exists (it is writing)."""
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        if _temporaries(folder):
            return
        if proc.poll() is not None:
            raise AssertionError("the sweep ended before its write was seen")
        time.sleep(0.0005)
    raise AssertionError("no write seen")


STATUS = {signal.SIGINT: 130, signal.SIGTERM: 143, signal.SIGKILL: -signal.SIGKILL}


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL], ids=["SIGINT", "SIGTERM", "SIGKILL"])
@pytest.mark.parametrize("when", ["computing", "writing"])
def test_signal_leaves_the_previous_output(good_output, sig, when):
    out, before = good_output
    proc = _start_large(out, progress=when == "computing")
    try:
        if when == "computing":
            _wait_for_progress(proc)
        else:
            _wait_for_write(proc, out.parent)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == STATUS[sig], err[-2000:]
    if sig != signal.SIGKILL:
        lines = [line for line in err.replace("\r", "\n").splitlines() if line.startswith("pkm-dhj:")]
        assert lines and ("interrupted" in lines[-1] or "terminated" in lines[-1]), err[-2000:]
        assert "Traceback" not in err, err[-3000:]
        assert _temporaries(out.parent) == []
    assert _digest(out) == before
    assert open_sweep(out)["kappa"].shape == (2, 2, 2)


def test_workers_stop_promptly_on_ctrl_c(good_output):
    out, before = good_output
    args = [sys.executable, "-m", "pkm_dhj", "sweep", MODEL, *LARGE, "-o", str(out), "--progress", "--workers", "2"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stderr is not None
        seen = ""
        while "sweep 3rps" not in seen:  # the bar is up: the workers are being started
            ch = proc.stderr.read(1)
            assert ch, seen
            seen += ch
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130, err[-2000:]
    assert "Traceback" not in err and "BrokenPipe" not in err, err[-3000:]
    assert _digest(out) == before


def _children(pid: int) -> list[int]:
    """The processes whose parent is ``pid`` (read from /proc)."""
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except (OSError, IndexError):
                continue
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def _running(pid: int) -> bool:
    """Whether process ``pid`` exists and has not ended (a zombie, not reaped by an init that does not, has)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="parent-death signals are Linux's (prctl)")
def test_workers_end_with_a_parent_killed_by_sigkill(tmp_path):
    """A sweep with --workers 2 whose process is killed by SIGKILL (nothing can stop its workers then): the worker
    processes end with it, instead of computing their parts on, reparented to init, and printing tracebacks (the
    workers are slowed down, by a sleep before each batch, so that they would compute on for minutes)."""
    out = tmp_path / "orphans.nc"
    slowed = (
        "import sys, time; from pkm_dhj import workspace; solve = workspace._Sweeper._solve; "
        "workspace._Sweeper._solve = lambda self, *a, **k: (time.sleep(0.2), solve(self, *a, **k))[1]; "
        "from pkm_dhj.cli import main; sys.exit(main(sys.argv[1:]))"
    )
    grid = ["--grid", "z=0.6:0.65:10", "--grid", "theta=0:10deg:10", "--grid", "psi=0:90deg:4"]  # 200 poses a worker
    args = [sys.executable, "-c", slowed, "sweep", MODEL, *grid, "-o", str(out), "--no-progress", "--workers", "2"]
    args += ["--chunk", "1"]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    workers: list[int] = []
    try:
        deadline = time.monotonic() + 120
        while len(workers) < 2 and time.monotonic() < deadline and proc.poll() is None:
            workers = _children(proc.pid)
            time.sleep(0.02)
        assert len(workers) == 2, f"workers {workers}, status {proc.poll()}"
        time.sleep(0.5)  # (they are computing)
        assert all(_running(pid) for pid in workers)
        proc.kill()
        proc.wait(timeout=60)
        deadline = time.monotonic() + 5
        while any(_running(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(_running(pid) for pid in workers), "the workers outlived their parent"
        assert not out.exists()
    finally:
        proc.kill()
        for pid in workers:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(pid, signal.SIGKILL)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads the worker processes from /proc")
def test_a_killed_worker_stops_the_sweep_with_an_error(tmp_path):
    """A sweep worker killed by SIGKILL (as the system's out-of-memory killer does): the command ends at once with
    one line naming the worker and the signal (status 2), nothing written, instead of waiting for ever for the
    part the pool lost (the workers are slowed down, by a sleep before each batch, so that they would compute on
    for minutes)."""
    out = tmp_path / "killed.nc"
    slowed = (
        "import sys, time; from pkm_dhj import workspace; solve = workspace._Sweeper._solve; "
        "workspace._Sweeper._solve = lambda self, *a, **k: (time.sleep(0.2), solve(self, *a, **k))[1]; "
        "from pkm_dhj.cli import main; sys.exit(main(sys.argv[1:]))"
    )
    grid = ["--grid", "z=0.6:0.65:10", "--grid", "theta=0:10deg:10", "--grid", "psi=0:90deg:4"]
    args = [sys.executable, "-c", slowed, "sweep", MODEL, *grid, "-o", str(out), "--no-progress", "--workers", "2"]
    args += ["--chunk", "1"]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        workers: list[int] = []
        deadline = time.monotonic() + 120
        while len(workers) < 2 and time.monotonic() < deadline and proc.poll() is None:
            workers = [pid for pid in _children(proc.pid) if _running(pid)]
            time.sleep(0.02)
        assert len(workers) >= 2, f"workers {workers}, status {proc.poll()}"
        time.sleep(0.5)
        os.kill(workers[0], signal.SIGKILL)
        _, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    assert proc.returncode == 2, err
    lines = err.strip().splitlines()
    assert lines[-1].startswith(f"pkm-dhj: error: a sweep worker process (pid {workers[0]}) ended before its part"), err
    assert "killed by SIGKILL" in lines[-1] and "Traceback" not in err
    assert not out.exists()


def test_output_held_open_by_another_process(good_output):
    """A reader keeps the old file; the new one replaces it whole."""
    out, before = good_output
    reader = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; f = open(sys.argv[1], 'rb'); print('open', flush=True); "
            "time.sleep(60); sys.stdout.write(str(len(f.read())))",
            str(out),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert reader.stdout is not None and reader.stdout.readline().strip() == "open"
        done = _run(
            [
                "sweep",
                MODEL,
                "--grid",
                "z=0.6:0.65:3",
                "--grid",
                "theta=0:10deg:2",
                "--grid",
                "psi=0:90deg:2",
                "-o",
                str(out),
                "--no-progress",
            ]
        )
        assert done.returncode == 0, done.stderr
        assert open_sweep(out)["kappa"].shape == (3, 2, 2)
    finally:
        reader.kill()
        reader.wait()


def test_full_disk_leaves_the_previous_output(tmp_path):
    """On a small tmpfs (root only) a sweep too big for it fails with one line; the old file stays whole."""
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("needs root to mount a small tmpfs")
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(disk)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.decode().strip()}")
    try:
        out = disk / "out.nc"
        done = _run(["sweep", MODEL, *SMALL, "-o", str(out), "--no-progress"])
        assert done.returncode == 0, done.stderr
        before = _digest(out)
        grid = ["--grid", "z=0.6:0.65:5", "--grid", "theta=0:10deg:21", "--grid", "psi=0:90deg:21"]
        done = _run(["sweep", MODEL, *grid, "-o", str(out), "--no-progress"])
        assert done.returncode == 2, done.stderr
        errors = [line for line in done.stderr.splitlines() if line.startswith("pkm-dhj: error:")]
        assert len(errors) == 1 and "Traceback" not in done.stderr, done.stderr
        assert _digest(out) == before and _temporaries(disk) == []
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)


def test_output_naming_an_input_is_refused_before_work(tmp_path):
    model = tmp_path / "copy.urdf"
    shutil.copy(MODEL, model)
    before = _digest(model)
    done = _run(["sweep", str(model), *SMALL, "-o", str(model), "--no-progress"])
    assert done.returncode == 2 and "unknown format 'urdf'" in done.stderr
    assert _digest(model) == before
    disguised = tmp_path / "model.nc"
    shutil.copy(MODEL, disguised)
    done = _run(["sweep", str(disguised), *SMALL, "-o", str(disguised), "--no-progress"])
    assert done.returncode == 2 and "this is an input of the command" in done.stderr, done.stderr
    assert _digest(disguised) == before
