"""Tests of the Python module: round trips of every type, recovery from
arrays against recovery from the folder (bit for bit), numpy inputs of the
wrong dtype or shape, the GIL released during recovery, and the examples."""
import os
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import mesoscan

W, H = 64, 48


@pytest.fixture(scope="module")
def capture(tmp_path_factory):
    """A small simulated phase-shift capture of mirror bumps."""
    d = tmp_path_factory.mktemp("capture")
    setup = mesoscan.two_screen_setup(camera_width=W, camera_height=H)
    model = mesoscan.create_phase_shift_model([4096, 256, 32], steps=4)
    n = mesoscan.simulate(d, setup, model, sample="bumps", perfect_mirror=True)
    assert n == model.num_patterns
    return d, setup, model


def load_photos(d, model):
    photos = [mesoscan.read_image(d / f"pattern_{j:04d}.png")
              for j in range(model.num_patterns)]
    return photos, mesoscan.read_image(d / "black.png"), mesoscan.read_image(d / "white.png")


def test_model_round_trip(tmp_path):
    for model in (mesoscan.create_model("CODEDILLUMINATION_GRAY", 8, 4),
                  mesoscan.create_model("HADAMARD", 7, 1),
                  mesoscan.create_phase_shift_model([4096, 256, 32], steps=5)):
        path = tmp_path / f"{model.type}.xml"
        mesoscan.write_model(path, model)
        back = mesoscan.read_model(path)
        assert (back.type, back.num_patterns, back.num_lights, back.periods,
                back.steps) == (model.type, model.num_patterns,
                                model.num_lights, model.periods, model.steps)


def test_custom_model_round_trip(tmp_path):
    """A model built field by field (own multiplex matrix, PHASESHIFT code
    with per-axis periods and value range) survives its XML files."""
    rng = np.random.default_rng(7)
    hadamard = mesoscan.Model()
    hadamard.type, hadamard.name = "HADAMARD", "own"
    hadamard.horizontal_lights, hadamard.vertical_lights = 3, 1
    hadamard.multiplex = (rng.random((3, 3)) > 0.5).astype(np.float32) + \
        np.eye(3, dtype=np.float32)
    hadamard.multiplex = np.clip(hadamard.multiplex, 0, 1)
    hadamard.check()
    mesoscan.write_model(tmp_path / "own.xml", hadamard)
    back = mesoscan.read_model(tmp_path / "own.xml")
    assert np.array_equal(back.multiplex, hadamard.multiplex)

    phase = mesoscan.create_phase_shift_model([1000.5, 64], steps=3)
    code = phase.phase
    code.periods_y, code.origin, code.direction = [512.0], [0.25, 0.5], [1, -1]
    code.value_min, code.value_max, code.gamma = 50, 250, 1
    phase.phase = code
    phase.check()
    mesoscan.write_model(tmp_path / "phase.xml", phase)
    got = mesoscan.read_model(tmp_path / "phase.xml").phase
    assert (got.periods, got.periods_y, got.origin, got.direction, got.steps,
            got.value_min, got.value_max, got.gamma) == (
        [1000.5, 64], [512.0], [0.25, 0.5], [1, -1], 3, 50, 250, 1)


def test_setup_round_trip(tmp_path):
    setup = mesoscan.two_screen_setup(camera_width=320, camera_height=240,
                                      distance_mm=300)
    camera = setup.camera
    camera.distortion = [0.1, -0.02, 0.001, 0.002, 0.0]
    setup.camera = camera
    response = mesoscan.DisplayResponse()
    response.values, response.light = [0, 128, 255], [0.01, 0.2, 1.0]
    setup.response = response
    mesoscan.write_setup(tmp_path / "setup.json", setup)
    back = mesoscan.read_setup(tmp_path / "setup.json")
    assert (back.camera_width, back.camera_height, back.num_screens) == (320, 240, 2)
    assert np.allclose(back.camera.K, setup.camera.K)
    assert back.camera.distortion == setup.camera.distortion
    for a, b in zip(back.screens, setup.screens):
        assert (a.name, a.width_px, a.height_px) == (b.name, b.width_px, b.height_px)
        assert np.allclose(a.camera_from_screen, b.camera_from_screen)
        assert np.allclose(a.pixel_pitch_mm, b.pixel_pitch_mm)
    assert np.allclose(back.sample.point, setup.sample.point)
    assert back.response.values == [0, 128, 255]
    mesoscan.write_setup(tmp_path / "again.json", back)
    assert (tmp_path / "again.json").read_text() == (
        tmp_path / "setup.json").read_text()


