"""spinwing from Python: the Bhushan & Tomlin spinning-wing robot simulator.

The same library as the ``spinwing`` command line, so every result equals the CLI's byte for
byte::

    import spinwing
    robot = spinwing.Robot("calibrated", set={"drive.voltage_v": 2.5})
    trace = robot.simulate(model="reduced", duration=2.0)
    trace["f_wing_rev_s"]          # numpy float64 array, rev/s
    trace.metrics()["lift_mg"]     # metrics.json as a dict
    image = spinwing.render(robot, at=1.9, camera="ratchet", overlay=True)  # (H, W, 4) uint8
    table = spinwing.sweep(robot, vary={"drive.voltage_v": [2.0, 2.5, 3.0]})

Bad input raises ``ValueError`` naming the key (as the CLI's messages do); a model that
diverges, or a machine without a graphics adapter, raises ``RuntimeError``. Long runs release
the GIL and stop on Ctrl-C.
"""

from __future__ import annotations

import os as _os
import stat as _stat
import tempfile as _tempfile
from typing import Any, Dict, Literal, Mapping, Optional, Sequence, Union

import numpy as np


def _runtime_dir() -> None:
    """Gives Mesa's EGL a private runtime folder when XDG_RUNTIME_DIR is unset or unusable, as
    the spinwing binary does (src/main.rs), so headless renders find the same adapters and draw
    the same pixels as the CLI, without EGL's complaint on stderr."""
    d = _os.environ.get("XDG_RUNTIME_DIR")
    try:
        st = _os.stat(d) if d else None
        if st and _stat.S_ISDIR(st.st_mode) and st.st_uid == _os.getuid() and not st.st_mode & 0o077:
            return
        path = _os.path.join(_tempfile.gettempdir(), f"spinwing-runtime-{_os.getuid()}")
        _os.makedirs(path, exist_ok=True)
        _os.chmod(path, 0o700)
        _os.environ["XDG_RUNTIME_DIR"] = path
    except OSError:
        pass


_runtime_dir()

#: The two models, as every function's ``model`` takes them.
Model = Literal["reduced", "rigid"]

from ._spinwing import (  # noqa: E402 (after the environment is set for Mesa)
    SPINWING_VERSION,
    Robot,
    SavedRun,
    Simulation,
    SpinwingWarning,
    calibrate_fit as _calibrate_fit,
    compare_models as compare,
    control,
    demo,
    hover,
    keys,
    lockin_study as lockin,
    ratchet_study,
    resonance_search as resonance,
    export,
    paper,
    plot,
    Trace,
    __version__,
    render,
    save_png,
    scale,
    snapshots,
    sweep_merge as _sweep_merge,
    sweep_table as _sweep_table,
    video,
)

__all__ = [
    "Robot",
    "SavedRun",
    "Simulation",
    "SpinwingWarning",
    "Trace",
    "calibrate",
    "compare",
    "control",
    "hover",
    "keys",
    "lockin",
    "ratchet_study",
    "resonance",
    "export",
    "paper",
    "plot",
    "render",
    "save_png",
    "scale",
    "snapshots",
    "demo",
    "sweep",
    "sweep_merge",
    "video",
    "SPINWING_VERSION",
    "__version__",
]


def _column(cells: Sequence[str]) -> np.ndarray:
    """One sweep column as numpy: numbers as float64 (NaN where empty: a failed point or a
    metric that has no value), true/false as bool, anything else as str."""
    filled = [c for c in cells if c != ""]
    if filled and all(c in ("true", "false") for c in filled):
        return np.array([c == "true" for c in cells], dtype=bool)
    try:
        return np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(list(cells), dtype=str)


def _columns(header: Sequence[str], rows: Sequence[Sequence[str]]) -> Dict[str, np.ndarray]:
    """A CSV table as a dict of numpy arrays, a column each (see :func:`sweep`)."""
    columns = list(zip(*rows)) if rows else [() for _ in header]
    out: Dict[str, np.ndarray] = {}
    for name, cells in zip(header, columns):
        if name == "index":
            out[name] = np.array([int(c) for c in cells], dtype=np.int64)
        elif name == "status":
            out[name] = np.array(list(cells), dtype=str)
        else:
            out[name] = _column(cells)
    return out


