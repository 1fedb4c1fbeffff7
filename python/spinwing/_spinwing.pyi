"""Type stubs of the native half of spinwing (the Rust extension module)."""

from os import PathLike
from pathlib import Path
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
SPINWING_VERSION: str

Model = Literal["reduced", "rigid"]
Camera = Literal["hero", "bottom", "ratchet", "steel-spring", "exploded", "side", "scale", "flight"]
BackendName = Literal["auto", "vulkan", "gl", "metal", "dx12"]
VideoFormat = Literal["auto", "mp4", "gif", "png"]
Value = Union[float, int, str, bool]
StrPath = Union[str, PathLike[str]]

class SpinwingWarning(UserWarning):
    """A warning about a run: the text the command line prints as ``WARNING: ...``."""

class Robot:
    """A robot ready to simulate: ``Robot("calibrated" | "printed" | path, set={key: value})``.

    ``set`` overrides robot-file keys (or the paper's symbols, ``k_con``) in order, exactly as
    ``spinwing --set key=value``; a bad key or value raises ``ValueError`` naming it.
    """

    def __init__(self, robot: str = "calibrated", set: Optional[Mapping[str, Value]] = None) -> None: ...
    @property
    def source(self) -> str:
        """The robot as given: ``"calibrated"``, ``"printed"`` or a path."""
    @property
    def name(self) -> str:
        """The robot file's ``name``."""
    @property
    def overrides(self) -> List[str]:
        """The overrides applied, as ``key=value`` texts."""
    def keys(self) -> List[str]:
        """Every robot-file key (dotted), in file order."""
    def __getitem__(self, key: str) -> Any:
        """A robot-file key's value (``KeyError`` naming the nearest keys if there is none)."""
    def __contains__(self, key: str) -> bool: ...
    def to_toml(self) -> str:
        """The robot file, overrides applied, as TOML text."""
    def with_set(self, set: Mapping[str, Value]) -> "Robot":
        """A copy with more overrides after these."""
    def simulate(
        self,
        model: Model = "reduced",
        duration: Optional[float] = None,
        ratchet: Optional[Literal["ideal", "toothed", "contact"]] = None,
    ) -> "Trace":
        """Runs a model (``spinwing simulate``); ``duration`` in seconds (``None``: the file's),
        ``ratchet`` sets ``ratchet.kind``. Releases the GIL; Ctrl-C raises ``KeyboardInterrupt``;
        a run that diverges raises ``RuntimeError``."""

class Trace:
    """A simulation's time series: ``trace["f_wing_rev_s"]`` is a float64 array."""

    def __getitem__(self, name: str) -> npt.NDArray[np.float64]:
        """A channel by its ``trace.csv`` column name (``KeyError`` if there is none)."""
    def __contains__(self, name: str) -> bool: ...
    def __len__(self) -> int: ...
    @property
    def time_s(self) -> npt.NDArray[np.float64]:
        """Sample times, seconds."""
    @property
    def channels(self) -> Dict[str, str]:
        """Every channel's name (``trace.csv``'s columns, in order, a contact-ratchet trace's
        per-beam ones too) → unit."""
    @property
    def flight(self) -> Optional[Dict[str, npt.NDArray[np.float64]]]:
        """A free run's ``flight.csv`` channels (``flight.mode = "free"``); ``None`` clamped."""
    @property
    def model(self) -> Model: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def provenance(self) -> Dict[str, Any]:
        """What produced the trace, as in metrics.json."""
    def metrics(self) -> Dict[str, Any]:
        """The steady-state metrics: exactly ``metrics.json``."""
    def metrics_json(self) -> str:
        """``metrics.json``'s text as the CLI writes it."""
    def to_csv(self, path: StrPath) -> Path:
        """Writes the CLI's ``trace.csv`` to ``path``; returns the path."""
    def record(self, path: StrPath, every: Optional[int] = None) -> Path:
        """Writes the run as a Rerun recording (``--record``); returns the path."""
    def save(self, out: StrPath) -> Tuple[Path, Path]:
        """Writes ``trace.csv`` and ``metrics.json`` (a free run's ``flight.csv`` too) into the
        folder ``out``."""

def render(
    robot: Robot,
    trace: Optional[Trace] = None,
    at: Union[float, str] = 1.9,
    camera: Camera = "hero",
    width: int = 1280,
    height: int = 720,
    overlay: bool = False,
    model: Model = "reduced",
    backend: BackendName = "auto",
    out: Optional[StrPath] = None,
    exposure_us: float = 0.0,
) -> npt.NDArray[np.uint8]:
    """One still at ``at`` seconds as an ``(height, width, 4)`` RGBA array (``spinwing render``);
    ``out`` also writes the CLI's PNG; ``exposure_us`` blurs it over the shutter's open time
    (``--exposure-us``). ``RuntimeError`` when there is no graphics adapter."""

