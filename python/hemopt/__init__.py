"""hemopt in Python: hydraulic engine mounts and the vehicles they carry.

The configuration (``Config``: TOML over the built-in defaults, the mount's
``[hem]`` values read and set by key), and over it:

- ``evaluate``: many designs of one model under one duty against the baseline,
  on every core with the GIL released (an ``(n,)`` array of objectives, or
  every measure with ``measures=True``);
- ``dynamic_stiffness``: the mount on a shaker, ``|K|`` (N/m) and loss angle
  (degrees) against frequency;
- ``optimize``: Directed Tabu Search over the design (or model No. 1 through a
  cheap model);
- ``fit``: the mount's parameters fitted to measured dynamic stiffness (CSV
  files, a dict of arrays or a pandas DataFrame with the CSV's columns);
- ``simulate``: a time series, a dict of numpy arrays with units in the keys;
- ``modes``: the undamped and damped modes of models No. 1 and 2;
- ``hemopt.distributed``: ``evaluate`` split over a Dask cluster.

Every number is in SI units unless its key says otherwise (``_mm``,
``_deg``, ``_rpm``). Bad input raises ``InputError`` (a ``ValueError``), a
failed computation ``HemoptError`` (a ``RuntimeError``), each with the
one-line message the command line gives; Ctrl-C stops a long call.
docs/python.md tells the rest.
"""

from __future__ import annotations

import csv as _csv
import io as _io
import os as _os
from importlib import metadata as _metadata
from typing import Any, Mapping, Sequence

from ._native import (
    Config,
    HemoptError,
    InputError,
    dynamic_stiffness,
    evaluate,
    log_frequencies,
    modes,
    optimize,
    parameters,
    simulate,
)
from ._native import _fit

try:
    __version__ = _metadata.version("hemopt")
except _metadata.PackageNotFoundError:  # pragma: no cover - not installed
    __version__ = "unknown"

__all__ = [
    "Config",
    "HemoptError",
    "InputError",
    "dynamic_stiffness",
    "evaluate",
    "fit",
    "log_frequencies",
    "modes",
    "optimize",
    "parameters",
    "simulate",
]

_AMPLITUDE_COLUMNS = ("amplitude_mm", "amplitude_m")


def _columns(data: Any) -> tuple[list[str], list[Any]]:
    """The column names and columns of a table: a pandas DataFrame, a numpy
    structured array or a mapping of name to sequence."""
    dtype = getattr(data, "dtype", None)
    if dtype is not None and getattr(dtype, "names", None):
        names = list(dtype.names)
    elif hasattr(data, "columns"):
        names = [str(c) for c in data.columns]
    elif isinstance(data, Mapping):
        names = [str(k) for k in data.keys()]
    else:
        raise InputError(
            "data: give CSV file names, a dict of columns or a pandas DataFrame "
            f"with the CSV's columns, not {type(data).__name__}"
        )
    return names, [data[n] for n in names]


def _csv_text(data: Any) -> tuple[str, list[str]]:
    """A table as the CSV text of a data file: a header, then a row per
    point, each number written so that it reads back to the same float."""
    names, cols = _columns(data)
    lists = [list(c) for c in cols]
    lengths = {len(c) for c in lists}
    if len(lengths) > 1:
        sizes = ", ".join(f"{n} {len(c)}" for n, c in zip(names, lists))
        raise InputError(f"data: the columns differ in length ({sizes}): give each the same")
    out = _io.StringIO()
    w = _csv.writer(out, lineterminator="\n")
    w.writerow(names)
    for row in zip(*lists):
        w.writerow([repr(float(v)) if isinstance(v, (int, float)) or hasattr(v, "__float__") else str(v) for v in row])
    return out.getvalue(), names


def fit(
    config: Config,
    data: Any,
    *,
    params: Sequence[str] | str | None = None,
    starts: int = 4,
    seed: int = 1,
    amplitude_mm: float | None = None,
) -> dict[str, Any]:
    """Fit the mount's ``[hem]`` parameters to measured dynamic stiffness, as
    ``hemopt fit`` does.

    ``data``: a CSV file name (``"rig.csv"``, or ``"rig.csv@1.0"`` for a file
    at one amplitude in mm without an amplitude column), a list of them, or a
    table with the CSV's columns (a pandas DataFrame, a dict of arrays):
    ``frequency_hz``, ``amplitude_mm`` (or ``amplitude_m``),
    ``stiffness_n_per_m`` (or ``stiffness_n_per_mm``, ``stiffness_kn_per_m``),
    ``loss_angle_deg`` (or ``loss_angle_rad``); a table without an amplitude
    column takes ``amplitude_mm`` for every row. In messages a table is
    ``table``, its header line 1 and its first row line 2.

    ``params``: the ``[hem]`` keys fitted (default ``k_r, c_r, c_1, c_2, i_i,
    r_i, i_d, r_d``); ``starts``: the configuration's values, then ``starts - 1``
    draws from ``seed``.

    Returns the document of ``hemopt fit --json`` (``parameters`` with each
    value, standard error and unit; residuals; correlations; warnings;
    starts; ``work``: the estimated and the taken CPU time, s) with
    ``config``: ``config`` with the fitted values.
    """
    if isinstance(params, str):
        params = [p.strip() for p in params.split(",")]
    files: list[str] | None = None
    text: str | None = None
    if isinstance(data, (str, _os.PathLike)):
        files = [_os.fspath(data)]
    elif isinstance(data, (list, tuple)) and all(isinstance(d, (str, _os.PathLike)) for d in data):
        files = [_os.fspath(d) for d in data]
    else:
        text, names = _csv_text(data)
        has_amplitude = any(n.strip().lower() in _AMPLITUDE_COLUMNS for n in names)
        if amplitude_mm is not None and has_amplitude:
            raise InputError(
                "amplitude_mm: the table has an amplitude column: leave amplitude_mm out, "
                "or drop the column"
            )
        if amplitude_mm is None and not has_amplitude:
            raise InputError(
                "data: the table has no amplitude column: add one named "
                f"{' or '.join(_AMPLITUDE_COLUMNS)}, or give amplitude_mm"
            )
    if files is not None and amplitude_mm is not None:
        raise InputError(
            "amplitude_mm: is for a table without an amplitude column; for a file, "
            "give the amplitude after its name (rig.csv@1.0)"
        )
    return _fit(
        config,
        files,
        text,
        amplitude_mm,
        list(params) if params is not None else None,
        starts,
        seed,
    )
