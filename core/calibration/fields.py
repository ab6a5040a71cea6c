"""Reading one mapping of a calibration file key by key, each value checked and typed.

The calibration model reads every section through `Fields`, so that a wrong value is
reported with its place ("calibration.yaml: turntable.pan: 'point' must be 3
numbers") and the keys a section does not know, written by another tool or a newer
rotvis, are kept as they were (`rest`) instead of being dropped.
"""

from __future__ import annotations

import math

import numpy as np

from core.errors import SchemaError

_MISSING = object()


class Fields:
    """The mapping `mapping` found at `where` (the file and the dotted path in it)."""

    def __init__(self, mapping: object, where: str):
        if not isinstance(mapping, dict):
            raise SchemaError("must be a mapping of keys to values", where)
        self.mapping, self.where = mapping, where
        self._read: set[str] = set()

    def __contains__(self, key: str) -> bool:
        return key in self.mapping

    def _take(self, key: str, default):
        self._read.add(key)
        if key in self.mapping and self.mapping[key] is not None:
            return self.mapping[key]
        if default is _MISSING:
            raise SchemaError(f"'{key}' is missing", self.where)
        return default

    def _fail(self, key: str, expected: str):
        raise SchemaError(f"'{key}' must be {expected}, not {self.mapping.get(key)!r}",
                          self.where)

    def number(self, key: str, default=_MISSING) -> float:
        """A real number (NaN allowed: an undetermined uncertainty is written so)."""
        value = self._take(key, default)
        if value is default and default is not _MISSING:
            return value
        if isinstance(value, bool) or not isinstance(value, int | float):
            self._fail(key, "a number")
        return float(value)

    def finite(self, key: str, default=_MISSING) -> float:
        value = self.number(key, default)
        if value is not default and not math.isfinite(value):
            self._fail(key, "a finite number")
        return value

    def integer(self, key: str, default=_MISSING) -> int:
        value = self._take(key, default)
        if value is default and default is not _MISSING:
            return value
        if isinstance(value, bool) or not isinstance(value, int):
            self._fail(key, "a whole number")
        return value

    def text(self, key: str, default=_MISSING) -> str:
        value = self._take(key, default)
        if value is default and default is not _MISSING:
            return value
        if not isinstance(value, str):
            self._fail(key, "text")
        return value

    def flag(self, key: str, default=_MISSING) -> bool:
        value = self._take(key, default)
        if value is default and default is not _MISSING:
            return value
        if not isinstance(value, bool):
            self._fail(key, "true or false")
        return value

    def array(self, key: str, shape: tuple[int, ...] | None = None, default=_MISSING
              ) -> np.ndarray:
        """Numbers in nested lists, as an array of `shape` (any shape when None)."""
        value = self._take(key, default)
        if value is default and default is not _MISSING:
            return value
        try:
            array = np.asarray(value, float)
        except (TypeError, ValueError):
            array = None
        if array is None or array.dtype != float or (shape is not None
                                                     and array.shape != shape):
            described = ("numbers" if shape is None else f"{shape[0]} numbers" if len(shape) == 1
                         else f"a {'x'.join(map(str, shape))} matrix of numbers")
            self._fail(key, described)
        return array

    def texts(self, key: str, default=_MISSING) -> tuple[str, ...]:
        value = self._take(key, default)
        if value is default and default is not _MISSING:
            return value
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            self._fail(key, "a list of text")
        return tuple(value)

    def numbers_by_name(self, key: str) -> dict[str, float]:
        """A mapping of names (images, frames) to numbers; empty when absent."""
        value = self._take(key, {})
        if not isinstance(value, dict) or not all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in value.values()):
            self._fail(key, "a mapping of names to numbers")
        return {str(k): float(v) for k, v in value.items()}

    def sub(self, key: str) -> Fields | None:
        """The mapping at `key`, or None when it is absent."""
        value = self._take(key, None)
        return None if value is None else Fields(value, f"{self.where}.{key}")

    def required_sub(self, key: str) -> Fields:
        return Fields(self._take(key, _MISSING), f"{self.where}.{key}")

    def list_of(self, key: str) -> list[Fields]:
        """The mappings of the list at `key`; empty when absent."""
        value = self._take(key, [])
        if not isinstance(value, list):
            self._fail(key, "a list")
        return [Fields(item, f"{self.where}.{key}[{i}]") for i, item in enumerate(value)]

    def mark_read(self, *keys: str) -> None:
        """Keys another reader takes care of (they are not this section's leftovers)."""
        self._read.update(keys)

    def rest(self) -> dict:
        """The keys never read, as written: kept on save, listed by the report."""
        return {k: v for k, v in self.mapping.items() if k not in self._read}
