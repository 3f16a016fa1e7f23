"""Workspace sweeps: J_pa conditioning over grids or lists of task poses (the scheduling).

A sweep solves every pose (warm-started from its neighbour), evaluates J_pa
and returns an ``xarray.Dataset`` labelled by the task coordinates, in SI
units, with a status per cell: cells that are not ok have NaN kappa and say
why (``status`` codes, see :data:`pkm_dhj.analysis.STATUS`).  The grid axes
are parsed by :mod:`pkm_dhj.grid`; the dataset's schema, its NetCDF files and
the figures of merit are in :mod:`pkm_dhj.results` (re-exported here).

Warm start: the grid is swept along its shortest axis; every slice starts
from the solutions of the previous slices, extrapolated cell by cell (constant,
linear, quadratic or cubic, as far as the previous solutions are valid: on a
grid of 20 steps a cubic prediction is close enough for one Newton step).  The first
slice is swept the same way along its own shortest axis, down to a line of
poses solved by continuation from the reference configuration (on the compiled
path: its first pose, the others walked along the line from it, see
``_Sweeper.solve_cells``).  A cell whose
Newton solve fails, moves a joint by more than one step limit from its
prediction, or ends past a joint limit, in another working mode or at a singular
pose (where no mode code tells its branch), is redone by continuation from q = 0:
a failed or singular cell's status is the one ``solve_pose`` and ``.dexterity()`` give
there, an ok cell is in the reference working mode.  Poses are solved and
evaluated in batches of ``chunk_size`` (by default 1024 on the numpy path, 4096
on the compiled one, whose per-batch cost is Python's and so worth spreading
over more poses), so working memory is bounded by the batch; the result arrays
take about ``8 (f + ndof + 9)`` bytes per pose.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from .analysis import STATUS, DhjSpec, evaluate, reference_mode, spec_for
from .engine import EngineError
from .errors import CoordinateError, OptionError
from .files import signals_held
from .grid import Axis, check_axes, parse_axis
from .paths import retry_mode_changes
from .results import coordinate_attrs, figures_of_merit, make_dataset, open_sweep, save, spec_of
from .rotations import rodrigues, vee_antisym
from .solve import PoseState, SolveResult, system
from .units import coordinate_kind, reduce_angles

if TYPE_CHECKING:
    from .mechanism import Mechanism

# the statuses of a warm-started cell that is solved again from q = 0 (analysis.STATUS): another working mode, or
# a singular pose (no mode code to check its branch by)
AGAIN_CODES = tuple(k for k, name in enumerate(STATUS) if name.startswith("singular-") or name == "mode-change")
CHUNK_SIZE = 1024  # poses solved in one batch (numpy is fastest on batches of ~1000 small matrices)
COMPILED_CHUNK_SIZE = 4096  # ... on the compiled path (a batch's Python costs ~0.1 ms whatever its size)
POSE_TURN_MARGIN = 1e-9  # stored pose angles beyond a turn by more than this share of it are reduced
JUMP_LIMIT = 1.0  # a warm start that moves a joint by more than one Newton step limit is redone by continuation
SWEEP_TOL = 1e-12  # closure residual accepted in sweeps [m or rad], times max(1, model size): that of single poses


class _Sweeper:
    """Solves and evaluates a grid slice by slice."""

    def __init__(
        self,
        mech: Mechanism,
        spec: DhjSpec,
        axes: list[Axis],
        chunk_size: int | None,
        progress,
        tol: float | None = None,
        poses: np.ndarray | None = None,
    ):
        self.mech, self.spec, self.axes = mech, spec, axes
        self.poses = poses  # an explicit list of task poses (P, f) instead of the grid of ``axes``
        self.tol = SWEEP_TOL * max(1.0, mech.length_scale) if tol is None else tol
        self.sys = system(mech, "inverse")
        self.mode = reference_mode(mech, spec)  # sign of det(J_pa) in the reference configuration's mode
        self.progress = progress
        shape = tuple(len(a.values) for a in axes)
        self.shape = shape
        # the values solved: an angle beyond a full turn less whole turns, as a single pose solves it (the grid's
        # values, which label the axes, are kept)
        self._solved_values = [
            reduce_angles(a.values) if coordinate_kind(a.name) == "angle" else a.values for a in axes
        ]
        n = int(np.prod(shape))
        f, ndof = mech.f, mech.kinematics.ndof
        self.kappa = np.full(n, np.nan)
        self.sv = np.full((n, f), np.nan)
        self.status = np.zeros(n, np.int8)
        self.residual = np.full(n, np.nan)
        self.joints = np.full((n, ndof), np.nan)
        self.pose = np.full((n, 6), np.nan)
        from . import compiled

        self.warm = compiled.warm_batches(self, JUMP_LIMIT)  # the compiled warm batches, where they apply
        self.chunk_size = batch_size(chunk_size, self.warm is not None)

    def task_values(self, flat_index: np.ndarray) -> np.ndarray:
        """Task coordinates (n, f) of cells given by flat index: grid points, or rows of the pose list."""
        if self.poses is not None:
            return self.poses[flat_index]
        multi = np.unravel_index(flat_index, self.shape)
        values = np.empty((len(flat_index), self.mech.f))
        for axis_values, name, idx in zip(self._solved_values, (a.name for a in self.axes), multi):
            values[:, self.mech.task.index(name)] = axis_values[idx]
        return values

    def solve_cells(
        self,
        cells: np.ndarray,
        start: PoseState | None,
        cold: np.ndarray | None = None,
        lines: tuple[int, int] = (1, 1),
    ):
        """Solve the given flat cells from ``start``; ``cold`` cells (or all, without start) from q = 0.

        Without ``start``, on a grid, the cells are a line (a sweep's first): on the compiled path its first
        cell from q = 0, the others each from the one before it (``compiled.sweeps.WarmBatches.walk``, where
        the joints' limits allow, ``compiled.sweeps.walkable``); the poses of a list (``sweep_poses``) need not
        be neighbours, each from q = 0.

        ``start``: the caller's own poses (solved in place where one batch takes them all); ``lines``: the
        cells run along grid lines of ``lines[0]`` cells, ``lines[1]`` lines to a plane (consecutive cells of a
        line are neighbours, and so are the first cells of consecutive lines of a plane: the compiled path
        carries predictions' errors over to the next cell, ``compiled.sweeps.carry_codes``).
        Returns the solved states and which of them are valid starting points.
        """
        states, valid = [], []
        carry = None if self.warm is None else self.warm.carry_codes(len(cells), lines)
        for lo in range(0, len(cells), self.chunk_size):
            part = slice(lo, lo + self.chunk_size)
            n = len(cells[part])
            if start is None and self.warm is not None and self.warm.walks and self.poses is None:  # (walked)
                st, ok = self.warm.walk(cells[part])
            else:
                if start is None:
                    guess, cold_part = self.sys.reference_state(n), np.ones(n, bool)
                else:
                    guess = start if n == len(cells) else start.take(part)
                    cold_part = np.zeros(n, bool) if cold is None else cold[part]
                st, ok = self._solve(cells[part], guess, cold_part, None if carry is None else carry[part])
            states.append(st)
            valid.append(ok)
            if self.progress is not None:
                self.progress.update(n)
        return PoseState.concatenate(states), np.concatenate(valid)

    def _solve(self, cells: np.ndarray, guess: PoseState, cold: np.ndarray, carry: np.ndarray | None):
        if self.warm is not None and not cold.all():
            return self.warm.solve(cells, guess, cold, carry)
        values = self.task_values(cells)
        sys = self.sys
        if cold.all():
            result = sys.solve_from_reference(values, tol=self.tol)
            redo = cold
        else:
            state = guess.take(slice(None))
            sys.set_task(state, values)
            result = sys.solve(state, tol=self.tol)
            # Continuation from q = 0 where there was no neighbour to start from, where Newton failed, where
            # it jumped far from the prediction (it may have left the assembly mode), or where it ended past a
            # joint limit (a pose there has no mode code to check its branch by: it may be another branch's,
            # next to the reference one's within the limits)
            jump = np.abs(result.state.theta - guess.theta)[:, sys.free_dofs] / sys.clamp[: len(sys.free_dofs)]
            redo = cold | ~result.converged | (jump.max(axis=1, initial=0.0) > JUMP_LIMIT)
            if result.limit_violation is not None:
                redo |= result.converged & (result.limit_violation >= 0)
            if redo.any():
                idx = np.flatnonzero(redo)
                result.put(idx, sys.solve_from_reference(values[idx], tol=self.tol))
        self._evaluate(cells, result, redo)
        return result.state, result.converged.copy()

    def _evaluate(self, cells: np.ndarray, result: SolveResult, from_reference: np.ndarray) -> None:
        """J_pa of a solved batch, stored; cells found in another working mode, or singular, are solved again
        from q = 0 first (a singular pose has no mode code to check its branch by), but for those solved from
        q = 0 already (``from_reference``).

        Done as each batch is solved, so that the slices the next ones are
        predicted from hold the redone (reference-mode) solutions.
        """
        mode = self.mode if self.mode >= 0 else None
        batch = evaluate(self.mech, self.spec, result, want_J_pa=False, reference_mode=mode)
        # cells found in another mode, or singular: redone from the reference; still in another: mode-change
        other = np.flatnonzero(np.isin(batch.code, AGAIN_CODES) & ~from_reference)
        if other.size:
            redo = self.sys.solve_from_reference(self.task_values(cells[other]), tol=self.tol)
            result.put(other, redo)
            again = evaluate(self.mech, self.spec, redo, want_J_pa=False, reference_mode=mode)
            batch.put(other, again)
        # still in another mode: the paths moving one coordinate at a time, where one reaches the reference mode
        retried = retry_mode_changes(
            self.mech, self.spec, lambda k: self.task_values(cells[k]), self.tol, mode, batch.code
        )
        if retried is not None:
            idx, solved, again = retried
            result.put(idx, solved)
            batch.put(idx, again)
        self.kappa[cells] = batch.kappa
        self.sv[cells] = batch.singular_values
        self.status[cells] = batch.code
        self.residual[cells] = result.residual
        ok = result.converged
        self.joints[cells[ok]] = result.state.theta[ok]
        self.pose[cells[ok]] = result.state.coords[ok]

    def run(self) -> None:
        """Sweep the grid, its shortest axis leading (so batches are as large as possible)."""
        order = sorted(range(len(self.shape)), key=lambda k: self.shape[k])
        cells = np.arange(int(np.prod(self.shape))).reshape(self.shape).transpose(order)
        self._sweep(cells, None, None, collect=False)
        # the angles of the poses stored, task and parasitic, within a turn as a single pose's (a warm start may
        # carry a parasitic angle a whole turn on where its task angle was reduced); not those at a turn to
        # rounding (phi = -psi at psi = 360 deg), which either path may give a last digit above or below it
        self.pose[:, 3:] = reduce_angles(self.pose[:, 3:], 1.0 + POSE_TURN_MARGIN)

    def _sweep(self, cells: np.ndarray, start: PoseState | None, cold: np.ndarray | None, collect: bool = True):
        """Sweep an N-d block of cells along its first axis, each slice predicted from the previous ones.

        Returns the solved states of the whole block in C order and their validity (when ``collect``).
        """
        if cells.ndim == 1:
            return self.solve_cells(cells, start, cold)
        m = cells[0].size
        first = self._sweep(
            cells[0], None if start is None else start.take(slice(0, m)), None if cold is None else cold[:m]
        )
        kept = [first] if collect else []
        history = [first]  # the last four solved slices with their validity, oldest first
        for k in range(1, cells.shape[0]):
            guess, cold_k = _extrapolate(history, self.sys) if self.warm is None else self.warm.extrapolate(history)
            lines = (cells.shape[-1], cells.shape[-2] if cells.ndim > 2 else 1)  # (a slice's lines: its last axis)
            history = history[-3:] + [self.solve_cells(cells[k].ravel(), guess, cold_k, lines)]
            if collect:
                kept.append(history[-1])
        if not collect:
            return None
        return PoseState.concatenate([st for st, _ in kept]), np.concatenate([v for _, v in kept])


def _extrapolate(history: list[tuple[PoseState, np.ndarray]], sys) -> tuple[PoseState, np.ndarray]:
    """Predict the next slice from the last solved ones (oldest first), cell by cell.

    A cell uses the polynomial (constant, linear, quadratic or cubic) allowed by the
    number of its trailing valid solutions; cells whose last solution failed
    are returned as ``cold`` (to be solved from q = 0).
    """
    states = [st for st, _ in history]
    valid = np.stack([v for _, v in history])  # (h, n)
    run = np.zeros(valid.shape[1], int)  # trailing valid count
    alive = np.ones(valid.shape[1], bool)
    for v in valid[::-1]:
        alive &= v
        run += alive
    last = states[-1]
    guess = last.take(slice(None))
    order_of = np.minimum(run, max(_EXTRAPOLATE))  # the polynomial order of each cell (1: constant)
    for order in (2, 3, 4):
        use = order_of == order
        if not use.any():
            continue
        every = bool(use.all())  # (the common case: no masked copies)
        hist = states[-order:]
        for name in ("theta", "p", "angles"):
            values = [getattr(h, name) if every else getattr(h, name)[use] for h in hist]
            value = _EXTRAPOLATE[order](*values)
            if every:
                setattr(guess, name, value)
            else:
                getattr(guess, name)[use] = value
    use = run >= 2
    if sys.local_rotation and use.any():  # repeat the last relative rotation, as an exact rotation
        step = vee_antisym(last.R[use] @ np.swapaxes(states[-2].R[use], 1, 2))
        guess.R[use] = rodrigues(step) @ last.R[use]
    # (R of an angle-parametrised pose is not predicted: setting the task coordinates computes it from the angles)
    return guess, run == 0


def _linear(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The next value on the line through a, b (equally spaced)."""
    out = b * 2.0
    out -= a
    return out


def _quadratic(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The next value on the parabola through a, b, c (equally spaced): a - 3 b + 3 c."""
    out = c - b
    out *= 3.0
    out += a
    return out


def _cubic(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The next value on the cubic through a, b, c, d (equally spaced): 4 (b + d) - 6 c - a."""
    out = b + d
    out *= 4.0
    out -= 6.0 * c
    out -= a
    return out


_EXTRAPOLATE: dict[int, Callable[..., np.ndarray]] = {2: _linear, 3: _quadratic, 4: _cubic}


def _run_block(args):
    """Worker entry: sweep one block of the grid (the last axis split between workers), counting its poses in the
    count shared with the parent (:func:`_worker_init`), batch by batch, for its progress bar."""
    source, xml, overrides, spec, axes, chunk_size = args
    from .model import reload

    mech = reload(xml, source, **overrides)
    return sweep_arrays(mech, spec, axes, chunk_size, progress=_WORKER_PROGRESS)


def _positive_whole(value, name: str, default: str | None = None) -> int:
    """``value`` as an int, refused unless a whole number of at least 1 (bools and floats too); ``default``: what
    None means, for the message, where the caller takes None."""
    import numbers

    if isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_)) and int(value) >= 1:
        return int(value)
    expected = "a positive whole number" + (f" or None ({default})" if default is not None else "")
    raise OptionError(f"{name} must be {expected}, not {value!r:.60}")


def _check_progress(progress) -> None:
    """Refuse a ``progress`` that is not True, False or None (a text such as ``"no"`` would show a bar)."""
    if progress is not None and not isinstance(progress, (bool, np.bool_)):
        raise OptionError(
            f"progress must be True, False or None (a bar when stderr is a terminal), not {progress!r:.60}"
        )


def _grid_axis(mech: Mechanism, item, k: int) -> Axis:
    """``axes[k]`` of :func:`sweep` as an :class:`Axis`: a text ``NAME=START:STOP:COUNT``, an Axis, or a
    ``(name, values)`` pair of numbers [SI] (an Axis checks them); anything else refused by its place."""
    if isinstance(item, str):
        return parse_axis(item)
    if isinstance(item, Axis):
        return item
    try:
        name, values = item
    except (TypeError, ValueError):
        raise CoordinateError(
            f"{mech.label}: axes[{k}] must be a text 'NAME=START:STOP:COUNT', an Axis or a (name, values) pair, "
            f"not {item!r:.60}"
        ) from None
    if not isinstance(name, str):
        raise CoordinateError(
            f"{mech.label}: axes[{k}]: the name of a (name, values) pair must be a task coordinate "
            f"({' '.join(mech.task)}), not {name!r:.40}"
        )
    try:
        texts = [v for v in np.asarray(values, dtype=object).ravel() if isinstance(v, (str, bytes))]
    except (TypeError, ValueError):
        texts = []
    if isinstance(values, (str, bytes)) or texts:
        text = values if isinstance(values, (str, bytes)) else texts[0]
        items = [values] if isinstance(values, (str, bytes)) else np.asarray(values, dtype=object).ravel()
        written = f"{name}={','.join(str(v) for v in items)}"
        raise CoordinateError(
            f"{mech.label}: grid axis '{name}': the values of a (name, values) pair must be numbers [SI: m or rad], "
            f"not the text {text!r:.40}; give values with units as a text axis instead: {written!r:.80}"
        )
    return Axis(name, values)


def batch_size(chunk_size: int | None, compiled: bool) -> int:
    """Poses per solver batch: ``chunk_size``, or by default :data:`CHUNK_SIZE` on the numpy path and
    :data:`COMPILED_CHUNK_SIZE` on the compiled one."""
    if chunk_size is not None:
        return int(chunk_size)
    return COMPILED_CHUNK_SIZE if compiled else CHUNK_SIZE


def _spec_of(mech: Mechanism, spec: DhjSpec | None, options: dict) -> DhjSpec:
    """``spec`` (checked for ``mech``), or the spec of ``make_spec(mech, **options)``; not both."""
    from .mechanism import require_mechanism

    require_mechanism(mech, "sweep")
    return spec_for(mech, spec, options)


def sweep_arrays(mech: Mechanism, spec: DhjSpec, axes: list[Axis], chunk_size: int | None = None, progress=None):
    """The result arrays of a sweep over the grid of ``axes``, without a dataset.

    Returns ``(kappa, singular_values, status, residual, joints, pose)``, flat
    in C order of the axes (one block of a design study or of a streamed sweep).
    ``progress``: an object whose ``update(n)`` is called as each batch of n poses is solved (a tqdm bar).
    """
    sweeper = _Sweeper(mech, spec, axes, chunk_size, progress)
    sweeper.run()
    return sweeper.kappa, sweeper.sv, sweeper.status, sweeper.residual, sweeper.joints, sweeper.pose


def sweep(
    mech: Mechanism,
    axes,
    spec: DhjSpec | None = None,
    chunk_size: int | None = None,
    workers: int = 1,
    progress: bool | None = None,
    **options,
):
    """kappa(J_pa) over the Cartesian product of ``axes``; returns an ``xarray.Dataset``.

    Args:
        mech: the mechanism.
        axes: list of :class:`Axis` (or ``(name, values)`` pairs, or strings
            ``"z=536.4mm:736.4mm:21"``), one per task coordinate, in the order of
            the dataset's dimensions.
        spec: how J_pa is formed (default: the model's, see :func:`make_spec`).
        chunk_size: largest number of poses solved in one batch (default: 1024 on the numpy path, 4096
            on the compiled one).
        workers: processes to use (the last axis is split between them: no more processes than its values, a
            warning says when fewer are started, and another when more than the CPU cores this process may use);
            1, the default, sweeps in this process.
        progress: show a progress bar (default: when stderr is a terminal).
        options: :func:`make_spec`'s keywords (``method``, ``rows``, ``motion``, ``p``, ``beta``,
            ``independent``, ``systematic``) instead of ``spec``, e.g. ``sweep(mech, grid, p=0.1)``.

    Raises:
        OptionError: ``chunk_size`` not a positive whole number or None, ``workers`` not a positive whole
            number, ``progress`` not True, False or None.
        CoordinateError: an axis that is not one of the forms above, or does not fit the mechanism.
    """
    spec = _spec_of(mech, spec, options)
    if chunk_size is not None:
        chunk_size = _positive_whole(chunk_size, "sweep: chunk_size", "the solver path's batch size")
    workers = _positive_whole(workers, "sweep: workers")
    _check_progress(progress)
    if isinstance(axes, (str, Axis)) or not hasattr(axes, "__iter__"):
        raise CoordinateError(
            f"{mech.label}: axes must be a list of grid axes, one per task coordinate ({' '.join(mech.task)}), "
            f"not {axes!r:.60}"
        )
    axes = [_grid_axis(mech, a, k) for k, a in enumerate(axes)]
    check_axes(mech, axes)
    shape = tuple(len(a.values) for a in axes)
    n = int(np.prod([float(s) for s in shape]))
    check_memory(mech, n)
    if workers > 1:
        from .engine import capped_workers

        k = len(axes[-1].values)
        workers = capped_workers(
            workers, k, f"a grid whose last axis, {axes[-1].name}, split between them, has {k} value{'s' * (k != 1)}"
        )
    bar = _progress_bar(n, progress, f"sweep {mech.name}")
    if workers == 1:
        sweeper = _Sweeper(mech, spec, axes, chunk_size, bar)
        sweeper.run()
        arrays = (sweeper.kappa, sweeper.sv, sweeper.status, sweeper.residual, sweeper.joints, sweeper.pose)
    else:
        arrays = _parallel(mech, spec, axes, chunk_size, workers, bar)
    if bar is not None:
        bar.close()
    return make_dataset(mech, spec, axes, shape, arrays)


PR_SET_PDEATHSIG = 1  # prctl(2) option: the signal a process gets when the thread that started it ends
PROGRESS_POLL = 0.1  # [s] between reads of the pool workers' shared count of solved poses (the progress bar)
_WORKER_PROGRESS: _SharedCount | None = None  # in a pool worker: where it counts the poses it solves


class _SharedCount:
    """A progress bar's ``update(n)`` adding to a count shared with the parent process (a ``multiprocessing.Value``)."""

    def __init__(self, value):
        self.value = value

    def update(self, n: int) -> None:
        with self.value.get_lock():
            self.value.value += int(n)


def die_with_parent(parent: int) -> None:
    """On Linux, have this process killed (SIGKILL) when its parent ends, also by SIGKILL, which leaves the parent no
    chance to stop it (``prctl(PR_SET_PDEATHSIG)``); ``parent``: its pid, to catch a parent that ended before the
    call.  Elsewhere nothing."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes
    import signal

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) != 0:
            return
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent ended before the prctl (this process was reparented): end now
        os.kill(os.getpid(), signal.SIGKILL)


def _stop(procs) -> None:
    """End the worker processes still running (SIGTERM, then SIGKILL after a second) and reap them all."""
    for proc in procs:
        if proc.is_alive():
            proc.terminate()
    for proc in procs:
        proc.join(1.0)
        if proc.is_alive():
            proc.kill()
            proc.join()


def worker_ended(pid: int | None, exitcode: int | None) -> str:
    """The message of a sweep worker process that ended before its part was done (killed: its part is lost)."""
    import signal

    if exitcode is not None and exitcode < 0:
        try:
            how = f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            how = f"killed by signal {-exitcode}"
        if exitcode == -signal.SIGKILL:
            how += ": perhaps by the system for want of memory; fewer --workers or a smaller --chunk use less"
    else:
        how = f"exit status {exitcode}"
    return (
        f"a sweep worker process (pid {pid}) ended before its part of the grid was done ({how}); the sweep is stopped"
    )


def _worker_init(parent: int | None = None, counter=None) -> None:
    """Workers leave Ctrl-C to the parent, which stops them with SIGTERM (no tracebacks from the children), die with
    the parent process ``parent`` (:func:`die_with_parent`) and add the poses they solve to ``counter``."""
    import signal

    global _WORKER_PROGRESS
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # forked children inherit the command line's handler
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})  # ... and the mask held while the pool starts
    if parent is not None:
        die_with_parent(parent)
    _WORKER_PROGRESS = None if counter is None else _SharedCount(counter)


def _worker_main(job, send, parent: int, counter) -> None:
    """A sweep worker process: its part of the grid (:func:`_run_block`), sent back through ``send`` as
    ``("ok", arrays)``, or ``("error", exception)`` where it raised."""
    _worker_init(parent, counter)
    try:
        message = ("ok", _run_block(job))
    except BaseException as exc:  # (the parent raises it: a worker's error is the sweep's)
        message = ("error", _portable(exc))
    try:
        send.send(message)
    finally:
        send.close()


def _portable(exc: BaseException) -> BaseException:
    """``exc`` where it survives pickling (to be raised in the parent process), else an error of its text: a
    :class:`~pkm_dhj.errors.PkmError` for the package's own errors, a RuntimeError for others."""
    import pickle

    from .errors import PkmError

    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:
        text = str(exc)[:2000]
        return PkmError(text) if isinstance(exc, PkmError) else RuntimeError(f"{type(exc).__name__}: {text}")


def _parallel(mech: Mechanism, spec, axes, chunk_size, workers, bar):
    """The result arrays of a sweep whose last axis is split between ``workers`` processes, one part each, the
    progress bar following the poses they solve, batch by batch (a shared count, read every
    :data:`PROGRESS_POLL` s).

    A worker that raises raises its error here; one that ends without its part (killed, by the system for want of
    memory or by hand) stops the sweep with an :class:`~pkm_dhj.engine.EngineError` naming it; on any exit (also
    Ctrl-C) the workers still running are stopped (SIGTERM, then SIGKILL)."""
    import multiprocessing as mp
    from multiprocessing.connection import wait

    from .engine import warn_cores

    splits = np.array_split(np.arange(len(axes[-1].values)), workers)
    options = mech.overrides.as_kwargs()
    jobs = [
        (mech.source, mech.xml, options, spec, axes[:-1] + [Axis(axes[-1].name, axes[-1].values[s])], chunk_size)
        for s in splits
    ]
    warn_cores(workers)
    ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
    counter = ctx.Value("q", 0)
    procs, receivers = [], []
    shown = 0
    parts: list = [None] * len(jobs)
    try:
        with signals_held():  # (a Ctrl-C while the workers are being started: after they all are)
            for job in jobs:
                receive, send = ctx.Pipe(duplex=False)
                receivers.append(receive)
                try:
                    proc = ctx.Process(  # type: ignore[attr-defined]
                        target=_worker_main, args=(job, send, os.getpid(), counter), daemon=True
                    )
                    proc.start()
                finally:
                    send.close()  # (the worker's end: EOF here once the worker has ended)
                procs.append(proc)
        waiting = dict(enumerate(receivers))
        while waiting:
            ready = wait(list(waiting.values()), timeout=PROGRESS_POLL)
            for k in [k for k, r in waiting.items() if r in ready]:
                try:
                    status, value = waiting.pop(k).recv()
                except (EOFError, OSError):  # (it ended without sending its part, or in the middle of it)
                    procs[k].join(1.0)
                    raise EngineError(worker_ended(procs[k].pid, procs[k].exitcode)) from None
                if status == "error":
                    raise value
                parts[k] = value
            done = int(counter.value)
            if bar is not None and done > shown:
                bar.update(done - shown)
                shown = done
    finally:
        _stop(procs)
        for receive in receivers:
            receive.close()
    total = int(np.prod([len(a.values) for a in axes]))
    if bar is not None and total > shown:
        bar.update(total - shown)
    shape_head = tuple(len(a.values) for a in axes[:-1])
    out = []
    for k in range(6):
        tail = parts[0][k].shape[1:]
        blocks = [part[k].reshape(shape_head + (len(s),) + tail) for part, s in zip(parts, splits)]
        joined = np.concatenate(blocks, axis=len(shape_head))
        out.append(joined.reshape((-1,) + tail))
    return tuple(out)


RESULT_BYTES_PER_POSE = 8 * 9 + 1  # residual, six pose coordinates, kappa, a spare; the status byte
MEMORY_SHARE = 0.5  # largest share of the available memory a sweep's results may take


def check_memory(mech: Mechanism, n_poses: int) -> None:
    """Refuse, before allocating, a sweep whose result arrays would not fit in memory (with the figures)."""
    per_pose = RESULT_BYTES_PER_POSE + 8 * (mech.f + mech.kinematics.ndof)
    needed = float(n_poses) * per_pose
    try:
        available = float(os.sysconf("SC_AVPHYS_PAGES")) * float(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return
    if needed > MEMORY_SHARE * available:
        raise CoordinateError(
            f"{mech.label}: a sweep of {n_poses:,} poses needs about {needed / 2**30:.3g} GiB for its results "
            f"({per_pose} bytes a pose) and {available / 2**30:.3g} GiB are available; use a smaller grid, or "
            "split it into several sweeps"
        )


def _progress_bar(total: int, progress: bool | None, desc: str):
    _check_progress(progress)
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, unit="pose", unit_scale=True, smoothing=0.1)


def _checked_poses(mech: Mechanism, poses: np.ndarray) -> np.ndarray:
    """The poses to solve: values far outside the model's scale refused by column and row, angles beyond a turn
    reduced modulo a turn (the dataset keeps the values as given)."""
    from .units import ANGLE_LIMIT, LENGTH_LIMIT, coordinate_kind, reduce_angles, value_problem

    solved = poses.copy()
    for k, name in enumerate(mech.task):
        kind = coordinate_kind(name)
        limit = LENGTH_LIMIT * mech.length_scale if kind == "length" else ANGLE_LIMIT
        bad = np.flatnonzero(~(np.abs(poses[:, k]) <= limit))
        if bad.size:
            problem = value_problem(float(poses[bad[0], k]), kind, mech.length_scale)
            raise CoordinateError(f"{mech.source}: pose {bad[0]}, {name}: {problem}")
        if kind == "angle":
            solved[:, k] = reduce_angles(poses[:, k])
    return solved


def _pose_table(mech: Mechanism, poses, expected: str) -> np.ndarray:
    """``sweep_poses``' poses as a float array (at least 2-D): refused (CoordinateError) where an entry is not a
    real number (a text, a bool, a complex) or the rows are of different lengths."""
    if not isinstance(poses, np.ndarray):  # (nested lists: numpy would read True as 1.0)
        flat: list = []
        stack: list = [poses]
        while stack and len(flat) < 10**7:
            item = stack.pop()
            if isinstance(item, (list, tuple)):
                stack.extend(item)
            else:
                flat.append(item)
        if any(isinstance(v, (str, bytes, bool, np.bool_, complex, np.complexfloating)) for v in flat):
            raise CoordinateError(
                f"{mech.label}: poses must be numbers (real, not texts, booleans or complex), {expected}"
            )
    try:
        raw = np.asarray(poses)
    except ValueError:  # (numpy: an inhomogeneous shape)
        raise CoordinateError(f"{mech.label}: poses must be {expected}: its rows are of different lengths") from None
    if raw.dtype.kind == "O" and any(isinstance(v, (list, tuple, np.ndarray)) for v in raw.ravel()):
        raise CoordinateError(f"{mech.label}: poses must be {expected}: its rows are of different lengths")
    try:
        if raw.dtype.kind not in "iufO" or (
            raw.dtype.kind == "O" and any(isinstance(v, (str, bytes, bool, np.bool_, complex)) for v in raw.ravel())
        ):
            raise TypeError
        return np.atleast_2d(np.asarray(raw, float))
    except (TypeError, ValueError):
        raise CoordinateError(
            f"{mech.label}: poses must be numbers (real, not texts, booleans or complex), {expected}"
        ) from None


def sweep_poses(
    mech: Mechanism,
    poses: np.ndarray,
    spec: DhjSpec | None = None,
    chunk_size: int | None = None,
    progress: bool | None = None,
    **options,
):
    """kappa(J_pa) at an explicit list of task poses (P, f) [SI], in ``mech.task`` order.

    The poses need not be neighbours, so each is solved by continuation from
    the reference configuration (batched).  The dataset's dimension is
    ``sample``, with the task coordinates as coordinates along it.  ``options``: as for :func:`sweep`.
    """
    spec = _spec_of(mech, spec, options)
    if chunk_size is not None:
        chunk_size = _positive_whole(chunk_size, "sweep_poses: chunk_size", "the solver path's batch size")
    _check_progress(progress)
    expected = f"a table of P poses by {mech.f} columns ({' '.join(mech.task)}) [m, rad]"
    poses = _pose_table(mech, poses, expected)
    if poses.ndim != 2:
        raise CoordinateError(f"{mech.label}: poses must be {expected}, not an array of shape {poses.shape}")
    if poses.size == 0 or not np.all(np.isfinite(poses)):
        raise CoordinateError(f"{mech.label}: give at least one pose, with finite values")
    if poses.shape[1] != mech.f:
        raise CoordinateError(
            f"{mech.label}: poses need {mech.f} columns ({' '.join(mech.task)}), got {poses.shape[1]}"
        )
    solved = _checked_poses(mech, poses)
    axes = [Axis("sample", np.arange(len(poses), dtype=float))]
    sweeper = _Sweeper(
        mech, spec, axes, chunk_size, _progress_bar(len(poses), progress, f"poses {mech.name}"), poses=solved
    )
    sweeper.solve_cells(np.arange(len(poses)), None)
    if sweeper.progress is not None:
        sweeper.progress.close()
    arrays = (sweeper.kappa, sweeper.sv, sweeper.status, sweeper.residual, sweeper.joints, sweeper.pose)
    ds = make_dataset(mech, spec, axes, (len(poses),), arrays)
    for k, name in enumerate(mech.task):
        ds = ds.assign_coords({name: ("sample", poses[:, k], coordinate_attrs(name))})
    return ds


__all__ = [
    "Axis",
    "parse_axis",
    "sweep",
    "sweep_arrays",
    "sweep_poses",
    "save",
    "open_sweep",
    "figures_of_merit",
    "spec_of",
]
