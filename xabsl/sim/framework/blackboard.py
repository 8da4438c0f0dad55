"""Representations: named per-robot data, stored as columns of one matrix.

Scalar fields of every representation live in one float64 matrix with a row per robot, so a
representation field is a column view (``ball_model.x[robots]``) and the behavior's input vector is
gathered from the matrix in one indexing operation. Fields with a shape (for example a percept per
landmark) get arrays of their own, ``(robots, *shape)``.
"""
from __future__ import annotations

from typing import ClassVar

import numpy as np


class Representation:
    """Base of representation declarations.

    ``FIELDS`` lists scalar field names; ``ARRAYS`` maps names of fields with a shape to the
    shape's name in the blackboard's ``dims`` (``"landmarks"``, ``"robots"``) or to a tuple."""

    FIELDS: ClassVar[tuple[str, ...]] = ()
    ARRAYS: ClassVar[dict[str, tuple]] = {}
    DOC: ClassVar[dict[str, str]] = {}

    def as_dict(self, robot: int) -> dict:
        """The representation of one robot, for the API, the log and the IDE."""
        out = {f: float(getattr(self, f)[robot]) for f in self.FIELDS}
        for name in self.ARRAYS:
            out[name] = getattr(self, name)[robot].tolist()
        return out


class Blackboard:
    """All representations of all robots: the matrix, the columns, and the shaped arrays."""

    def __init__(self, representations: list[type[Representation]], robots: int,
                 dims: dict[str, int]) -> None:
        self.robots = robots
        self.columns: dict[str, int] = {}
        for rep in representations:
            for f in rep.FIELDS:
                self.columns[f"{rep.__name__}.{f}"] = len(self.columns)
        self.matrix = np.zeros((robots, len(self.columns)))
        self._reps: dict[str, Representation] = {}
        self._arrays: list[tuple[str, np.ndarray]] = []
        for rep in representations:
            inst = rep()
            for f in rep.FIELDS:
                setattr(inst, f, self.matrix[:, self.columns[f"{rep.__name__}.{f}"]])
            for name, shape in rep.ARRAYS.items():
                full = tuple(dims[s] if isinstance(s, str) else s for s in shape)
                arr = np.zeros((robots, *full))
                setattr(inst, name, arr)
                self._arrays.append((f"{rep.__name__}.{name}", arr))
            self._reps[rep.__name__] = inst

    def __getitem__(self, name: str) -> Representation:
        return self._reps[name]

    def __contains__(self, name: str) -> bool:
        return name in self._reps

    def names(self) -> list[str]:
        return list(self._reps)

    def column(self, qualified: str) -> int:
        """Column of ``"Representation.field"``; KeyError when there is none."""
        return self.columns[qualified]

    def state(self) -> dict[str, np.ndarray]:
        out = {"matrix": self.matrix.copy()}
        for name, arr in self._arrays:
            out[name] = arr.copy()
        return out

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        self.matrix[...] = state["matrix"]
        for name, arr in self._arrays:
            arr[...] = state[name]
