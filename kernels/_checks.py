"""Launcher argument validation shared by the kernel modules (private).

Launchers call these before ``wp.launch`` so that a wrong shape, dtype or device fails in Python with
a ``ValueError`` naming the argument (e.g. ``gate_up: expected shape (7,), got (6,)``) instead of
reading out of bounds inside a kernel. Only array metadata is read, never data: no host sync.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import warp as wp


def _dtype_name(dtype) -> str:
    return getattr(dtype, "__name__", str(dtype))


def _shape_text(shape: Sequence[int | None]) -> str:
    parts = ["*" if s is None else str(s) for s in shape]
    return "(" + parts[0] + ",)" if len(parts) == 1 else "(" + ", ".join(parts) + ")"


def check_array(
    name: str,
    array,
    dtype,
    shape: Sequence[int | None],
    device: wp.Device | str | None = None,
) -> tuple[int, ...]:
    """Check that ``array`` is a ``wp.array`` of ``dtype`` with ``shape`` on ``device``.

    ``None`` in ``shape`` accepts any size along that axis (the launcher reads it from the result).
    Returns the array's shape.
    """
    if not isinstance(array, wp.array):
        raise ValueError(f"{name}: expected a wp.array, got {type(array).__name__}")
    if array.dtype != dtype:
        raise ValueError(f"{name}: expected dtype {_dtype_name(dtype)}, got {_dtype_name(array.dtype)}")
    got = tuple(array.shape)
    if len(got) != len(shape) or any(s is not None and s != g for s, g in zip(shape, got, strict=False)):
        raise ValueError(f"{name}: expected shape {_shape_text(shape)}, got {_shape_text(got)}")
    if device is not None and str(array.device) != str(device):
        raise ValueError(f"{name}: expected device {device}, got {array.device}")
    return got


def check_optional_array(name: str, array, dtype, shape, device) -> tuple[int, ...] | None:
    """Like ``check_array`` but ``None`` is allowed (the kernel then sees an empty array)."""
    if array is None:
        return None
    return check_array(name, array, dtype, shape, device)


def check_mask(mask, world_count: int, device) -> None:
    """``mask`` is ``None`` (all worlds) or an int32 array (world_count,) on ``device``."""
    check_optional_array("mask", mask, wp.int32, (world_count,), device)


def check_finite(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name}: must be finite, got {value}")
    return value


def check_positive(name: str, value: float) -> float:
    value = check_finite(name, value)
    if value <= 0.0:
        raise ValueError(f"{name}: must be > 0, got {value}")
    return value


def check_non_negative(name: str, value: float) -> float:
    value = check_finite(name, value)
    if value < 0.0:
        raise ValueError(f"{name}: must be >= 0, got {value}")
    return value


def check_interval(low_name: str, low: float, high_name: str, high: float) -> tuple[float, float]:
    """Both finite and ``high > low`` (a ramp with zero or negative width is rejected)."""
    low = check_finite(low_name, low)
    high = check_finite(high_name, high)
    if not high > low:
        raise ValueError(f"{high_name}: must be > {low_name} ({low}), got {high}")
    return low, high


def check_choice(name: str, value: str, choices: Sequence[str]) -> str:
    if value not in choices:
        raise ValueError(f"{name}: expected one of {', '.join(map(repr, choices))}, got {value!r}")
    return value
