"""Values batched over poses: dataclasses whose arrays share a leading pose axis.

A :class:`Batch` takes a subset of its poses, puts another batch's poses into
some of its own, and concatenates batches, field by field and recursively
(nested batches, tuples of arrays), so no code slices a batch by hand.
Fields that are not arrays with the pose axis (counts, names) are carried as
they are; ``None`` stays ``None``.
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

import numpy as np

B = TypeVar("B", bound="Batch")

_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


def field_names(cls: type) -> tuple[str, ...]:
    """The names of the dataclass fields of a batch class, in order (looked up once per class)."""
    names = _FIELD_NAMES.get(cls)
    if names is None:
        names = _FIELD_NAMES[cls] = tuple(f.name for f in dataclasses.fields(cls))
    return names


def _take(value: Any, idx, n: int) -> Any:
    if isinstance(value, np.ndarray):
        if value.ndim and value.shape[0] == n:
            return value[idx].copy() if isinstance(idx, slice) else value[idx]
        return value
    if isinstance(value, Batch):
        return value.take(idx)
    if isinstance(value, tuple):
        return tuple(_take(v, idx, n) for v in value)
    return value


def _put(target: Any, idx, source: Any, n: int) -> Any:
    if isinstance(target, Batch):
        target.put(idx, source)
        return target
    if isinstance(target, np.ndarray) and target.ndim and target.shape[0] == n:
        target[idx] = source
        return target
    if isinstance(target, tuple):
        return tuple(_put(t, idx, s, n) for t, s in zip(target, source))
    return target


def _concatenate(values: list, sizes: list[int]) -> Any:
    first = values[0]
    if isinstance(first, Batch):
        return type(first).concatenate(values)
    if isinstance(first, np.ndarray) and first.ndim and all(v.shape[0] == n for v, n in zip(values, sizes)):
        return np.concatenate(values)
    if isinstance(first, tuple):
        return tuple(_concatenate(list(parts), sizes) for parts in zip(*values))
    if first is None or all(v is None for v in values):
        return None
    if isinstance(first, int | float) and not isinstance(first, bool):
        return max(values)  # counts, e.g. iterations: the largest
    return first


@dataclasses.dataclass
class Batch:
    """Base of the batched values: subclasses are dataclasses of arrays (N, ...).

    ``len(batch)`` is N, the size of the first array field's leading axis.
    """

    def __len__(self) -> int:
        for name in field_names(type(self)):
            value = getattr(self, name)
            if isinstance(value, Batch):
                return len(value)
            if isinstance(value, np.ndarray) and value.ndim:
                return int(value.shape[0])
        return 0

    def take(self: B, idx) -> B:
        """The poses ``idx`` (a slice, indices or a mask) as a new batch; slices are copied."""
        n = len(self)
        cls = type(self)
        return cls(**{name: _take(getattr(self, name), idx, n) for name in field_names(cls)})

    def put(self, idx, other: Batch) -> None:
        """Write the poses of ``other`` into poses ``idx`` of this batch (in place)."""
        n = len(self)
        for name in field_names(type(self)):
            value = getattr(self, name)
            if value is None:
                continue
            setattr(self, name, _put(value, idx, getattr(other, name), n))

    @classmethod
    def concatenate(cls: type[B], batches: list[B]) -> B:
        """One batch of all the poses of ``batches``, in order."""
        if len(batches) == 1:
            return batches[0]
        sizes = [len(b) for b in batches]
        return cls(**{name: _concatenate([getattr(b, name) for b in batches], sizes) for name in field_names(cls)})
