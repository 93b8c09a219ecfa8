%YAML:1.0
---
# The iBUG / 300-W 68-point order (Sagonas et al. 2013), the order of ../shared/data. 0-based.
format: mien.scheme
format_version: 1
scheme:
   name: ibug68
   description: "iBUG 300-W 68 points: 0-16 jaw, 17-26 brows, 27-35 nose, 36-47 eyes, 48-67 lips"
   n_points: 68
   mirror: [ 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17, 27, 28, 29, 30, 35, 34, 33, 32, 31, 45, 44, 43, 42, 47, 46, 39, 38, 37, 36, 41, 40, 54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55, 64, 63, 62, 61, 60, 67, 66, 65 ]
   contours:
      - { name: jaw, points: [ 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16 ], closed: 0 }
      - { name: right_brow, points: [ 17, 18, 19, 20, 21 ], closed: 0 }
      - { name: left_brow, points: [ 22, 23, 24, 25, 26 ], closed: 0 }
      - { name: nose_bridge, points: [ 27, 28, 29, 30 ], closed: 0 }
      - { name: nose_base, points: [ 31, 32, 33, 34, 35 ], closed: 0 }
      - { name: right_eye, points: [ 36, 37, 38, 39, 40, 41 ], closed: 1 }
      - { name: left_eye, points: [ 42, 43, 44, 45, 46, 47 ], closed: 1 }
      - { name: outer_lips, points: [ 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59 ], closed: 1 }
      - { name: inner_lips, points: [ 60, 61, 62, 63, 64, 65, 66, 67 ], closed: 1 }
   regions:
      jaw: [ 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16 ]
      brows: [ 17, 18, 19, 20, 21, 22, 23, 24, 25, 26 ]
      nose: [ 27, 28, 29, 30, 31, 32, 33, 34, 35 ]
      eyes: [ 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47 ]
      mouth: [ 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67 ]
   # Evaluation subsets (300-W): 51 points without the jaw; 49 without the inner mouth corners too.
   subsets:
      - { name: "51", points: [ 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67 ] }
      - { name: "49", points: [ 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 61, 62, 63, 65, 66, 67 ] }
   outer_eye_corners: [ 36, 45 ]
   eyes: [ [ 36, 37, 38, 39, 40, 41 ], [ 42, 43, 44, 45, 46, 47 ] ]
   # Points an expression barely moves: eye corners and the nose (FAP table alignment).
   rigid_points: [ 36, 39, 42, 45, 27, 28, 29, 30, 31, 32, 33, 34, 35 ]
   # eq (5) as MPEG-4 defines the units, mapped onto this order (DESIGN.md).
   fapu:
      - { name: IRISDO, axis: y, from: [ 37, 38, 43, 44 ], to: [ 41, 40, 47, 46 ] }
      - { name: MWO, axis: x, from: [ 48 ], to: [ 54 ] }
      - { name: ESO, axis: distance, from: [ 36, 37, 38, 39, 40, 41 ], to: [ 42, 43, 44, 45, 46, 47 ] }
      - { name: ENSO, axis: y, from: [ 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47 ], to: [ 33 ] }
      - { name: MNSO, axis: y, from: [ 33 ], to: [ 62 ] }
   # Table 1 of the paper, mapped onto this order.
   fap_groups:
      - { id: 1, name: mouth, points: [ 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67 ], fapu: MNSO, axis: y }
      - { id: 2, name: mouth_corners, points: [ 48, 54 ], fapu: MWO, axis: x }
      - { id: 3, name: brows, points: [ 17, 18, 19, 20, 21, 22, 23, 24, 25, 26 ], fapu: ENSO, axis: y }
      - { id: 4, name: inner_brows, points: [ 21, 22 ], fapu: ESO, axis: x }
      - { id: 5, name: eyelids, points: [ 37, 38, 40, 41, 43, 44, 46, 47 ], fapu: IRISDO, axis: y }
