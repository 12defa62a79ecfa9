%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 4
   cols: ÿÿ3
   dt: d
   data: [ 500., 0., 320., 0., 500., 00001e-01, -5.0000000000000003e-02, 0., 0., 0. ]
