# Type stubs of the mesoscan module, for IDEs and type checkers. Options
# classes list their fields with the library's defaults (checked by the
# tests against the module); keyword arguments of the functions are these
# fields (see the module's docstring).
from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike]
_F32 = npt.NDArray[np.float32]
_U16 = npt.NDArray[np.uint16]
_U8 = npt.NDArray[np.uint8]
_Photo = Union[_Path, _U8]

class InputError(ValueError): ...

class AutoExposureOptions:
    """Auto exposure on the white frame."""
    high: float  # default 0.9
    low: float  # default 0.6
    max_steps: int  # default 8
    percentile: float  # default 0.999
    target: float  # default 0.8
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class BilateralOptions:
    """The bilateral filter of the normal map."""
    fill_holes: bool  # default False
    min_neighbours: int  # default 3
    radius: int  # default 0
    sigma_range: float  # default 0.05
    sigma_spatial: float  # default 1.5
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class CameraAboveScreenOptions:
    """A webcam on top of one screen (thesis fig. 5.1a)."""
    camera_pitch_deg: float  # default nan
    camera_height: int  # default 720
    camera_width: int  # default 1280
    distance_mm: float  # default 250.0
    field_of_view_mm: float  # default 60.0
    pixel_pitch_mm: float  # default 0.1796
    sample_below_mm: float  # default 120.0
    sample_tilt_deg: float  # default 0.0
    screen_gap_mm: float  # default 10.0
    screen_height_px: int  # default 1080
    screen_offset_mm: float  # default 0.0
    screen_width_px: int  # default 1920
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class CameraCalibrationOptions:
    """Camera calibration from target photos."""
    fix_k3: bool  # default True
    min_images: int  # default 3
    target: TargetOptions  # default ...
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class CaptureOptions:
    """What `mesoscan capture` does per frame."""
    auto_exposure: bool  # default False
    auto_exposure_options: AutoExposureOptions  # default ...
    average: int  # default 1
    bracket: int  # default 1
    bracket_stops: float  # default 2.0
    retries: int  # default 2
    retry_wait_ms: int  # default 1000
    settle_ms: int  # default 200
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class CodifyOptions:
    """One-pass pixel codification (thesis 5.9)."""
    ambiguous_contrast: float  # default 0.003
    max_ambiguous_bits: int  # default 4
    max_candidate_spread: float  # default 2.0
    min_bit_contrast: float  # default 0.0
    min_strong_share: float  # default 0.4
    range: float  # default 1.0
    rule: str  # default 'half'
    strong_contrast: float  # default 0.2
    threshold: float  # default 0.02
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class DiffuseFallbackOptions:
    """Photometric stereo where no highlight."""
    cell_px: int  # default 32
    lcd_falloff: float  # default 0.0
    max_misfit: float  # default 0.15
    min_level: float  # default 0.003
    step: int  # default 8
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class IntegrateOptions:
    """Normal integration to a height map."""
    discontinuity_mm: float  # default 0.02
    max_iterations: int  # default 2000
    method: str  # default 'poisson'
    reweight_passes: int  # default 4
    tolerance: float  # default 1e-05
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class LobeCorrectionOptions:
    """Glossy lobes' mirror points (phase)."""
    iterations: int  # default 8
    lcd_falloff: float  # default -1.0
    lobe_samples: int  # default 12
    max_residual: float  # default 1.0
    max_width_error: float  # default 0.25
    min_blur: float  # default 32.0
    min_falloff_share: float  # default 0.2
    window: int  # default 2
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class NeighbourOptions:
    """Isolated normals of models without a coarse period."""
    max_degrees: float  # default 15.0
    min_neighbours: int  # default 4
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class PhaseDecodeOptions:
    """Phase-shift decoding to screen positions."""
    edge_margin: float  # default 1.0
    edge_white_ratio: float  # default 0.97
    edge_window: int  # default 4
    linearise: bool  # default False
    lobe_tolerance: float  # default 0.35
    max_disagreement: float  # default 0.15
    min_coarse_contrast: float  # default 0.85
    min_modulation: float  # default 0.2
    min_white: float  # default 0.01
    min_white_share: float  # default 0.7
    noise_factor: float  # default 4.0
    search_disagreement: float  # default 0.03
    trusted_modulation: float  # default 0.5
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class RecoverOptions:
    """Everything `mesoscan recover` can be told."""
    bilateral: BilateralOptions  # default ...
    codify: CodifyOptions  # default ...
    correct_lobes: bool  # default True
    diffuse: DiffuseFallbackOptions  # default ...
    diffuse_fallback: bool  # default False
    filter: bool  # default False
    lobe: LobeCorrectionOptions  # default ...
    mask: str  # default 'lit'
    mask_image: Optional[_Path]  # default None
    mask_polygon: List[npt.NDArray[np.float64]]  # default []
    method: str  # default 'auto'
    neighbours: NeighbourOptions  # default ...
    phase: PhaseDecodeOptions  # default ...
    refine_height: int  # default 0
    spill: SpillOptions  # default ...
    subtract_black: bool  # default True
    threshold: ThresholdOptions  # default ...
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class RelightOptions:
    """The relit picture of a normal map."""
    ambient: float  # default 0.08
    diffuse: float  # default 0.75
    light: npt.NDArray[np.float64]  # default [-1.0, 1.0, 1.5]
    shininess: float  # default 60.0
    specular: float  # default 0.35
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class RenderOptions:
    """The simulator's rendering."""
    ambient: float  # default 0.0
    bit_depth: int  # default 16
    black_level: float  # default 0.0
    cutoff: float  # default 1e-07
    diffuse_albedo: float  # default 0.0
    diffuse_cell_px: int  # default 32
    diffuse_step: int  # default 8
    display_gamma: float  # default 2.2
    exposure: float  # default 0.0
    footprint_samples: int  # default 3
    inverse_distance: bool  # default False
    lcd_falloff: float  # default 0.0
    lobe_samples: int  # default 16
    noise_sigma: float  # default 0.0
    perfect_mirror: bool  # default False
    phong_exponent: float  # default 200.0
    relief_heights: bool  # default False
    seed: int  # default 1
    specular: float  # default 1.0
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class RigOptions:
    """The camera and display of a capture."""
    camera: str  # default 'sim'
    display: str  # default 'auto'
    drop_frames: int  # default 2
    folder_timeout_ms: int  # default 120000
    keep_on_card: bool  # default False
    monitors: List[int]  # default []
    render: RenderOptions  # default ...
    sample: str  # default 'coin'
    sim_cache_mb: float  # default 4096.0
    sim_faults: str  # default ''
    webcam_exposure: float  # default -1.0
    webcam_gain: float  # default -1.0
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class SimulateOptions:
    """What `mesoscan simulate` renders."""
    black_white: bool  # default True
    render: RenderOptions  # default ...
    screen_images: bool  # default False
    single_sources: bool  # default False
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class SofastImportOptions:
    """The SOFAST import."""
    fit_facet: bool  # default True
    min_response_slope: float  # default 0.4
    pixel_pitch_mm: float  # default 1.0
    shape_refine: int  # default 4
    value_min: float  # default -1.0
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class SpillOptions:
    """Glossy-spill rejection."""
    edge_margin: float  # default 0.15
    max_reference_spread: float  # default 0.15
    min_lobe_fraction: float  # default 0.5
    min_reference_pixels: int  # default 20
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class TargetOptions:
    """A planar calibration target."""
    columns: int  # default 4
    first_marker_id: int  # default 0
    marker_ratio: float  # default 0.75
    rows: int  # default 11
    spacing_mm: float  # default 20.0
    type: str  # default 'asymmetric-circles'
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class ThresholdOptions:
    """Thresholds of single and decode (thesis 5.8)."""
    range: float  # default 1.0
    threshold: float  # default 0.1
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class TwoScreenOptions:
    """The thesis's two-screen setup (fig. 5.1b-c)."""
    camera_pitch_deg: float  # default 0.0
    camera_height: int  # default 480
    camera_width: int  # default 640
    distance_mm: float  # default 250.0
    field_of_view_mm: float  # default 48.0
    gap_mm: float  # default 80.0
    pixel_pitch_mm: float  # default 0.2745
    sample_tilt_deg: float  # default 0.0
    screen_height_px: int  # default 1080
    screen_offset_mm: float  # default 0.0
    screen_width_px: int  # default 1920
    def __init__(self) -> None: ...
    def check(self) -> None: ...

