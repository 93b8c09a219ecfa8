%YAML:1.0
---
format: "mien.train_part"
format_version: 1
part: 1
parts: 2
n_listed: 3
list_digest: fea20cd959090ce5
options: "profile=normal levels=1 half_length=0"
scheme: two
n_points: 2
images_held: 2
used:
   -
      at: 0
      image: "a.png"
      detector_missed: 0
      shape: !!opencv-matrix
         rows: r
         cols: 2
         dt: d
         data: [ 1., 2., 3., 4. ]
      copies: !!opencv-matrix
         rows: 4
         cols: 2
         dt: d
         data: [ 1., 2., 3., 4., 5., 6., 7., 8. ]
      in_detector_box: !!opencv-matrix
         rows: 2
         cols: 2
         dt: d
         data: [ 0.0, 0.2, 0.3, 0.4 ]
skipped:
   -
      at: 2
      image: "c.png"
      reason: "unreadable"
profiles:
   levels: 1
   length: 1
   full: 1
   count: 2.
   sums: !!opencv-matrix
      rows: 2
      cols: 4
      dt: d
      data: [ 2453667784., 2257., 0., 0., 0., 0., 0., -1. ]
   products: !!opencv-matrix
      rows: 2
      cols: 2
      dt: d
      data: [ 1., 2., 3., 4., 5., 6., 7., 8. ]
