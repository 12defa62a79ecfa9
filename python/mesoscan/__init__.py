"""mesoscan: surface normals of shiny samples from a screen and a camera.

The library's models, setups, simulation, recovery, evaluation, integration,
camera calibration, SOFAST import and capture, with numpy arrays:

    import mesoscan
    setup = mesoscan.two_screen_setup(camera_width=160, camera_height=120)
    model = mesoscan.create_phase_shift_model([4096, 256, 32], steps=4)
    mesoscan.simulate("capture", setup, model, sample="coin")
    r = mesoscan.recover("capture", min_coarse_contrast=0.6)
    r.normals  # H x W x 3 float32 view, NaN where none

Options are keyword arguments named as the library's Options fields, with
its defaults (mesoscan.RecoverOptions() shows them). A field of a nested
group may be given by its own name when no other group has one of that name
(min_coarse_contrast is phase.min_coarse_contrast), or the group as a dict
(phase={"min_coarse_contrast": 0.6}). A whole Options object may be passed
as options=. Bad input raises mesoscan.InputError (a ValueError) with the
CLI's one-line message.
"""
from ._mesoscan import (  # noqa: F401
    AutoExposureOptions,
    BilateralOptions,
    Camera,
    CameraAboveScreenOptions,
    CameraCalibration,
    CameraCalibrationOptions,
    CaptureOptions,
    CodifyOptions,
    DiffuseFallbackOptions,
    DisplayResponse,
    InputError,
    IntegrateOptions,
    LobeCorrectionOptions,
    MergedViews,
    Mesh,
    Model,
    NeighbourOptions,
    PhaseDecodeOptions,
    PhaseShiftCode,
    RecoverOptions,
    Recovery,
    RelightOptions,
    RenderOptions,
    RigOptions,
    SamplePlane,
    Screen,
    Setup,
    SimulatedCapture,
    SimulateOptions,
    SofastImport,
    SofastImportOptions,
    SpillOptions,
    Surface,
    TargetOptions,
    ThresholdOptions,
    TwoScreenOptions,
    create_model,
    create_phase_shift_model,
    evaluate,
    measurable_tilts,
    mesh_from_height,
    pattern_images,
    read_image,
    read_model,
    read_opencv_calibration,
    read_setup,
    sample_names,
    set_threads,
    write_model,
    write_setup,
)
from . import _mesoscan


def _is_options(value):
    return type(value).__name__.endswith("Options")


def _fields(options):
    return [k for k in dir(type(options))
            if not k.startswith("_") and k != "check"]


def _set(options, key, value, where):
    current = getattr(options, key)
    if _is_options(current):
        if isinstance(value, dict):
            _apply(current, value, f"{where}.{key}")
            return
        if type(value) is not type(current):
            raise InputError(
                f"{where}: '{key}' is a group of options: pass a dict or a "
                f"{type(current).__name__}")
    try:
        setattr(options, key, value)
    except TypeError:
        raise InputError(
            f"{where}: '{key}' takes {type(current).__name__}, not "
            f"{type(value).__name__} ({value!r})") from None


def _accepts(options, key):
    """Whether _apply would set `key` on `options` (itself or one group)."""
    return key in _fields(options) or any(
        _is_options(getattr(options, g)) and key in _fields(getattr(options, g))
        for g in _fields(options))


def _apply(options, kwargs, where):
    """Sets each keyword on `options` (see the module's docstring)."""
    for key, value in kwargs.items():
        if key in _fields(options):
            _set(options, key, value, where)
            continue
        groups = [g for g in _fields(options)
                  if _is_options(getattr(options, g))
                  and key in _fields(getattr(options, g))]
        if len(groups) == 1:
            _set(getattr(options, groups[0]), key, value,
                 f"{where}.{groups[0]}")
        elif groups:
            raise InputError(
                f"{where}: '{key}' is in " + " and ".join(groups) +
                "; give it as " + " or ".join(
                    f"{g}={{'{key}': ...}}" for g in groups))
        else:
            raise InputError(
                f"{where}: unknown option '{key}'; options are " +
                ", ".join(_fields(options)))
    return options


def _options(cls, options, kwargs, where):
    """A checked cls from `options` (or the defaults) and keywords."""
    if options is None:
        options = cls()
    elif not isinstance(options, cls):
        raise InputError(f"{where}: options must be a {cls.__name__}")
    else:  # a copy: the caller's object stays as it was
        copy = cls()
        for key in _fields(options):
            setattr(copy, key, getattr(options, key))
        options = copy
    _apply(options, kwargs, where)
    options.check()
    return options


def two_screen_setup(**options):
    """The thesis's two screens either side of a camera looking down
    (fig. 5.1b-c), from TwoScreenOptions keywords (camera_width, ...)."""
    return _mesoscan._two_screen_setup(
        _options(TwoScreenOptions, None, options, "two_screen_setup"))


