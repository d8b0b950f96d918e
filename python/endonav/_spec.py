"""Spec layers for the Rust simulator: TOML text, spec files, dicts, and the environment's keyword
options. Dicts cross to Rust as they are and become spec layers through serde; nothing here
writes TOML."""

from __future__ import annotations

import os
from typing import Any, List, Optional, Sequence, Tuple

#: `(kind, origin, value)`: kind "toml" (TOML text), "file" (a spec file's path; its relative
#: paths are relative to its folder) or "dict" (a dict of sections).
Layer = Tuple[str, str, Any]


def _plain(v: Any) -> Any:
    """`v` with numpy arrays and scalars, tuples and paths turned into plain Python values."""
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, os.PathLike):
        return os.fspath(v)
    if hasattr(v, "tolist"):  # numpy arrays and scalars
        return _plain(v.tolist())
    return v


def to_layer(spec: Any, origin: str) -> Optional[Layer]:
    """A spec given as TOML text, a dict, or a path to a `.toml` file, as one layer."""
    if spec is None:
        return None
    if isinstance(spec, dict):
        return ("dict", origin, _plain(spec))
    if isinstance(spec, os.PathLike) or (
        isinstance(spec, str) and spec.endswith(".toml") and "\n" not in spec and os.path.isfile(spec)
    ):
        return ("file", origin, os.fspath(spec))
    if isinstance(spec, str):
        return ("toml", origin, spec)
    raise TypeError(f"spec must be TOML text, a dict or a path, not {type(spec).__name__}")


def point(v: Any) -> Any:
    """A start/target given as "random", "auto" or three coordinates [m]."""
    if isinstance(v, str):
        return v
    xs = [float(x) for x in v]
    if len(xs) != 3:
        raise ValueError(f"a point needs 3 coordinates [m], got {v!r}")
    return xs


def layers(
    spec: Any = None,
    spec_file: Any = None,
    anatomy: Any = None,
    obstacles: Any = None,
    target: Any = None,
    start: Any = None,
    duration: Optional[float] = None,
    control_dt: Optional[float] = None,
) -> List[Layer]:
    """Defaults ← spec file ← spec ← the keyword options, the same order as `endonav run`."""
    out: List[Layer] = []
    for lay in (to_layer(spec_file, "spec_file"), to_layer(spec, "spec")):
        if lay is not None:
            out.append(lay)
    extra: dict = {}
    if anatomy is not None:
        extra["anatomy"] = {"kind": anatomy} if isinstance(anatomy, str) else dict(anatomy)
    if obstacles is not None:
        extra["obstacles"] = dict(obstacles)
    task: dict = {}
    if target is not None:
        task["target"] = point(target)
    if start is not None:
        task["start"] = point(start)
    if duration is not None:
        task["duration"] = float(duration)
    if control_dt is not None:
        task["control_dt"] = float(control_dt)
    if task:
        extra["task"] = task
    if extra:
        out.append(("dict", "environment options", extra))
    return out


def fixed_point(v: Any) -> Optional[Sequence[float]]:
    """Three coordinates, or None for a keyword."""
    p = point(v)
    return None if isinstance(p, str) else p
