# An example tabletop in the headset world frame (Unity: x right, y up, z forward; metres), laid out
# within the paper's ranges (III-B.1): objects on the table (y = half their height) inside
# x in [-0.40, 0.40], z in [-0.35, 0.30]; slots of radius 0.15 m on the side and far edges.
objects:
  - {id: red_box,    position: [-0.30, 0.040, -0.10], rotation: [0, 0, 0, 1],           size: [0.050, 0.080, 0.050]}
  - {id: blue_box,   position: [-0.12, 0.055,  0.12], rotation: [0, 0.259, 0, 0.966],   size: [0.045, 0.110, 0.060]}
  - {id: green_box,  position: [ 0.02, 0.030, -0.05], rotation: [0, 0.383, 0, 0.924],   size: [0.060, 0.060, 0.060]}
  - {id: yellow_box, position: [ 0.18, 0.065,  0.20], rotation: [0, 0, 0, 1],           size: [0.040, 0.130, 0.045]}
  - {id: cyan_box,   position: [ 0.30, 0.035, -0.20], rotation: [0, -0.174, 0, 0.985],  size: [0.065, 0.070, 0.040]}
  - {id: gray_box,   position: [-0.05, 0.045, -0.28], rotation: [0, 0.609, 0, 0.793],   size: [0.055, 0.090, 0.050]}
slots:
  - {id: slot_1, centre: [-0.75, 0.15,  0.05], radius: 0.15}
  - {id: slot_2, centre: [-0.45, 0.25,  0.375], radius: 0.15}
  - {id: slot_3, centre: [ 0.00, 0.20,  0.375], radius: 0.15}
  - {id: slot_4, centre: [ 0.45, 0.25,  0.375], radius: 0.15}
  - {id: slot_5, centre: [ 0.75, 0.15,  0.05], radius: 0.15}
  - {id: slot_6, centre: [-0.75, 0.10, -0.28], radius: 0.15}