def test_setups_from_tape_measure_numbers():
    above = mesoscan.camera_above_screen_setup(camera_width=320,
                                               camera_height=180,
                                               distance_mm=300)
    assert (above.camera_width, above.num_screens) == (320, 1)
    # The sample plane lies distance_mm in front of the screen plane.
    screen = above.screens[0]
    origin = screen.camera_from_screen[:3, 3]
    facing = -screen.camera_from_screen[:3, 2]  # light leaves toward -z
    assert np.dot(above.sample.point - origin, facing) == pytest.approx(300)
    two = mesoscan.two_screen_setup(gap_mm=120)
    left, right = (s.camera_from_screen[0, 3] for s in two.screens)
    assert two.num_screens == 2 and left != right
    with pytest.raises(mesoscan.InputError, match="distance"):
        mesoscan.camera_above_screen_setup(distance_mm=-1)
    # The thesis's parallel sample reflects no screen at its centre; on a
    # 25 degree wedge its flat base does.
    parallel = mesoscan.measurable_tilts(mesoscan.two_screen_setup())
    assert parallel["points"][0]["base_plane_margin_deg"] < 0
    assert parallel["warnings"]
    assert parallel["points"][0]["screens"][0]["outline_deg"].shape == (256, 2)
    wedge = mesoscan.two_screen_setup(sample_tilt_deg=25)
    assert mesoscan.measurable_tilts(wedge)["points"][0]["base_plane_margin_deg"] > 3
    screen = mesoscan.Screen()
    with pytest.raises(ValueError, match="0 0 0 1"):
        screen.camera_from_screen = np.ones((4, 4))


def test_keyword_options_follow_the_library():
    o = mesoscan.RecoverOptions()
    assert (o.method, o.mask, o.phase.min_coarse_contrast) == ("auto", "lit", 0.85)
    given = mesoscan.RecoverOptions()
    given.phase.min_coarse_contrast = 0.5
    assert given.phase.min_coarse_contrast == 0.5  # groups are references
    opts = mesoscan._options(mesoscan.RecoverOptions, given,
                             {"min_modulation": 0.3, "codify": {"rule": "thesis"},
                              "method": "phase"}, "recover")
    assert (opts.phase.min_coarse_contrast, opts.phase.min_modulation,
            opts.codify.rule, opts.method) == (0.5, 0.3, "thesis", "phase")
    assert given.phase.min_modulation == 0.2  # the caller's object untouched
    for kwargs, message in [({"lcd_falloff": 1}, "is in diffuse and lobe"),
                            ({"threshold": 0.2}, "is a group of options"),
                            ({"min_white": "x"}, "takes float, not str"),
                            ({"nope": 1}, "unknown option 'nope'"),
                            ({"min_coarse_contrast": 2}, "min coarse contrast"),
                            ({"method": "guess"}, "method"),
                            ({"codify": {"rule": "odd"}}, "half or thesis")]:
        with pytest.raises(mesoscan.InputError, match=message):
            mesoscan._options(mesoscan.RecoverOptions, None, kwargs, "recover")


def test_pattern_images_match_the_model(capture):
    _, setup, model = capture
    images = mesoscan.pattern_images(model, setup)
    assert len(images) == model.num_patterns
    assert all(len(per_screen) == setup.num_screens for per_screen in images)
    first = images[0][0]
    assert first.dtype == np.uint8 and first.shape == (1080, 1920)
    assert first.min() < 64 and first.max() > 192  # a sinusoid, not flat


def test_recover_from_folder_gives_views_and_accurate_normals(capture):
    d, setup, model = capture
    r = mesoscan.recover(d)
    assert r.method == "phase"
    n = r.normals
    assert n.shape == (H, W, 3) and n.dtype == np.float32
    assert not n.flags.writeable and n.base is not None  # a view, no copy
    assert r.screen_points.shape == (H, W, 3)
    assert r.slopes.shape == (H, W, 2)
    have = np.isfinite(n).all(axis=2)
    assert have.sum() > 300  # the two-screen setup leaves the base black
    truth = np.load(d / "truth" / "normals.npy")
    cos = np.clip((n[have].astype(np.float64) * truth[have]).sum(axis=1), -1, 1)
    # With the simulator's default footprint and noise this capture gives
    # 0.15 deg (measured); 0.3 fails a recovery that lost its accuracy.
    assert np.degrees(np.arccos(cos)).mean() < 0.3
    # Each normal's error estimate: where there is a normal and only there.
    p, e = r.within_1deg, r.error_deg
    assert p.shape == (H, W) and e.shape == (H, W)
    assert ((p >= 0) & (p <= 1)).all() and (p[~have] == 0).all()
    assert np.isfinite(e[have]).all() and np.isnan(e[~have]).all()