def calibrate_fit(
    robot: Robot,
    fit: Sequence[Tuple[str, Tuple[float, float]]],
    target: Sequence[Tuple[str, float]],
    model: Model = "reduced",
    grid: int = 21,
    tolerance: float = 1e-3,
    out: Optional[StrPath] = None,
) -> Dict[str, Any]:
    """``spinwing.calibrate``'s native half (``spinwing calibrate``)."""

def compare_models(robot: Robot, duration: Optional[float] = None) -> Dict[str, Any]:
    """Both models on one robot (``spinwing compare``; ``spinwing.compare``): ``rows`` (one dict
    per metric of compare.csv: ``metric``, ``reduced``, ``rigid``, ``difference``, ``relative``,
    each ``None`` where compare.csv's cell is empty), ``reduced`` and ``rigid`` (``Trace``s) and
    ``markdown``."""

def export(
    robot: Robot,
    out: StrPath,
    model: Model = "reduced",
    from_: float = 1.9,
    to: float = 1.912,
    slowmo: float = 100.0,
    scale: float = 1.0,
    loop: bool = False,
) -> Path:
    """The robot animated over ``from_``…``to`` s as binary glTF 2.0 (``spinwing export``; the
    CLI's bytes); returns the path. ``loop=True`` ends it on the whole coil cycles with the
    smallest loop seam (``--loop``). ``ValueError`` for a bad window, model or path."""

def paper(
    set: Optional[Mapping[str, Value]] = None, mechanism: bool = True
) -> List[Dict[str, str]]:
    """Every number in the paper's text beside spinwing's (``spinwing paper``): exactly
    ``paper.json``, one dict per row (quantity, section, paper, spinwing, verdict, note);
    ``mechanism=False`` leaves out the mechanism's rows (``--no-mechanism``, a minute's run)."""

def save_png(image: npt.NDArray[np.uint8], path: StrPath) -> Path:
    """Writes an ``(height, width, 4)`` uint8 array as a PNG with spinwing's encoder."""

def resonance_search(
    robot: Robot,
    from_: float = 480.0,
    to: float = 530.0,
    step: float = 1.0,
    model: Model = "reduced",
    duration: Optional[float] = None,
    csv: Optional[StrPath] = None,
) -> Dict[str, Any]:
    """The drive frequency stepped (``spinwing resonance``; ``spinwing.resonance``): resonance.csv's
    columns as arrays, the ``coil`` and ``f_wing`` peaks, the ``summary`` text."""

def control(robot: Robot, model: Model = "reduced", duration: Optional[float] = None) -> Dict[str, Any]:
    """The PI loop of ``spinwing control`` (gains: the ``control.*`` keys): control.csv's columns
    as arrays, its ``summary`` and the run's ``trace``."""

def hover(robot: Robot, duration: Optional[float] = None) -> Dict[str, Any]:
    """The height hold of ``spinwing hover`` (the rigid model, ``flight.mode = "free"``; gains:
    the ``hover.*`` keys): hover.csv's columns as arrays, its ``summary`` and the run's
    ``trace``."""

def keys(robot: Robot, word: Optional[str] = None) -> List[Dict[str, Any]]:
    """Every robot-file key as ``spinwing keys`` lists it: ``key``, ``unit``, ``value``, ``range``,
    ``source``, ``aliases``; ``word`` filters them."""

def snapshots(
    robot: Robot,
    out: StrPath,
    model: Model = "reduced",
    frames: int = 8,
    at: Optional[Union[float, str]] = None,
    width: int = 1280,
    height: int = 720,
    backend: BackendName = "auto",
    exposure_us: float = 0.0,
) -> Dict[str, Path]:
    """The still set of ``spinwing snapshots`` written into ``out``: file name → path (the CLI's
    bytes). ``RuntimeError`` without a graphics adapter."""

def demo(out: StrPath = "renders", duration: float = 2.0) -> Dict[str, Any]:
    """``spinwing demo`` into ``out`` (``duration`` s of simulated time per run): ``index`` (the
    folder's README.md, a Path) and ``files`` (dicts ``path``, ``what``, in the index's order) —
    the CLI's bytes. ``RuntimeError`` without a graphics adapter."""

def scale(
    robot: Robot, mass_factor: float, voltage_exponent: float = 0.0, out: Optional[StrPath] = None
) -> Dict[str, Any]:
    """The robot scaled to ``mass_factor`` times its mass (``spinwing scale``): ``robot`` (a
    :class:`Robot`), ``markdown`` (scale.md), ``original`` and ``scaled`` (their metrics);
    ``out`` writes scale.md and scaled-robot.toml there."""

def ratchet_study(
    robot: Robot, duration: Optional[float] = None, out: Optional[StrPath] = None
) -> Dict[str, Any]:
    """The contact ratchet's studies (``spinwing ratchet``): ``markdown`` (ratchet.md) and
    ``cases`` (``name``, ``label``, ``overrides``, ``status``, ``metrics`` or ``None``); ``out``
    writes ratchet.md/.csv/.png/.svg."""

