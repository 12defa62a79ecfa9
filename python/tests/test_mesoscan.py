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


def test_setup_round_trip(tmp_path):
    setup = mesoscan.two_screen_setup(camera_width=320, camera_height=240,
                                      distance_mm=300)
    mesoscan.write_setup(tmp_path / "setup.json", setup)
    back = mesoscan.read_setup(tmp_path / "setup.json")
    assert (back.camera_width, back.camera_height, back.num_screens) == (320, 240, 2)
    mesoscan.write_setup(tmp_path / "again.json", back)
    assert (tmp_path / "again.json").read_text() == (
        tmp_path / "setup.json").read_text()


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
    with pytest.raises(ValueError, match="black: must be 2-D"):
        mesoscan.recover_images(setup, model, photos, black[None], white)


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


def test_recoveries_in_two_threads_overlap(larger_capture):
    """With the GIL released, two recoveries in two Python threads take less
    than twice one (each alone uses one thread here)."""
    d = larger_capture
    mesoscan.set_threads(1)
    try:
        start = time.perf_counter()
        for _ in range(2):
            mesoscan.recover(d)
        serial = time.perf_counter() - start
        threads = [threading.Thread(target=mesoscan.recover, args=(d,))
                   for _ in range(2)]
        start = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        parallel = time.perf_counter() - start
    finally:
        mesoscan.set_threads(0)
    if os.cpu_count() and os.cpu_count() >= 2:
        assert parallel < 0.8 * serial, (parallel, serial)


@pytest.mark.parametrize("script", ["coin_normals.py", "recover_arrays.py"])
def test_examples_run(script, tmp_path):
    examples = pathlib.Path(os.environ.get(
        "MESOSCAN_EXAMPLES", pathlib.Path(__file__).parents[2] / "examples"))
    subprocess.run([sys.executable, str(examples / script), str(tmp_path)],
                   check=True, timeout=300)
    assert any(tmp_path.iterdir())
