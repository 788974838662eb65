"""Type stubs of the Python module `stray` (python/*.cpp; reference: docs/python.md).

Units as on the command line: angles in degrees (*_deg), lengths in mm or km as named, irradiance
in W/m^2 (*_w_m2), PST dimensionless (E_out/E_in), errors 1 sigma.
"""
from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]
Degrees = Union[str, float, Sequence[float], FloatArray]  # 'A:B:STEP' (inclusive), a number, a sequence
ScenarioLike = Union[None, str, "PathLike[str]", Mapping[str, Any], "Scenario"]

class InputError(ValueError):
    """Bad input; the message is the CLI's exit-2 message after 'stray: error: '."""

def set_log_level(level: str) -> None:
    """'debug', 'info' (default), 'warn' (as --quiet) or 'error': messages on stderr."""

class Scenario:
    """A checked scenario (keys and units: scenario_reference())."""
    def __init__(self, source: ScenarioLike = None) -> None: ...
    @staticmethod
    def load(path: Union[str, "PathLike[str]"]) -> "Scenario": ...
    @staticmethod
    def defaults() -> "Scenario": ...
    def set(self, key: str, value: Any) -> None:
        """One key in its unit, checked as `stray run --set KEY=VALUE`."""
    def update(self, keys: Mapping[str, Any]) -> None: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> dict: ...
    @property
    def file(self) -> str: ...

def scenario_reference() -> str:
    """Every scenario key with unit, default and meaning (`stray run --print-defaults`)."""

class Baffle:
    """A baffle mesh of named parts (sensor frame, boresight +z)."""
    @property
    def parts(self) -> list[str]: ...
    @property
    def triangles(self) -> int: ...
    @property
    def source(self) -> str: ...
    @property
    def bbox_mm(self) -> tuple[list[float], list[float]]:
        """((x, y, z) low, (x, y, z) high) in mm."""
    def export(self, path: str, units: str = "mm") -> None: ...

def generate_baffle(preset: str = "vaned", settings: Mapping[str, Any] = ...) -> Baffle:
    """`stray baffle generate --preset PRESET --set KEY=VALUE`; settings in each key's unit (length_mm, ...)."""

def import_baffle(path: str, units: str = "mm") -> Baffle: ...

class PstResult:
    """A traced PST curve, one entry per (theta, psi) point."""
    theta_deg: FloatArray       # off-axis angle, degrees, (n,)
    psi_deg: FloatArray         # azimuth, degrees, (n,)
    pst: FloatArray             # PST = E_out/E_in, dimensionless, (n,)
    pst_err: FloatArray         # 1 sigma of pst, (n,)
    direct: FloatArray          # order-0 part, (n,)
    direct_err: FloatArray
    scattered: FloatArray       # orders >= 1, (n,)
    scattered_err: FloatArray
    truncated_fraction: FloatArray
    by_order: FloatArray        # (n, max_order + 1), column k = exactly k scatter events
    part_names: list[str]
    by_part: dict[str, FloatArray]  # part name -> (n,), scattered PST by the part of the last scatter
    mechanism_names: list[str]  # direct, baffle, optics_scatter, ghost
    by_mechanism: FloatArray    # (n, 4)
    receiver: str
    method: str
    rays: int                   # paths traced per angle (adjoint: per receiver)
    target_reached: bool
    seed: int
    seconds: float              # wall time, s
    def points(self) -> list[dict]:
        """The points as `stray pst --json` lists them."""
    def csv(self) -> str:
        """The CSV of `stray pst --out FILE.csv`."""
    def __len__(self) -> int: ...