def camera_above_screen_setup(**options):
    """A webcam on top of one screen, the sample in front (fig. 5.1a), from
    CameraAboveScreenOptions keywords."""
    return _mesoscan._camera_above_screen_setup(
        _options(CameraAboveScreenOptions, None, options,
                 "camera_above_screen_setup"))


def simulate(dir, setup, model, sample="coin", options=None, **kwargs):
    """Renders a capture folder of a built-in sample (sample_names()) with
    ground truth under truth/; SimulateOptions and RenderOptions keywords.
    Returns the number of images."""
    return _mesoscan._simulate(
        dir, setup, model, sample,
        _options(SimulateOptions, options, kwargs, "simulate"))


def simulate_images(setup, model, sample="coin", options=None, **kwargs):
    """The same capture in memory: a SimulatedCapture of uint16 arrays with
    the true normals."""
    return _mesoscan._simulate_images(
        setup, model, sample,
        _options(SimulateOptions, options, kwargs, "simulate"))


def recover(capture, options=None, **kwargs):
    """Recovers a capture folder (what `mesoscan recover` does);
    RecoverOptions keywords."""
    return _mesoscan._recover(
        capture, _options(RecoverOptions, options, kwargs, "recover"))


def recover_images(setup, model, patterns, black=None, white=None,
                   mask=None, options=None, **kwargs):
    """Recovers photos held in numpy arrays: uint16 H x W, one per pattern in
    the model's order, with the black and white frames if there are any;
    mask (uint8 H x W, nonzero: may get a normal) plays a capture's
    mask.png."""
    return _mesoscan._recover_images(
        setup, model, list(patterns), black, white, mask,
        _options(RecoverOptions, options, kwargs, "recover"))


def merge_captures(captures, options=None, **kwargs):
    """Recovers two or more captures of one sample (camera fixed to the
    sample, the screens elsewhere in each) and merges them, per pixel the
    best-lit decode (`mesoscan merge`); RecoverOptions keywords."""
    return _mesoscan._merge_captures(
        [str(c) for c in captures],
        _options(RecoverOptions, options, kwargs, "recover"))


def compare_with_sofast(capture, expected, options=None, **kwargs):
    """Recovers an imported SOFAST capture and compares coverage, screen
    points and normals with OpenCSP's results file (`mesoscan evaluate
    --sofast-expected`). Returns a dict."""
    return _mesoscan._compare_with_sofast(
        capture, expected, _options(RecoverOptions, options, kwargs,
                                    "recover"))


def integrate(normals, setup, options=None, relight=None, **kwargs):
    """A height map (mm) of a camera-frame normal map (H x W x 3 float32),
    with its sample-frame normals and a relit picture; IntegrateOptions
    keywords (method: fc, dct, poisson, robust), relight a dict or a
    RelightOptions."""
    if isinstance(relight, dict):
        relight = _options(RelightOptions, None, relight, "relight")
    return _mesoscan._integrate(
        normals, setup, _options(IntegrateOptions, options, kwargs,
                                 "integrate"),
        _options(RelightOptions, relight, {}, "relight"))


def calibrate_camera(photos, options=None, **kwargs):
    """Camera intrinsics from photos of a planar target: file paths or uint8
    H x W arrays (mixed is fine); CameraCalibrationOptions keywords, the
    target as target={...} or by field (columns=, rows=, spacing_mm=)."""
    return _mesoscan._calibrate_camera(
        list(photos), _options(CameraCalibrationOptions, options, kwargs,
                               "calibration"))


def import_sofast(measurement, camera, display, orientation, calibration,
                  facet=None, options=None, **kwargs):
    """An OpenCSP SOFAST fringe measurement and its calibrations (HDF5; the
    facet definition JSON optional) as a capture; SofastImportOptions
    keywords. Call .write(dir) for the folder `mesoscan recover` reads."""
    files = _mesoscan._SofastFiles()
    files.measurement, files.camera, files.display = \
        measurement, camera, display
    files.orientation, files.calibration = orientation, calibration
    if facet is not None:
        files.facet = facet
    return _mesoscan._import_sofast(
        files, _options(SofastImportOptions, options, kwargs,
                        "import_sofast"))


def capture(out, model, setup, rig=None, options=None, verbose=False,
            **kwargs):
    """Shows every pattern and photographs it into the capture folder `out`
    (an unfinished one resumes), as `mesoscan capture`. The camera and
    display are RigOptions (camera="sim" renders the built-in sample, a dry
    run without hardware); the rest CaptureOptions keywords. Ctrl-C stops
    before the next photo, keeping what was taken. Returns a dict report."""
    rig_kwargs = {k: kwargs.pop(k) for k in list(kwargs)
                  if _accepts(RigOptions(), k)}
    return _mesoscan._capture(
        out, model, setup, _options(RigOptions, rig, rig_kwargs, "capture"),
        _options(CaptureOptions, options, kwargs, "capture"), verbose)
