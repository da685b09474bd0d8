"""afmshell from Python: cases, curves, imports, estimates, fits, diagnoses and sweeps (docs/python.md).

    import afmshell
    case = afmshell.Case.from_file("cases/definity_fig7.toml")
    c = afmshell.curve(case, points=40)
    c["delta_c_m"], c["force_N"], c["metadata"]["status"]

Everything is SI, as in the files the command line writes; column names are curve.csv's.
Errors: CaseError (a bad case, key or option), DataError (a bad data file or array),
SolverError (a solve that failed), each with the command line's message.
"""
import math as _math
import numbers as _numbers
import sys as _sys

try:
    import numpy as _numpy  # noqa: F401  (the compiled part returns numpy arrays)
except ImportError as _e:
    raise ImportError(f"afmshell needs numpy, which {_sys.executable} does not have: run the interpreter the module "
                      "was built for (Debian's /usr/bin/python3 with python3-numpy, docs/python.md) or install "
                      "numpy for this one") from _e

from ._afmshell import (Case, CaseError, DataError, SolverError, case_keys, curve, diagnose, estimate,
                        fit, import_file, sweep)

__all__ = ["Case", "CaseError", "DataError", "SolverError", "case_keys", "curve", "diagnose", "estimate", "fit",
           "import_file", "sweep", "to_toml", "to_pandas"]


def _toml_value(value, where):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _numbers.Integral):
        return str(int(value))
    if isinstance(value, _numbers.Real):
        x = float(value)
        if not _math.isfinite(x):
            raise CaseError(f"case dict: {where} = {value!r}: must be a finite number")
        return repr(x)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        escaped = "".join(ch if ch >= " " else f"\\u{ord(ch):04x}" for ch in escaped)
        return f'"{escaped}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, where) for v in value) + "]"
    raise CaseError(f"case dict: {where} = {value!r}: allowed: a number, a string with a unit, "
                    "a boolean or a list of these")


def to_toml(sections):
    """TOML text of a nested dict {section: {key: value}} (the case file's sections and keys)."""
    lines = []

    def table(name, body):
        scalars = [(k, v) for k, v in body.items() if not isinstance(v, dict)]
        tables = [(k, v) for k, v in body.items() if isinstance(v, dict)]
        if name:
            lines.append(f"[{name}]")
        for k, v in scalars:
            lines.append(f"{k} = {_toml_value(v, f'[{name}] {k}' if name else k)}")
        for k, v in tables:
            table(f"{name}.{k}" if name else k, v)

    if not isinstance(sections, dict):
        raise CaseError(f"case dict: {sections!r}: must be a dict of sections")
    table("", sections)
    return "\n".join(lines) + "\n"


def _from_dict(sections, source="<dict>.toml"):
    """A case from a nested dict with the case file's sections and keys, e.g.
    {"shell": {"radius": "1.6 um", ...}, "cantilever": {...}, "run": {...}}; every check of the
    case file applies (the dict is written as TOML and read by the case-file reader)."""
    return Case.from_toml(to_toml(sections), source)


Case.from_dict = staticmethod(_from_dict)


def to_pandas(result):
    """A pandas DataFrame of a curve(), import_file(), sweep() or fit()["rows"] result's columns
    (the metadata stays behind, in .attrs["metadata"]; a sweep's curves in .attrs["curves"]).
    Needs pandas (Debian: python3-pandas)."""
    import pandas as pd  # optional dependency

    rows = result.get("rows", result) if isinstance(result, dict) else result
    columns = {k: v for k, v in rows.items() if k not in ("metadata", "curves") and hasattr(v, "__len__")
               and not isinstance(v, (str, dict))}
    frame = pd.DataFrame(columns)
    for key in ("metadata", "curves"):
        if isinstance(result, dict) and key in result:
            frame.attrs[key] = result[key]
    return frame
