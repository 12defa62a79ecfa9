"""mesoscan: surface normals of shiny samples from a screen and a camera.

The library's models, setups, simulation and recovery, with numpy arrays:

    import mesoscan
    setup = mesoscan.two_screen_setup(camera_width=160, camera_height=120)
    model = mesoscan.create_phase_shift_model([4096, 256, 32], steps=4)
    mesoscan.simulate("capture", setup, model, sample="coin")
    r = mesoscan.recover("capture")
    r.normals  # H x W x 3 float32 view, NaN where none

Bad input raises mesoscan.InputError (a ValueError) with the CLI's message.
"""
from ._mesoscan import (  # noqa: F401
    InputError,
    Model,
    Recovery,
    Setup,
    create_model,
    create_phase_shift_model,
    pattern_images,
    read_image,
    read_model,
    read_setup,
    recover,
    recover_images,
    set_threads,
    simulate,
    two_screen_setup,
    write_model,
    write_setup,
)
