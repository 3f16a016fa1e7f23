"""Writing output files so that nothing is ever left half-written.

Every file the package writes (NetCDF sweeps, images, HTML pages, URDF
models) goes through :func:`atomic_output`: the writer fills a temporary file
in the target's folder, which is flushed to disk and then renamed over the
target in one step.  If anything fails or the run is interrupted (Ctrl-C,
SIGTERM, a full disk, an exception), the target keeps its previous content
and the temporary file is removed; only a SIGKILL can leave a temporary
``.NAME.*.part.EXT`` file behind, never a damaged target.

:func:`check_output` refuses a bad output path before any work starts.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path

from .errors import OptionError


def check_output(path: str | os.PathLike, formats: Iterable[str] | None = None, inputs: Iterable = ()) -> Path:
    """The output path, after refusing what would fail or destroy something, before any work.

    Refuses: a folder that does not exist or cannot be written, a path that is
    a folder, a format (suffix) not among ``formats``, and a path that names
    one of the ``inputs`` (a model, a pose list).
    """
    target = Path(path)
    if target.is_dir():
        raise OptionError(f"{path}: is a folder; give a file name")
    folder = target.resolve().parent
    if not folder.is_dir():
        raise OptionError(f"{path}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OptionError(f"{path}: the folder {folder} is not writable")
    suffix = target.suffix.lower().lstrip(".")
    if formats is not None:
        known = sorted(formats)
        if suffix not in known:
            raise OptionError(f"{path}: unknown format '{suffix or '(none)'}'; use one of {', '.join(known)}")
    for given in inputs:
        if given is None:
            continue
        with contextlib.suppress(OSError):
            if Path(given).exists() and target.exists() and os.path.samefile(given, target):
                raise OptionError(f"{path}: this is an input of the command ({given}); choose another output file")
    return target


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike) -> Iterator[Path]:
    """A temporary path to write instead of ``path``; renamed over it once the writer is done.

    The temporary file sits in the target's folder (so the rename is atomic)
    and keeps the target's suffix (so writers that go by the suffix work).
    On success it is fsynced, given the usual permissions (0666 less the
    umask) and renamed over the target, and the folder is fsynced; on any
    exception, KeyboardInterrupt and SystemExit included, it is removed and
    the exception goes on.
    """
    target = Path(path)
    folder = target.resolve().parent
    temporary: Path | None = None
    try:
        with signals_held():  # a Ctrl-C cannot fall between creating the file and knowing its name
            fd, name = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=f".part{target.suffix}", dir=folder)
            os.close(fd)
            temporary = Path(name)
            _PENDING.add(temporary)
        yield temporary
        with open(temporary, "rb+") as fh:
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, target)
        _PENDING.discard(temporary)
        _fsync_folder(folder)
    except BaseException:
        if temporary is not None:
            with contextlib.suppress(OSError):
                temporary.unlink()
        raise


_PENDING: set[Path] = set()  # temporaries not yet renamed into place


def remove_pending() -> None:
    """Remove every temporary output of this process that was not renamed into place.

    An interrupted writer (HDF5 under netCDF4) may still hold its file and
    write it once more when its objects are finalized, after the removal in
    :func:`atomic_output`; the command line calls this once the interrupted
    command has unwound, and at exit.
    """
    import gc

    gc.collect()
    for path in list(_PENDING):
        with contextlib.suppress(OSError):
            path.unlink()
        _PENDING.discard(path)


atexit.register(remove_pending)


@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back (delivered on exit) while a few steps must not be split."""
    import signal

    held = {signal.SIGINT, signal.SIGTERM}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write a text file atomically (UTF-8)."""
    with atomic_output(path) as temporary:
        temporary.write_text(text, encoding="utf-8")


def _fsync_folder(folder: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


__all__ = ["atomic_output", "check_output", "remove_pending", "signals_held", "write_text"]