def pst(scenario: ScenarioLike = None, *, baffle: Union[None, str, "PathLike[str]", Baffle] = None,
        material: Union[None, str, Sequence[str]] = None, angles: Optional[Degrees] = None,
        azimuth_deg: Optional[Degrees] = None, rays: Optional[int] = None, method: Optional[str] = None,
        receiver: str = "exit", mask: Optional[str] = None, aperture_radius_mm: Optional[float] = None,
        focal_length_mm: Optional[float] = None, slit_width_deg: Optional[float] = None, units: str = "mm",
        max_order: Optional[int] = None, target_rel_err: Optional[float] = None, seed: int = 1,
        threads: Optional[int] = 0) -> PstResult:
    """PST(theta, psi), as `stray pst --json` (same numbers for the same inputs and seed):
    baffle=PATH with material= and angles= (no scenario) is `stray pst --baffle PATH`, with its defaults;
    otherwise the scenario (default: the built-in one) with the arguments over it. Angles in degrees,
    lengths in mm; receiver 'exit' or 'focal'."""

class AlbedoCase:
    altitude_km: float
    elevation_deg: float
    entrance_irradiance_w_m2: float   # E_G, W/m^2
    normal_irradiance_w_m2: float     # sum of E_n, W/m^2
    visible_cap_area_km2: float
    contributing_area_km2: float
    min_earth_off_axis_deg: float
    sun_off_axis_deg: float
    sun_blocked: bool
    spectrum_theta_deg: FloatArray     # (theta_bins,), bin centres in degrees
    spectrum_psi_deg: FloatArray       # (psi_bins,)
    spectrum_entrance_w_m2: FloatArray  # (theta_bins, psi_bins), W/m^2 per bin
    spectrum_normal_w_m2: FloatArray    # (theta_bins, psi_bins), W/m^2 per bin
    exit_irradiance_w_m2: Optional[float]   # with pst_exit/pst_focal only
    exit_irradiance_err_w_m2: Optional[float]
    focal_irradiance_w_m2: Optional[float]
    focal_irradiance_err_w_m2: Optional[float]
    sun_exit_irradiance_w_m2: Optional[float]
    sun_focal_irradiance_w_m2: Optional[float]
    meets_requirement: Optional[bool]

def albedo(scenario: ScenarioLike = None, *, pst_exit: Union[None, PstResult, str] = None,
           pst_focal: Union[None, PstResult, str] = None, altitudes_km: Optional[Degrees] = None,
           elevations_deg: Optional[Degrees] = None, seed: int = 1, threads: Optional[int] = None) -> list[AlbedoCase]:
    """The scenario's Earth-albedo cases (altitudes in km, elevations in degrees), W/m^2."""

class FocalMap:
    irradiance_w_m2: FloatArray  # (rows, cols), W/m^2 (collimated: per E_in = 1 W/m^2)
    extent_mm: list[float]       # (left, right, bottom, top), mm, for imshow(extent=...)
    pixel_area_m2: float
    integral_w: float            # sum(irradiance * pixel area), W
    direct_power_w: float
    scattered_power_w: float
    mean_w_m2: float
    mean_err_w_m2: float
    focal_length_mm: float
    source: str

def focal_map(scenario: ScenarioLike = None, *, altitude_km: Optional[float] = None,
              elevation_deg: Optional[float] = None, source: str = "earth", theta_deg: Optional[float] = None,
              psi_deg: float = 0.0, rays: int = 1000000, pixels: int = 256, size_mm: Optional[float] = None,
              max_order: Optional[int] = None, seed: int = 1, threads: Optional[int] = None) -> FocalMap:
    """Focal-plane irradiance map in W/m^2 (`stray render --scenario`, or --pst-map with theta_deg)."""

def detect(stray_w_m2: float, *, scenario: ScenarioLike = None, seed: int = 1) -> dict:
    """Detection verdict against focal stray irradiance stray_w_m2 in W/m^2 (`stray detect --json`)."""

def run(scenario: ScenarioLike = None, *, quick: bool = False, out: Optional[str] = None, seed: int = 1,
        threads: Optional[int] = None) -> dict:
    """The whole chain of `stray run`; returns its summary.json as a dict."""