def sweep(
    robot: Robot,
    vary: Mapping[str, Union[Sequence[Any], np.ndarray]],
    model: Model = "reduced",
    duration: Optional[float] = None,
    csv: Optional[str] = None,
    where: Optional[Sequence[str]] = None,
    best: Optional[str] = None,
    shard: Optional[str] = None,
    contact_check: Optional[int] = None,
) -> Dict[str, Any]:
    """Sweeps robot-file keys over the full grid of ``vary`` in parallel, as ``spinwing sweep``.

    ``vary`` maps each key (or the paper's symbol for it) to its values; the grid is row-major
    with the first key slowest, as repeated ``--vary`` flags give it. Numbers are written as the
    CLI writes a range's values, so ``{"drive.voltage_v": np.linspace(2, 3.5, 7)}`` is
    ``--vary drive.voltage_v=2:3.5:7``. ``duration`` (seconds) is ``--duration``.

    Returns a dict of numpy arrays, one entry per column of the CLI's ``sweep.csv``: ``index``,
    each swept key, every metric (``f_wing_rev_s``, ``ledger.e_in_uj``, …; float64, bool for
    flags, str for ``warnings``) and ``status`` (``"ok"`` or why the point failed; its metrics are
    NaN). ``csv`` writes that ``sweep.csv`` (the CLI's bytes) to the given path.

    As the CLI's flags: ``where=["lift_mg>133"]`` (``--where``) adds ``meets``, a bool array of
    the rows that ran and meet every condition; ``best="max:f_wing_rev_s"`` (``--best``) adds
    ``best``, the position of the best row that meets them (``None`` if none); ``shard="0/4"``
    (``--shard``) runs every 4th point from the first (``csv`` then writes the shard's CSV, for
    :func:`sweep_merge`); ``contact_check=3`` (``--contact-check``) re-runs the best three with
    the contact ratchet and adds ``contact_check``, contact-check.csv's columns as arrays.
    """
    header, rows, meets, best_row, checked = _sweep_table(
        robot, list(vary.items()), model, duration, csv, where, best, shard, contact_check
    )
    out: Dict[str, Any] = dict(_columns(header, rows))
    if where:
        out["meets"] = np.array(meets, dtype=bool)
    if best is not None:
        out["best"] = best_row
    if checked is not None:
        out["contact_check"] = _columns(*checked)
    return out


def sweep_merge(paths: Sequence[Union[str, "_os.PathLike[str]"]], out: Optional[str] = None) -> str:
    """Joins the shard CSVs of one sweep into the CSV the unsharded sweep writes, as
    ``spinwing sweep-merge``; writes it to ``out`` if given and returns its text. ``ValueError``
    names the shard that is missing, doubled or from another sweep."""
    return _sweep_merge([_os.fspath(p) for p in paths], out)


def calibrate(
    robot: Robot,
    fit: Mapping[str, Sequence[float]],
    target: Mapping[str, float],
    model: Model = "reduced",
    grid: int = 21,
    tolerance: float = 1e-3,
    out: Optional[Union[str, "_os.PathLike[str]"]] = None,
) -> Dict[str, Any]:
    """Fits robot-file keys so the model's metrics reach measured values, as
    ``spinwing calibrate --fit KEY=LO:HI --target METRIC=VALUE`` does.

    ``fit`` maps each key (or the paper's symbol for it) to its ``(lo, hi)`` bounds; ``target``
    maps metrics of ``metrics.json`` to their measured values. Returns a dict: ``robot`` (the
    fitted ``Robot``), ``params`` (key → ``(value, standard error or None)``), ``targets``
    (metric → ``(target, achieved)``), ``cost``, ``evaluations`` (model runs) and ``metrics``
    (the fitted robot's ``metrics.json``) and ``text`` (the fitted robot file: the source's text
    with the fitted lines changed in place, marked FITTED). ``out`` writes that file, as
    ``--out`` does (byte for byte the CLI's). ``ValueError`` when a target is not reached
    within ``tolerance`` (relative): nothing is written.
    """
    bounds = []
    for key, b in fit.items():
        try:
            lo, hi = b
            bounds.append((key, (float(lo), float(hi))))
        except (TypeError, ValueError):
            raise ValueError(f"fit {key}: expected (lo, hi) bounds, got {b!r}") from None
    targets = []
    for metric, value in target.items():
        try:
            targets.append((metric, float(value)))
        except (TypeError, ValueError):
            raise ValueError(f"target {metric}: expected a number, got {value!r}") from None
    return _calibrate_fit(robot, bounds, targets, model, grid, tolerance, out)
