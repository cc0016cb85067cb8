"""Parameter checks shared by every frozen parameter dataclass: errors name the field, the value and
what is allowed (``GridParams.n_phi must be an odd integer >= 3 ...; got 4``)."""

from __future__ import annotations

import math
from typing import Any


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