def test_recover_images_matches_the_folder_bit_for_bit(capture):
    d, setup, model = capture
    photos, black, white = load_photos(d, model)
    a = mesoscan.recover(d)
    b = mesoscan.recover_images(setup, model, photos, black, white)
    assert np.array_equal(a.normals, b.normals, equal_nan=True)
    assert np.array_equal(a.confidence, b.confidence, equal_nan=True)


def test_bad_arrays_are_refused_with_a_message(capture):
    d, setup, model = capture
    photos, black, white = load_photos(d, model)
    wrong = list(photos)
    wrong[3] = photos[3].astype(np.float32)
    with pytest.raises(mesoscan.InputError, match=r"patterns\[3\]: must be uint16"):
        mesoscan.recover_images(setup, model, wrong, black, white)
    wrong[3] = photos[3][:, :10]
    with pytest.raises(ValueError, match=r"patterns\[3\]: is 10x48"):
        mesoscan.recover_images(setup, model, wrong, black, white)
    with pytest.raises(ValueError, match=r"needs %d" % model.num_patterns):
        mesoscan.recover_images(setup, model, photos[:-1], black, white)
    with pytest.raises(ValueError, match=r"black: must be H x W, got shape \(1, 48, 64\)"):
        mesoscan.recover_images(setup, model, photos, black[None], white)
    with pytest.raises(ValueError, match="white: is not a numpy array"):
        mesoscan.recover_images(setup, model, photos, black, white.tolist())
    with pytest.raises(ValueError, match="mask: must be uint8"):
        mesoscan.recover_images(setup, model, photos, black, white, mask=black)


def test_bad_files_raise_the_clis_message(tmp_path):
    (tmp_path / "setup.json").write_text("{")
    with pytest.raises(mesoscan.InputError, match="setup.json"):
        mesoscan.read_setup(tmp_path / "setup.json")
    with pytest.raises(mesoscan.InputError, match="manifest.json"):
        mesoscan.recover(tmp_path)
    with pytest.raises(ValueError, match="unknown"):
        mesoscan.create_model("NOPE", 4, 4)
    with pytest.raises(ValueError, match="method"):
        mesoscan.recover(tmp_path, method="guess")


@pytest.fixture(scope="module")
def larger_capture(tmp_path_factory):
    """A capture whose recovery takes long enough (~0.1 s) to time."""
    d = tmp_path_factory.mktemp("larger")
    setup = mesoscan.two_screen_setup(camera_width=256, camera_height=192)
    model = mesoscan.create_phase_shift_model([4096, 256, 32], steps=4)
    mesoscan.simulate(d, setup, model, sample="coin", perfect_mirror=True)
    return d


def test_recovery_releases_the_gil(larger_capture):
    """While a recovery runs in another Python thread, this thread keeps
    running Python: the binding releases the GIL for the C++ call. Counted,
    not timed against a speed-up, so that a loaded machine does not fail
    it: with the GIL held the loop below would stall for the whole call."""
    d = larger_capture
    mesoscan.set_threads(1)
    try:
        start = time.perf_counter()
        count = 0
        while time.perf_counter() - start < 0.05:
            count += 1
        idle_rate = count / (time.perf_counter() - start)
        t = threading.Thread(target=mesoscan.recover, args=(d,))
        t.start()
        start = time.perf_counter()
        count = 0
        while t.is_alive():
            count += 1
        busy = time.perf_counter() - start
        t.join()
    finally:
        mesoscan.set_threads(0)
    assert busy > 0.01
    # Released, this loop gets 0.16-0.55 of its idle rate (0.55 measured on
    # 2 idle cores, 0.16 with the GUI test running beside it); held, it runs
    # only in the call's Python parts (a C call, sorted() of 4 million
    # floats, holding the GIL for 84 ms left it 0.05).
    assert count > 0.1 * idle_rate * busy, (count, idle_rate, busy)


