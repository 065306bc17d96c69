"""Type stubs of hemopt's extension module (re-exported by ``hemopt``)."""

from __future__ import annotations

import os
from typing import Any, Literal, Sequence, TypedDict, final, overload, type_check_only

import numpy as np
import numpy.typing as npt

__all__ = [
    "Config",
    "InputError",
    "HemoptError",
    "parameters",
    "evaluate",
    "_check",
    "dynamic_stiffness",
    "log_frequencies",
    "optimize",
    "_fit",
    "simulate",
    "modes",
    "POLL_S",
]

POLL_S: float
"""How often a call looks for Ctrl-C while hemopt works (s)."""

class InputError(ValueError):
    """Bad input: an argument or configuration value out of its allowed
    range, a wrong array shape, an unknown key (the command line's exit
    status 2); the message names the field and what is allowed."""

class HemoptError(RuntimeError):
    """A computation that failed, in the user's terms: model, design, time and
    engine speed (the command line's exit status 1)."""

@type_check_only
class Variable(TypedDict):
    name: str
    symbol: str
    unit: str
    lower: float
    upper: float

@type_check_only
class Parameter(TypedDict):
    name: str
    symbol: str
    unit: str
    min: float
    min_exclusive: bool
    max: float
    default: float
    meaning: str

@final
class Config:
    """A hemopt configuration: the built-in defaults with what a TOML text or
    file changes, validated. ``cfg["k_r"]`` reads a ``[hem]`` value (SI
    unit), ``cfg["k_r"] = 6.2e5`` sets it, validated as ``[hem]`` is. Pickles
    as its TOML text."""

    def __init__(self) -> None:
        """The built-in configuration (as ``Config.default()``)."""
    @staticmethod
    def default() -> Config:
        """The built-in configuration: the paper's mount, vehicles and duties."""
    @staticmethod
    def from_toml(text: str) -> Config:
        """The built-in configuration with what the TOML ``text`` sets,
        validated as ``hemopt --config`` validates a file (``InputError``
        naming the key and its allowed range otherwise)."""
    @staticmethod
    def from_file(path: str | os.PathLike[str]) -> Config:
        """``from_toml`` of the file at ``path``; messages name the file."""
    def to_toml(self) -> str:
        """The whole configuration as TOML (every value, SI units), which
        ``from_toml`` and ``hemopt --config`` read back to the same values."""
    def __getitem__(self, key: str, /) -> float:
        """The ``[hem]`` value ``key`` in its SI unit (``parameters()`` lists
        each key with its unit)."""
    def __setitem__(self, key: str, value: float, /) -> None:
        """Set the ``[hem]`` value ``key`` (SI unit), validated as ``[hem]``
        is; the configuration is unchanged when it is refused."""
    def __contains__(self, key: str, /) -> bool:
        """Whether ``key`` is a real-valued ``[hem]`` key."""
    def keys(self) -> list[str]:
        """The real-valued ``[hem]`` keys, in the order of ``parameters()``."""
    def hem(self) -> dict[str, float]:
        """Every real-valued ``[hem]`` key with its value (SI units)."""
    def with_hem(self, **values: float) -> Config:
        """A copy with the given ``[hem]`` values (SI units), validated
        together; this configuration is left as it is."""
    def design_variables(self) -> list[Variable]:
        """The ``[design] variables`` in order: the columns of a design
        array, each a ratio to the original mount's value within
        ``[lower, upper]`` (dimensionless)."""
    def __eq__(self, value: object, /) -> bool:
        """Whether both configurations hold the same values."""
    def __repr__(self) -> str:
        """``hemopt.Config(k_r=…, …)``: the ``[hem]`` values that differ
        from the built-in ones (``…`` when other tables differ too)."""
    def __copy__(self) -> Config: ...
    def __deepcopy__(self, memo: Any) -> Config: ...
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled as its TOML text (``from_toml`` rebuilds it)."""

def parameters() -> list[Parameter]:
    """The mount's real-valued ``[hem]`` parameters: key, symbol, SI unit,
    allowed range, built-in value, meaning."""

@type_check_only
class Measures(TypedDict):
    objective: npt.NDArray[np.float64]
    """(n,): the duty's objective of each design, in ``objective_unit``: the
    run-up's band-limited mean square (N² or (m/s²)²), a low-speed duty's
    ``W_k``-weighted RMS (N or m/s²)."""
    improvement_percent: npt.NDArray[np.float64]
    """(n,): 100 (J₀ − J) / J₀ against the baseline (%)."""
    peak: npt.NDArray[np.float64]
    """(n,): largest band-limited magnitude of the signal (N or m/s²)."""
    wk_rms: npt.NDArray[np.float64]
    """(n,): the signal's ISO 2631-1 W_k-weighted RMS (N or m/s²)."""
    wk_peak: npt.NDArray[np.float64]
    """(n,): its largest weighted magnitude (N or m/s²)."""
    shake_rms_mm: npt.NDArray[np.float64]
    """(n,): RMS over the mounts of each one's RMS relative motion (mm)."""
    mount_relative_motion_rms_mm: npt.NDArray[np.float64]
    """(n, mounts): each mount's RMS relative motion along its axis (mm)."""
    mount_relative_motion_peak_mm: npt.NDArray[np.float64]
    """(n, mounts): each mount's largest relative motion (mm)."""
    baseline_objective: float
    objective_unit: str
    signal: str
    started_unix_s: float
    """When the work began, after the GIL was released (s since the epoch)."""
    finished_unix_s: float

