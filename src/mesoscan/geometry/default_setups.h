// Setups built from a few tape-measure numbers.
#pragma once

#include <limits>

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
  // The sample on a wedge: its base plane turned about the camera's y axis
  // toward the left screen (+x) by this much; 0 is the thesis's parallel
  // sample, whose flat base reflects the gap (CentringSampleTilt centres it
  // on the left screen).
  double sample_tilt_deg = 0;
  // The camera turned about its y axis toward the left screen (+x) by this
  // much, looking at the sample point where its axis meets the screens'
  // parallel plane at distance_mm.
  double camera_pitch_deg = 0;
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
  // A laptop with its screen leaning back and the sample on the desk: the
  // base plane turned about the screen's horizontal (x) axis, its normal
  // toward the screen's upper part, by this much; 0 is the thesis's sample
  // parallel to the screen (CentringSampleTilt centres it on the screen).
  double sample_tilt_deg = 0;
  // The camera's downward pitch; NaN aims it at the sample centre
  // (sample_below_mm). A number moves the sample point to where the
  // camera's axis meets the sample plane.
  double camera_pitch_deg = std::numeric_limits<double>::quiet_NaN();
  void Check() const;
};

Setup MakeCameraAboveScreenSetup(const CameraAboveScreenOptions& options);

// A webcam on top of a 27" 2560x1440 desk monitor (0.2331 mm pitch), the
// sample 150 mm in front of the screen and tilted toward it by
// CentringSampleTilt: the screen spans about +-25 degrees of surface tilt
// around the base plane, enough for a coin's relief (the laptop defaults
// span about +-10).
CameraAboveScreenOptions DeskMonitorOptions(int camera_width,
                                            int camera_height);

// The sample tilt (deg) that puts the base plane's mirror reflection, seen
// at the sample centre, on the middle of the (left) screen, found by
// bisection on the setup the options make; throws InputError when no tilt
// below 60 degrees does.
double CentringSampleTilt(const TwoScreenOptions& options);
double CentringSampleTilt(const CameraAboveScreenOptions& options);

}  // namespace mesoscan
