"""Parameter checks shared by every frozen parameter dataclass: errors name the field, the value and
what is allowed (``GridParams.n_phi must be an odd integer >= 3 ...; got 4``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def is_integer(value: Any) -> bool:
    """A Python int, not a bool: what a parameter field holds (plain data that goes into JSON)."""
    return isinstance(value, int) and not isinstance(value, bool)


def is_integer_like(value: Any) -> bool:
    """A Python or numpy int, not a bool: what a function argument may be (a seed drawn by numpy)."""
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def is_finite_number(value: Any) -> bool:
    """A real int or float (not a bool) that is finite."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def require(condition: bool, owner: str, name: str, value: Any, allowed: str) -> None:
    """Raise ValueError("{owner}.{name} must be {allowed}; got {value!r}") unless `condition`."""
    if not condition:
        raise ValueError(f"{owner}.{name} must be {allowed}; got {value!r}")


def require_positive(owner: str, **values: Any) -> None:
    for name, value in values.items():
        require(is_finite_number(value) and value > 0, owner, name, value, "a finite number > 0")


def require_non_negative(owner: str, **values: Any) -> None:
    for name, value in values.items():
        require(is_finite_number(value) and value >= 0, owner, name, value, "a finite number >= 0")


def strict_json(value: Any) -> Any:
    """`value` with every non-finite float replaced by None (numpy scalars and arrays as Python numbers and
    lists), so that json.dumps(allow_nan=False) writes strict JSON (null, never NaN or Infinity)."""
    if hasattr(value, "tolist") and not isinstance(value, str):  # a numpy array or scalar
        value = value.tolist()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: strict_json(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json(item) for item in value]
    return value
