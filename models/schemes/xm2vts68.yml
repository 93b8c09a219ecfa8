%YAML:1.0
---
# The XM2VTS / Stasm 68-point order the paper numbers its points in (pupils at 31 and 36,
# nose tip 67, mouth corners 48 and 54). 0-based. Left/right are the viewer's.
# The inner-lip mirror pairs (60-66) follow Stasm's layout as far as its point names tell.
format: mien.scheme
format_version: 1
scheme:
   name: xm2vts68
   description: "XM2VTS / Stasm 68 points: 0-14 jaw, 15-26 brows, 27-36 eyes and pupils, 37-47 nose, 48-66 mouth, 67 nose tip"
   n_points: 68
   mirror: [ 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0, 21, 22, 23, 24, 25, 26, 15, 16, 17, 18, 19, 20, 32, 33, 34, 35, 36, 27, 28, 29, 30, 31, 45, 44, 43, 42, 41, 40, 39, 38, 37, 47, 46, 54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55, 62, 61, 60, 65, 64, 63, 66, 67 ]
   contours:
      - { name: jaw, points: [ 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14 ], closed: 0 }
      - { name: right_brow, points: [ 15, 16, 17, 18, 19, 20 ], closed: 1 }
      - { name: left_brow, points: [ 21, 22, 23, 24, 25, 26 ], closed: 1 }
      - { name: left_eye, points: [ 27, 28, 29, 30 ], closed: 1 }
      - { name: right_eye, points: [ 32, 33, 34, 35 ], closed: 1 }
      - { name: nose, points: [ 37, 38, 39, 40, 41, 42, 43, 44, 45 ], closed: 0 }
      - { name: outer_lips, points: [ 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59 ], closed: 1 }
      - { name: inner_lips, points: [ 60, 61, 62, 63, 64, 65, 66 ], closed: 1 }
   regions:
      jaw: [ 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14 ]
      brows: [ 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26 ]
      eyes: [ 27, 28, 29, 30, 31, 32, 33, 34, 35, 36 ]
      nose: [ 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 67 ]
      mouth: [ 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66 ]
   outer_eye_corners: [ 27, 32 ]
   eyes: [ [ 31 ], [ 36 ] ]
   rigid_points: [ 27, 29, 32, 34, 37, 41, 45, 46, 47, 67 ]
   # eq (5) exactly as the paper prints it.
   fapu:
      - { name: IRISDO, axis: y, from: [ 33 ], to: [ 35 ] }
      - { name: MWO, axis: x, from: [ 48 ], to: [ 54 ] }
      - { name: MNSO, axis: y, from: [ 51 ], to: [ 66 ] }
      - { name: ENSO, axis: y, from: [ 37 ], to: [ 67 ] }
      - { name: ESO, axis: x, from: [ 31 ], to: [ 36 ] }
   # Table 1 exactly as the paper prints it.
   fap_groups:
      - { id: 1, name: mouth, points: [ 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65 ], fapu: MNSO, axis: y }
      - { id: 2, name: mouth_corners, points: [ 48, 54 ], fapu: MWO, axis: x }
      - { id: 3, name: brows, points: [ 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26 ], fapu: ENSO, axis: y }
      - { id: 4, name: inner_brows, points: [ 18, 24 ], fapu: ESO, axis: x }
      - { id: 5, name: eyelids, points: [ 28, 30, 33, 35 ], fapu: IRISDO, axis: y }