@pytest.mark.parametrize("script", ["coin_normals.py", "recover_arrays.py"])
def test_examples_run(script, tmp_path):
    examples = pathlib.Path(os.environ.get(
        "MESOSCAN_EXAMPLES", pathlib.Path(__file__).parents[2] / "examples"))
    subprocess.run([sys.executable, str(examples / script), str(tmp_path)],
                   check=True, timeout=300)
    assert any(tmp_path.iterdir())


def test_simulate_images_match_the_folder_bit_for_bit(capture, tmp_path):
    d, setup, model = capture
    c = mesoscan.simulate_images(setup, model, "bumps", perfect_mirror=True)
    photos, black, white = load_photos(d, model)
    assert len(c.images) == model.num_patterns and not c.single
    assert all(np.array_equal(a, b) for a, b in zip(c.images, photos))
    assert np.array_equal(c.black, black) and np.array_equal(c.white, white)
    truth = np.load(d / "truth" / "normals.npy")
    assert np.array_equal(c.truth_normals, truth, equal_nan=True)
    assert c.truth_normals.base is not None  # a view of the capture
    # 8-bit captures come in ReadIntensity's scale (values times 257).
    eight = mesoscan.simulate_images(setup, model, "bumps", bit_depth=8)
    assert (eight.white % 257 == 0).all()
    with pytest.raises(ValueError, match="unknown sample|sample"):
        mesoscan.simulate_images(setup, model, "teapot")