@overload
def evaluate(
    config: Config,
    model: int,
    designs: npt.ArrayLike,
    duty: str = ...,
    *,
    measures: Literal[False] = ...,
    threads: int | None = ...,
) -> npt.NDArray[np.float64]:
    """Each row of ``designs`` (an ``(n, k)`` array of ratios in the order of
    ``[design] variables``) in model No. ``model`` (1, 2 or 3) under ``duty``
    (``"run-up"``, ``"idle"``, ``"road"``, ``"idle+road"``), against the
    baseline, on every core (``threads``: a pool of that many instead) with
    the GIL released. Returns the ``(n,)`` objectives, or with
    ``measures=True`` every measure."""

@overload
def evaluate(
    config: Config,
    model: int,
    designs: npt.ArrayLike,
    duty: str = ...,
    *,
    measures: Literal[True],
    threads: int | None = ...,
) -> Measures: ...
def _check(config: Config, model: int, designs: npt.ArrayLike, duty: str = ...) -> None: ...
def dynamic_stiffness(
    config: Config, frequencies_hz: npt.ArrayLike, amplitude_m: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The mount on a shaker at displacement amplitude ``amplitude_m`` (m, at
    most 10 mm) and each of ``frequencies_hz`` (Hz, 1 mHz to 2 kHz): ``|K|``
    (N/m) and the loss angle (degrees), as ``hemopt dynstiff`` measures
    them."""

def log_frequencies(fmin: float, fmax: float, points: int) -> npt.NDArray[np.float64]:
    """``points`` frequencies from ``fmin`` to ``fmax`` (Hz), evenly spaced in
    their logarithm: the grid of ``hemopt dynstiff``."""

def optimize(
    config: Config,
    model: int,
    *,
    budget: int | None = None,
    seed: int | None = None,
    objective: Literal["paper", "two-duty"] = "paper",
    via: int | None = None,
) -> dict[str, Any]:
    """Directed Tabu Search over model No. ``model``'s design (``budget``
    evaluations, default ``reproduce.budget``; ``seed`` default
    ``reproduce.seed``), or with ``via`` (2 or 3) model No. 1 through that
    cheap model. Returns the document of ``hemopt optimize --json``:
    ``global`` (``ratios``, ``objective``, ``improvement_percent``,
    ``design``), ``baseline_objective``, ``local_optima``, ``evaluations``,
    ``objective_unit``, ``bound_notes``, ``work`` …"""

def _fit(
    config: Config,
    files: Sequence[str] | None,
    text: str | None,
    amplitude_mm: float | None,
    params: Sequence[str] | None,
    starts: int,
    seed: int,
) -> dict[str, Any]: ...
def simulate(
    config: Config,
    model: int,
    design: npt.ArrayLike | None = None,
    *,
    duty: str | None = None,
    rpm: float | None = None,
    duration_s: float | None = None,
) -> dict[str, npt.NDArray[np.float64]]:
    """The time series of ``design`` (ratios; default the baseline) in model
    No. ``model``: the configured run-up (default), a ``duty``, or the engine
    at ``rpm`` for ``duration_s`` (s, default 1). A dict of column → array,
    each name with its unit (``t_s``, ``engine_speed_rpm``,
    ``transmitted_force_n``, ``mount1_relative_motion_mm`` …), the columns of
    ``hemopt simulate``'s CSV."""

def modes(
    config: Config,
    model: int,
    design: npt.ArrayLike | None = None,
    *,
    rubber_only: bool = False,
) -> dict[str, Any]:
    """The modes of model No. 1 or 2 for ``design`` (default the baseline):
    the document of ``hemopt modes --json`` (``frame``: the frame the
    coordinates are named in, ISO 8855; ``modes``: undamped, each
    ``frequency_hz`` and ``description``; ``damped``: per linearization of the
    decoupler, each mode's ``frequency_hz``, ``damped_frequency_hz``,
    ``damping_ratio``, energy shares; ``crossings`` with the engine
    orders)."""
