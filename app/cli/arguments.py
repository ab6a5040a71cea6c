"""The one argparse type of every number an option takes: finite, within what it can be
(`core.numbers.checked_number`), so that `--accuracy-mm nan` or `--to 1e308` is refused
in one line before the command starts ("argument --accuracy-mm: must be a finite
number above 0, not 'nan'")."""

from __future__ import annotations

import argparse

from core.errors import InputError
from core.numbers import checked_number


def number(low: float | None = None, high: float | None = None, above: float | None = None,
           whole: bool = False):
    """An argparse `type`: the option's text as a float (an int when `whole`) from `low` to
    `high` (inclusive) and over `above` (exclusive)."""

    def parse(text: str) -> float:
        try:
            return checked_number(text, None, low, high, above, whole)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = "whole number" if whole else "number"  # argparse's name for it
    return parse


def separated_numbers(text: str | None, separator: str, count: int, option: str, kind=float):
    """'a:b:c' (or 'WxH') as a tuple of `count` finite numbers (`kind` int: whole numbers
    from 1 on), or None when not given."""
    if text is None:
        return None
    parts = text.split(separator)
    if len(parts) != count:
        example = "START:STOP:STEP" if count == 3 else "WIDTHxHEIGHT"
        raise InputError(f"{option} {text!r}: expected {example}")
    return tuple(checked_number(v, option, 1 if kind is int else None, whole=kind is int)
                 for v in parts)