class PhaseShiftCode:
    periods: List[float]
    periods_y: List[float]
    cycles: bool
    origin: List[float]
    direction: List[int]
    steps: int
    gamma: float
    value_min: float
    value_max: float
    def __init__(self) -> None: ...

class Model:
    name: str
    type: str
    horizontal_lights: int
    vertical_lights: int
    phase: PhaseShiftCode
    multiplex: npt.NDArray[np.float32]
    demultiplex: npt.NDArray[np.float32]
    def __init__(self) -> None: ...
    @property
    def num_lights(self) -> int: ...
    @property
    def num_patterns(self) -> int: ...
    @property
    def periods(self) -> List[float]: ...
    @property
    def steps(self) -> int: ...
    def check(self) -> None: ...

class Camera:
    width: int
    height: int
    K: npt.NDArray[np.float64]
    distortion: List[float]
    def __init__(self) -> None: ...
    def pixel_ray(self, u: float, v: float) -> npt.NDArray[np.float64]: ...
    def project(self, x_in_camera: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

class Screen:
    name: str
    width_px: int
    height_px: int
    pixel_pitch_mm: npt.NDArray[np.float64]
    camera_from_screen: npt.NDArray[np.float64]
    def __init__(self) -> None: ...
    @property
    def has_shape(self) -> bool: ...
    def point_in_camera(self, sx: float, sy: float) -> npt.NDArray[np.float64]: ...

class SamplePlane:
    point: npt.NDArray[np.float64]
    normal: npt.NDArray[np.float64]
    def __init__(self) -> None: ...

class DisplayResponse:
    values: List[float]
    light: List[float]
    def __init__(self) -> None: ...

class Setup:
    camera: Camera
    screens: List[Screen]
    sample: SamplePlane
    response: DisplayResponse
    def __init__(self) -> None: ...
    @property
    def camera_width(self) -> int: ...
    @property
    def camera_height(self) -> int: ...
    @property
    def num_screens(self) -> int: ...
    @property
    def sample_from_camera(self) -> npt.NDArray[np.float64]: ...
    def check(self) -> None: ...

class SimulatedCapture:
    @property
    def images(self) -> List[_U16]: ...
    @property
    def black(self) -> Optional[_U16]: ...
    @property
    def white(self) -> Optional[_U16]: ...
    @property
    def truth_normals(self) -> _F32: ...
    @property
    def sees_screen(self) -> _U8: ...
    @property
    def single(self) -> bool: ...

class Recovery:
    @property
    def method(self) -> str: ...
    @property
    def setup(self) -> Setup: ...
    @property
    def model(self) -> Model: ...
    @property
    def normals(self) -> _F32: ...
    @property
    def mask(self) -> Optional[_U8]: ...
    @property
    def confidence(self) -> Optional[_F32]: ...
    @property
    def gloss(self) -> Optional[_F32]: ...
    @property
    def screen_points(self) -> Optional[_F32]: ...
    @property
    def height(self) -> Optional[_F32]: ...
    @property
    def slopes(self) -> _F32: ...
    @property
    def linearised(self) -> bool: ...
    def write(self, dir: _Path) -> None: ...

class Surface:
    @property
    def height(self) -> _F32: ...
    @property
    def normals_in_sample(self) -> _F32: ...
    @property
    def relit(self) -> _U8: ...
    @property
    def mm_per_pixel(self) -> float: ...
    def write(self, dir: _Path, mesh: bool = True) -> None: ...

class Mesh:
    @property
    def vertices(self) -> _F32: ...
    @property
    def normals(self) -> _F32: ...
    @property
    def triangles(self) -> npt.NDArray[np.int32]: ...
    def write_ply(self, path: _Path) -> None: ...
    def write_obj(self, path: _Path) -> None: ...

class CameraCalibration:
    @property
    def camera(self) -> Camera: ...
    @property
    def rms_px(self) -> float: ...
    @property
    def images(self) -> List[Dict[str, Any]]: ...

class SofastImport:
    @property
    def name(self) -> str: ...
    @property
    def setup(self) -> Setup: ...
    @property
    def model(self) -> Model: ...
    @property
    def patterns(self) -> List[_U16]: ...
    @property
    def black(self) -> _U16: ...
    @property
    def white(self) -> _U16: ...
    @property
    def facet_mask(self) -> _U8: ...
    @property
    def camera_from_facet(self) -> npt.NDArray[np.float64]: ...
    @property
    def facet_fitted(self) -> bool: ...
    @property
    def corners_px(self) -> List[npt.NDArray[np.float64]]: ...
    @property
    def reprojection_px(self) -> float: ...
    def write(self, dir: _Path) -> None: ...

# Models.
def create_model(type: str, horizontal: int, vertical: int, name: str = "") -> Model: ...
def create_phase_shift_model(periods: Sequence[float], steps: int = 4, gamma: float = 2.2, name: str = "") -> Model: ...
def read_model(path: _Path) -> Model: ...
def write_model(path: _Path, model: Model) -> None: ...
def pattern_images(model: Model, setup: Setup) -> List[List[_U8]]: ...
# Setups.
def read_setup(path: _Path) -> Setup: ...
def write_setup(path: _Path, setup: Setup, report: bool = False) -> None: ...
def measurable_tilts(setup: Setup, edge_samples: int = 64, near_edge_deg: float = 3) -> Dict[str, Any]: ...
def two_screen_setup(**options: Any) -> Setup: ...
def camera_above_screen_setup(**options: Any) -> Setup: ...
# Simulation.
def sample_names() -> List[str]: ...
def simulate(dir: _Path, setup: Setup, model: Model, sample: str = "coin", options: Optional[SimulateOptions] = None, **kwargs: Any) -> int: ...
def simulate_images(setup: Setup, model: Model, sample: str = "coin", options: Optional[SimulateOptions] = None, **kwargs: Any) -> SimulatedCapture: ...
# Recovery and evaluation.
def recover(capture: _Path, options: Optional[RecoverOptions] = None, **kwargs: Any) -> Recovery: ...
def recover_images(setup: Setup, model: Model, patterns: Sequence[_U16], black: Optional[_U16] = None, white: Optional[_U16] = None, mask: Optional[_U8] = None, options: Optional[RecoverOptions] = None, **kwargs: Any) -> Recovery: ...
def evaluate(normals: _F32, truth: _F32, sees_screen: Optional[_U8] = None, wrong_deg: float = 5.0) -> Dict[str, float]: ...
def compare_with_sofast(capture: _Path, expected: _Path, options: Optional[RecoverOptions] = None, **kwargs: Any) -> Dict[str, Any]: ...
# Integration and meshes.
def integrate(normals: _F32, setup: Setup, options: Optional[IntegrateOptions] = None, relight: Union[None, RelightOptions, Dict[str, Any]] = None, **kwargs: Any) -> Surface: ...
def mesh_from_height(height: _F32, mm_per_pixel: float, normals_in_sample: Optional[_F32] = None) -> Mesh: ...
# Calibration, import, capture.
def calibrate_camera(photos: Sequence[_Photo], options: Optional[CameraCalibrationOptions] = None, **kwargs: Any) -> CameraCalibration: ...
def read_opencv_calibration(path: _Path) -> Camera: ...
def import_sofast(measurement: _Path, camera: _Path, display: _Path, orientation: _Path, calibration: _Path, facet: Optional[_Path] = None, options: Optional[SofastImportOptions] = None, **kwargs: Any) -> SofastImport: ...
def capture(out: _Path, model: Model, setup: Setup, rig: Optional[RigOptions] = None, options: Optional[CaptureOptions] = None, verbose: bool = False, **kwargs: Any) -> Dict[str, float]: ...
# Images and threads.
def read_image(path: _Path) -> _U16: ...
def set_threads(threads: int) -> None: ...
