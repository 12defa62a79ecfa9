// Setups built from a few tape-measure numbers.
#pragma once

#include "mesoscan/geometry/setup.h"

namespace mesoscan {

// The thesis's simplified setup (fig. 5.1b-c): two side-by-side screens facing
// the sample, the camera in the gap between them, the sample parallel to the
// screens at `distance_mm`. "left" is the left screen for a person standing at
// the sample and facing the screens (the camera's +x side).
struct TwoScreenOptions {
  int camera_width = 640;        // pixels
  int camera_height = 480;       // pixels
  double field_of_view_mm = 48;  // width of the sample area the camera sees
  double distance_mm = 250;      // camera centre to sample plane
  double gap_mm = 80;            // between the screens' inner edges
  int screen_width_px = 1920;
  int screen_height_px = 1080;
  double pixel_pitch_mm = 0.2745;  // a 24" 1920x1080 panel
  double screen_offset_mm = 0;     // screen plane z (negative: behind the lens)
  void Check() const;
};

Setup MakeTwoScreenSetup(const TwoScreenOptions& options);

// A laptop or desktop webcam on top of one screen (thesis fig. 5.1a): the
// screen stands upright facing the sample; the sample is parallel to it, in
// front of it and below the camera; the camera is tilted down to look at the
// sample's centre.
struct CameraAboveScreenOptions {
  int camera_width = 1280;  // pixels
  int camera_height = 720;
  double field_of_view_mm = 60;  // width of the sample area the camera sees
  double distance_mm = 250;      // from the screen plane to the sample plane
  double sample_below_mm = 120;  // sample centre below the camera centre
  double screen_gap_mm = 10;     // camera centre above the screen's top edge
  int screen_width_px = 1920;
  int screen_height_px = 1080;
  double pixel_pitch_mm = 0.1796;  // a 15.6" 1920x1080 laptop panel
  double screen_offset_mm = 0;     // screen plane behind (-) the lens
  void Check() const;
};

Setup MakeCameraAboveScreenSetup(const CameraAboveScreenOptions& options);

}  // namespace mesoscan
