"""Argument types for the command line: numbers checked as argparse parses them.

A bad value becomes argparse's own error (the option named, exit status 2):

    parser.add_argument("--seconds", type=arg_types.positive_float)
"""

from __future__ import annotations

import argparse
import math
from typing import Callable


def _number(convert: Callable[[str], float], noun: str, ok: Callable[[float], bool], rule: str):
    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {noun}") from None
        if not (math.isfinite(value) and ok(value)):
            raise argparse.ArgumentTypeError(f"{text!r} must be {rule}")
        return value

    return parse


positive_float = _number(float, "a number", lambda v: v > 0, "a positive, finite number")
non_negative_float = _number(float, "a number", lambda v: v >= 0, "zero or a positive, finite number")
positive_int = _number(int, "an integer", lambda v: v >= 1, "1 or more")
non_negative_int = _number(int, "an integer", lambda v: v >= 0, "0 or more")
