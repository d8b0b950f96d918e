"""Spec layers for the Rust simulator: TOML text, dicts, and the environment's keyword options."""

from __future__ import annotations

import math
import os
from typing import Any, List, Optional, Sequence, Tuple

Layer = Tuple[str, str]

#: Prefix of a layer's origin that marks it as read from the file named after it.
FILE_ORIGIN = "file:"


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"spec value {v!r} is not finite")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, os.PathLike):
        return _toml_value(os.fspath(v))
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if hasattr(v, "tolist"):  # numpy arrays and scalars
        return _toml_value(v.tolist())
    raise TypeError(f"cannot write {type(v).__name__} {v!r} into a TOML spec")


def dict_to_toml(d: dict, prefix: str = "") -> str:
    """A nested dict as TOML text (tables for dicts, values for everything else)."""
    lines: List[str] = []
    tables = []
    for k, v in d.items():
        if isinstance(v, dict):
            tables.append((k, v))
        else:
            lines.append(f"{k} = {_toml_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in tables:
        name = f"{prefix}.{k}" if prefix else k
        out += f"\n[{name}]\n" + dict_to_toml(v, name)
    return out


def to_layer(spec: Any, origin: str) -> Optional[Layer]:
    """A spec given as TOML text, a dict, or a path to a `.toml` file, as one layer."""
    if spec is None:
        return None
    if isinstance(spec, dict):
        return (origin, dict_to_toml(spec))
    if isinstance(spec, os.PathLike) or (
        isinstance(spec, str) and spec.endswith(".toml") and "\n" not in spec and os.path.isfile(spec)
    ):
        path = os.fspath(spec)
        with open(path, encoding="utf-8") as f:
            # The marker tells the simulator this layer is a file: its relative paths
            # (anatomy.file, …) are then relative to the file's folder, as for `endonav run`.
            return (FILE_ORIGIN + path, f.read())
    if isinstance(spec, str):
        return (origin, spec)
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
    if task:
        extra["task"] = task
    if extra:
        out.append(("environment options", dict_to_toml(extra)))
    return out


def fixed_point(v: Any) -> Optional[Sequence[float]]:
    """Three coordinates, or None for a keyword."""
    p = point(v)
    return None if isinstance(p, str) else p