def test_evaluate_matches_numpy(capture):
    d, setup, model = capture
    r = mesoscan.recover(d)
    truth = np.load(d / "truth" / "normals.npy")
    sees = (mesoscan.read_image(d / "truth" / "sees_screen.png") // 257).astype(np.uint8)
    m = mesoscan.evaluate(r.normals, truth, sees)
    n = r.normals
    have = np.isfinite(n).all(axis=2) & np.isfinite(truth).all(axis=2)
    cos = np.clip((n[have].astype(np.float64) * truth[have]).sum(axis=1), -1, 1)
    deg = np.degrees(np.arccos(cos))
    assert m["recovered"] == int(np.isfinite(n).all(axis=2).sum())
    assert m["scored"] == int(have.sum())
    assert m["mean_deg"] == pytest.approx(deg.mean(), abs=1e-4)
    assert m["max_deg"] == pytest.approx(deg.max(), abs=1e-3)
    assert m["sees_screen"] == int((sees > 0).sum())
    with pytest.raises(ValueError, match="truth: must be H x W x 3"):
        mesoscan.evaluate(n, truth[..., :2])
    with pytest.raises(ValueError, match="normals: must be float32"):
        mesoscan.evaluate(n.astype(np.float64), truth)


def test_recovery_write_round_trip(capture, tmp_path):
    d, _, _ = capture
    r = mesoscan.recover(d)
    r.write(tmp_path / "out")
    assert np.array_equal(np.load(tmp_path / "out" / "normals.npy"), r.normals,
                          equal_nan=True)
    assert np.array_equal(np.load(tmp_path / "out" / "screen_points.npy"),
                          r.screen_points, equal_nan=True)
    assert np.array_equal(np.load(tmp_path / "out" / "slopes.npy"), r.slopes,
                          equal_nan=True)


def test_integration_of_a_tilted_plane_and_its_mesh(tmp_path):
    """A constant sample-frame normal (-a, 0, 1) is the plane z = a x: its
    height must climb a mm per mm along x; the mesh has a vertex per pixel
    and two triangles per 2 x 2 block."""
    setup = mesoscan.two_screen_setup(camera_width=40, camera_height=30)
    a = 0.2
    n_sample = np.array([-a, 0, 1.0]) / np.hypot(a, 1)
    n_camera = setup.sample_from_camera.T @ n_sample
    full = np.tile(n_camera.astype(np.float32), (30, 40, 1))
    normals = full.copy()
    normals[:5, :5] = np.nan  # a hole: the whole-image DCT solve fills it
    for method, given in (("dct", full), ("robust", normals), ("poisson", normals)):
        s = mesoscan.integrate(given, setup, method=method)
        assert s.height.shape == (30, 40) and s.height.base is not None
        step = np.nanmean(np.diff(s.height[10:, :], axis=1))
        assert step == pytest.approx(a * s.mm_per_pixel, rel=1e-3), method
    assert np.allclose(s.normals_in_sample[10, 10], n_sample, atol=1e-6)
    assert np.isnan(s.height[0, 0])
    mesh = mesoscan.mesh_from_height(s.height, s.mm_per_pixel, s.normals_in_sample)
    finite = np.isfinite(s.height)
    blocks = finite[:-1, :-1] & finite[1:, :-1] & finite[:-1, 1:] & finite[1:, 1:]
    assert mesh.vertices.shape == (finite.sum(), 3)
    assert mesh.triangles.shape == (2 * blocks.sum(), 3)
    assert mesh.normals.shape == mesh.vertices.shape
    mesh.write_obj(tmp_path / "m.obj")
    lines = (tmp_path / "m.obj").read_text().splitlines()
    assert sum(l.startswith("v ") for l in lines) == finite.sum()
    assert sum(l.startswith("f ") for l in lines) == 2 * blocks.sum()
    s.write(tmp_path / "surface")
    assert np.array_equal(np.load(tmp_path / "surface" / "height.npy"),
                          s.height, equal_nan=True)
    with pytest.raises(ValueError, match="normals: is 40x29 but the camera is 40x30|40x30"):
        mesoscan.integrate(normals[1:], setup)
    with pytest.raises(ValueError, match="fc, dct, poisson or robust|method"):
        mesoscan.integrate(normals, setup, method="magic")
    with pytest.raises(ValueError, match="mm_per_pixel"):
        mesoscan.mesh_from_height(s.height, 0)


SHARED = pathlib.Path(os.environ.get(
    "MESOSCAN_SHARED_DATA", pathlib.Path(__file__).parents[3] / "shared" / "data"))


def test_camera_calibration_from_files_and_arrays():
    """The real circle-grid photos (4 x 11 asymmetric, 20 mm): files and the
    same photos as arrays give the same camera."""
    d = SHARED / "circle-grid-640x512"
    if not d.exists():
        pytest.skip(f"no shared data at {d}")
    photos = [d / f"left{i:02d}.jpg" for i in range(1, 26)]
    c = mesoscan.calibrate_camera(photos)
    assert sum(i["found"] for i in c.images) >= 20
    assert c.rms_px < 1.0  # a working calibration reprojects within a pixel
    assert (c.camera.width, c.camera.height) == (640, 512)
    arrays = [(mesoscan.read_image(p) // 257).astype(np.uint8) for p in photos]
    a = mesoscan.calibrate_camera(arrays)
    assert np.allclose(a.camera.K, c.camera.K, rtol=1e-9)
    assert a.images[3]["photo"] == "photos[3]"
    with pytest.raises(ValueError, match="found in 0 of 2 photos"):
        mesoscan.calibrate_camera(photos[:2], columns=5)
    with pytest.raises(ValueError, match=r"photos\[1\]"):
        mesoscan.calibrate_camera([arrays[0], arrays[1][:100]])


def test_read_opencv_calibration(tmp_path):
    path = tmp_path / "camera.yml"
    path.write_text("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                    "   dt: d\n   data: [ 500., 0., 320., 0., 510., 240., 0., 0., 1. ]\n"
                    "distortion_coefficients: !!opencv-matrix\n   rows: 1\n"
                    "   cols: 5\n   dt: d\n   data: [ 0.1, -0.2, 0., 0., 0. ]\n")
    c = mesoscan.read_opencv_calibration(path)
    assert (c.width, c.height, c.K[1, 1], c.distortion[1]) == (640, 480, 510, -0.2)
    (tmp_path / "bad.yml").write_text("%YAML:1.0\n---\nimage_width: 640\n")
    with pytest.raises(mesoscan.InputError, match="bad.yml"):
        mesoscan.read_opencv_calibration(tmp_path / "bad.yml")


def sofast_files():
    d = SHARED / "opencsp-sofast-facet"
    if not d.exists():
        pytest.skip(f"no shared data at {d}")
    return d, [d / "measurement_facet.h5", d / "camera_sofast_downsampled.h5",
               d / "display_distorted_2d.h5", d / "spatial_orientation.h5",
               d / "image_calibration.h5"]


def test_sofast_import_and_comparison_with_opencsp(tmp_path):
    """OpenCSP's real facet measurement: the import, recovery from its arrays
    equal to recovery of the folder it writes, and agreement with OpenCSP's
    own results (the bounds of the C++ real-data test)."""
    d, files = sofast_files()
    i = mesoscan.import_sofast(*files, facet=d / "Facet_NSTTF.json")
    assert i.facet_fitted and len(i.patterns) == 32
    assert i.model.phase.value_min == 50
    assert i.patterns[0].base is not None  # views of the import
    i.write(tmp_path / "cap")
    folder = mesoscan.recover(tmp_path / "cap")
    arrays = mesoscan.recover_images(i.setup, i.model, i.patterns, i.black,
                                     i.white, mask=i.facet_mask)
    assert np.array_equal(folder.normals, arrays.normals, equal_nan=True)
    c = mesoscan.compare_with_sofast(tmp_path / "cap", d / "expected" / "data.h5")
    assert c["reference_pixels"] == 7105
    assert c["covered"] >= 0.995 * c["reference_pixels"]
    assert c["normal_mean_mrad"] <= 0.05
    with pytest.raises(mesoscan.InputError, match="missing.h5: no such file"):
        mesoscan.import_sofast(files[0], files[0].parent / "missing.h5", *files[2:])
    with pytest.raises(mesoscan.InputError, match="measurement_facet.h5"):
        mesoscan.import_sofast(files[0], files[0], *files[2:])


def test_sim_capture_equals_simulate_and_resumes(tmp_path):
    setup = mesoscan.two_screen_setup(camera_width=32, camera_height=24)
    model = mesoscan.create_phase_shift_model([4096, 256, 32], steps=4)
    report = mesoscan.capture(tmp_path / "cap", model, setup, camera="sim",
                              sample="coin", settle_ms=0)
    assert (report["taken"], report["resumed"]) == (model.num_patterns + 2, 0)
    mesoscan.simulate(tmp_path / "sim", setup, model, sample="coin")
    a, b = mesoscan.recover(tmp_path / "cap"), mesoscan.recover(tmp_path / "sim")
    assert np.array_equal(a.normals, b.normals, equal_nan=True)
    again = mesoscan.capture(tmp_path / "cap", model, setup, camera="sim",
                             sample="coin", settle_ms=0)
    assert (again["taken"], again["resumed"]) == (0, model.num_patterns + 2)
    with pytest.raises(mesoscan.InputError, match="camera"):
        mesoscan.capture(tmp_path / "x", model, setup, camera="nikon9000")
    with pytest.raises(mesoscan.InputError, match="average"):
        mesoscan.capture(tmp_path / "x", model, setup, average=0)


def test_ctrl_c_stops_a_capture_keeping_its_frames(tmp_path):
    """SIGINT during a capture raises KeyboardInterrupt after the frame in
    progress; the folder resumes to a complete capture."""
    script = tmp_path / "cap.py"
    script.write_text(
        "import sys, mesoscan\n"
        "setup = mesoscan.two_screen_setup(camera_width=32, camera_height=24)\n"
        "model = mesoscan.create_phase_shift_model([4096, 256, 32])\n"
        "print('start', flush=True)\n"
        "try:\n"
        "    mesoscan.capture(sys.argv[1], model, setup, camera='sim', settle_ms=100)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n")
    env = dict(os.environ)
    p = subprocess.Popen([sys.executable, str(script), str(tmp_path / "cap")],
                         stdout=subprocess.PIPE, text=True, env=env)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    p.send_signal(2)
    out, _ = p.communicate(timeout=60)
    assert "interrupted" in out
    kept = sorted(f.name for f in (tmp_path / "cap").glob("pattern_*.png"))
    assert 0 < len(kept) < 24
    setup = mesoscan.two_screen_setup(camera_width=32, camera_height=24)
    model = mesoscan.create_phase_shift_model([4096, 256, 32])
    report = mesoscan.capture(tmp_path / "cap", model, setup, camera="sim",
                              settle_ms=0)
    assert report["resumed"] >= len(kept) and report["taken"] > 0
    assert mesoscan.recover(tmp_path / "cap").normals.shape == (24, 32, 3)


def test_stubs_list_every_name_and_the_libraries_defaults():
    """__init__.pyi names every public class and function, and each Options
    class's fields with the defaults the library has now."""
    import ast
    import types
    stub = pathlib.Path(mesoscan.__file__).with_name("__init__.pyi").read_text()
    tree = ast.parse(stub)
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    public = [n for n in dir(mesoscan) if not n.startswith("_")
              and not isinstance(getattr(mesoscan, n), types.ModuleType)]
    missing = [n for n in public if n not in classes and n not in functions]
    assert not missing, missing
    for name, node in classes.items():
        if not name.endswith("Options"):
            continue
        stubbed = {a.target.id for a in node.body if isinstance(a, ast.AnnAssign)}
        assert stubbed == set(mesoscan._fields(getattr(mesoscan, name)())), name
    for name, field, default in _stub_defaults(stub):
        value = getattr(getattr(mesoscan, name)(), field)
        if isinstance(value, np.ndarray):
            value = value.tolist()
        shown = "..." if type(value).__name__.endswith("Options") else repr(value)
        assert shown == default, (name, field, default, shown)


def _stub_defaults(stub):
    """(class, field, default text) of every '# default' comment."""
    out, current = [], None
    for line in stub.splitlines():
        if line.startswith("class "):
            current = line[6:].split(":")[0].split("(")[0]
        elif "# default " in line and current:
            field = line.split(":")[0].strip()
            out.append((current, field, line.split("# default ", 1)[1]))
    return out


def test_an_options_object_is_used_as_given():
    o = mesoscan.RecoverOptions()
    o.method = "phase"
    o.phase.min_coarse_contrast = 0.6
    assert o.mask_image is None
    copy = mesoscan._options(mesoscan.RecoverOptions, o, {"filter": True}, "recover")
    assert (copy.method, copy.phase.min_coarse_contrast, copy.filter,
            copy.mask_image) == ("phase", 0.6, True, None)
    assert o.filter is False
    with pytest.raises(mesoscan.InputError, match="must be a RecoverOptions"):
        mesoscan.recover(".", options=mesoscan.IntegrateOptions())


def test_cmake_install_gives_an_importable_package(tmp_path):
    build = os.environ.get("MESOSCAN_BUILD_DIR")
    if not build:
        pytest.skip("MESOSCAN_BUILD_DIR not set (ctest sets it)")
    subprocess.run([os.environ.get("CMAKE_COMMAND", "cmake"), "--install", build,
                    "--prefix", str(tmp_path)], check=True,
                   capture_output=True, timeout=120)
    package = tmp_path / "lib" / "python3" / "dist-packages"
    assert (package / "mesoscan" / "__init__.pyi").exists()
    env = dict(os.environ, PYTHONPATH=str(package))
    out = subprocess.run(
        [sys.executable, "-c", "import mesoscan; print(mesoscan.__file__)"],
        check=True, capture_output=True, text=True, env=env, cwd=tmp_path).stdout
    assert out.startswith(str(package))


def test_merging_two_views_covers_more_than_either(tmp_path):
    """The camera fixed to the sample, the screens turned about it: the merge
    has every normal either view has, each one view's own."""
    a = mesoscan.two_screen_setup(camera_width=48, camera_height=36)
    b = mesoscan.two_screen_setup(camera_width=48, camera_height=36)
    c, s = np.cos(0.3), np.sin(0.3)
    turn = np.eye(4)
    turn[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    p = np.eye(4)
    p[:3, 3] = a.sample.point
    q = np.eye(4)
    q[:3, 3] = -a.sample.point
    screens = b.screens
    for screen in screens:
        screen.camera_from_screen = p @ turn @ q @ screen.camera_from_screen
    b.screens = screens
    model = mesoscan.create_model("CODEDILLUMINATION_GRAY_COMPLEMENTS", 16, 16)
    for name, setup in (("a", a), ("b", b)):
        mesoscan.simulate(tmp_path / name, setup, model, sample="coin")
    m = mesoscan.merge_captures([tmp_path / "a", tmp_path / "b"])
    ra, rb = mesoscan.recover(tmp_path / "a"), mesoscan.recover(tmp_path / "b")
    have = lambda n: np.isfinite(n).all(axis=2)
    merged = m.recovery.normals
    assert (have(merged) == (have(ra.normals) | have(rb.normals))).all()
    assert m.merged_count > max(m.count) and sum(m.won) == m.merged_count
    from_a = m.view == 1
    assert np.array_equal(merged[from_a], ra.normals[from_a])
    assert np.array_equal(merged[m.view == 2], rb.normals[m.view == 2])
    m.write(tmp_path / "merged")
    assert (tmp_path / "merged" / "view.png").exists()