def lockin_study(
    robot: Robot,
    voltages: Tuple[float, float, int] = (2.4, 3.4, 6),
    teeth: Sequence[int] = (20, 45),
    duration: Optional[float] = None,
    out: Optional[StrPath] = None,
) -> Dict[str, Any]:
    """Catch locks (``spinwing lockin``): ``markdown`` (lockin.md) and ``points`` (lockin.csv's
    columns and ``metrics`` or ``None``); ``voltages`` is ``(LO, HI, N)`` volts; ``out`` writes
    lockin.md/.csv/.png/.svg."""

def plot(
    trace: Trace, figure: Literal["fig5", "fig3", "drive"] = "fig5", out: Optional[StrPath] = None
) -> npt.NDArray[np.uint8]:
    """One figure of ``spinwing plot`` as an ``(height, width, 4)`` RGBA array; ``out`` (a folder)
    also writes the CLI's ``STEM.png`` and ``STEM.svg``."""

class SavedRun:
    """A run ``Simulation.save()`` copied, for ``Simulation.restore``."""

class Simulation:
    """A run advanced call by call, the drive set between calls:
    ``Simulation(robot, model="reduced", duration=None)``. Without input changes any sequence
    of calls gives the bits of ``Robot.simulate``; a call past ``duration`` raises
    ``ValueError``."""

    STATE: List[str]
    def __init__(self, robot: Robot, model: Model = "reduced", duration: Optional[float] = None) -> None: ...
    def reset(self) -> None:
        """Back to t = 0 with the robot file's drive."""
    def step(self, dt: float) -> None:
        """Advances by ``dt`` seconds (> 0)."""
    def advance_to(self, t: float) -> None:
        """Advances to ``t`` seconds."""
    def set_input(
        self,
        voltage: Optional[float] = None,
        frequency_hz: Optional[float] = None,
        waveform: Optional[Literal["square", "sine", "pwm", "table"]] = None,
        duty: Optional[float] = None,
    ) -> None:
        """Sets the drive (V_max in V, the drive frequency in Hz, the carrier's shape and the
        PWM duty in (0, 1)) from the time reached on."""
    @property
    def input(self) -> Dict[str, Any]:
        """The drive now: ``voltage`` (V), ``frequency_hz`` (Hz), ``waveform`` and ``duty``."""
    @property
    def time(self) -> float:
        """The time reached, s."""
    @property
    def duration(self) -> float:
        """The end of the run, s."""
    @property
    def state(self) -> npt.NDArray[np.float64]:
        """θ_coil (°), ω_coil (rad/s), θ_con (°), θ_wing (°), f_wing (rev/s), V_s (V)."""
    def sample(self) -> Dict[str, float]:
        """Every channel now, by its ``trace.csv`` name."""
    def flight(self) -> Optional[Dict[str, float]]:
        """The free body now (``flight.csv``'s channels by name) for a rigid run with
        ``flight.mode = "free"``; ``None`` when clamped or with the reduced model."""
    @property
    def trace(self) -> Trace:
        """The run so far."""
    def save(self) -> SavedRun:
        """A copy of the run now (reduced model)."""
    def restore(self, saved: SavedRun) -> None:
        """Goes back to a saved run."""

def video(
    robot: Robot,
    out: StrPath,
    model: Model = "reduced",
    camera: Camera = "hero",
    from_: float = 1.9,
    to: float = 1.912,
    fps: float = 30.0,
    slowmo: float = 200.0,
    strobe: Optional[float] = None,
    debug: bool = False,
    overlay: bool = False,
    format: VideoFormat = "auto",
    width: int = 1280,
    height: int = 720,
    backend: BackendName = "auto",
    exposure_us: float = 0.0,
    record: Optional[StrPath] = None,
) -> Path:
    """A simulation as a video or image sequence (``spinwing video``; ``exposure_us`` as
    ``--exposure-us``); returns the path written."""

def sweep_table(
    robot: Robot,
    vary: Sequence[Tuple[str, Union[Sequence[Value], npt.NDArray[Any]]]],
    model: Model = "reduced",
    duration: Optional[float] = None,
    csv: Optional[StrPath] = None,
    where_: Optional[Sequence[str]] = None,
    best: Optional[str] = None,
    shard: Optional[str] = None,
    contact_check: Optional[int] = None,
) -> Tuple[
    List[str],
    List[List[str]],
    List[bool],
    Optional[int],
    Optional[Tuple[List[str], List[List[str]]]],
]:
    """The native half of :func:`spinwing.sweep`: the CLI's sweep.csv as header and rows, the
    rows that meet ``where_``, the best row, the contact check's table."""

def sweep_merge(paths: Sequence[str], out: Optional[StrPath] = None) -> str:
    """The native half of :func:`spinwing.sweep_merge`."""
