# `ahead markers --scene configs/scenes/tabletop.yaml --paper a4`; docs/perception.md
dictionary: DICT_4X4_100
board:
  squares:
  - 7
  - 5
  square: 0.034
  marker: 0.025
  first_id: 30
  origin:
  - 0.0
  - 0.0
  - 0.0
  yaw_deg: 0.0
objects:
  red_box:
    size:
    - 0.05
    - 0.08
    - 0.05
    markers:
    - id: 0
      face: +y
      size: 0.037
      offset:
      - 0.0
      - 0.0
    - id: 1
      face: +z
      size: 0.037
      offset:
      - 0.0
      - 0.0
    - id: 2
      face: +x
      size: 0.037
      offset:
      - 0.0
      - 0.0
    - id: 3
      face: -z
      size: 0.037
      offset:
      - 0.0
      - 0.0
    - id: 4
      face: -x
      size: 0.037
      offset:
      - 0.0
      - 0.0
  blue_box:
    size:
    - 0.045
    - 0.11
    - 0.06
    markers:
    - id: 5
      face: +y
      size: 0.033
      offset:
      - 0.0
      - 0.0
    - id: 6
      face: +z
      size: 0.033
      offset:
      - 0.0
      - 0.0
    - id: 7
      face: +x
      size: 0.045
      offset:
      - 0.0
      - 0.0
    - id: 8
      face: -z
      size: 0.033
      offset:
      - 0.0
      - 0.0
    - id: 9
      face: -x
      size: 0.045
      offset:
      - 0.0
      - 0.0
  green_box:
    size:
    - 0.06
    - 0.06
    - 0.06
    markers:
    - id: 10
      face: +y
      size: 0.045
      offset:
      - 0.0
      - 0.0
    - id: 11
      face: +z
      size: 0.045
      offset:
      - 0.0
      - 0.0
    - id: 12
      face: +x
      size: 0.045
      offset:
      - 0.0
      - 0.0
    - id: 13
      face: -z
      size: 0.045
      offset:
      - 0.0
      - 0.0
    - id: 14
      face: -x
      size: 0.045
      offset:
      - 0.0
      - 0.0
  yellow_box:
    size:
    - 0.04
    - 0.13
    - 0.045
    markers:
    - id: 15
      face: +y
      size: 0.03
      offset:
      - 0.0
      - 0.0
    - id: 16
      face: +z
      size: 0.03
      offset:
      - 0.0
      - 0.0
    - id: 17
      face: +x
      size: 0.033
      offset:
      - 0.0
      - 0.0
    - id: 18
      face: -z
      size: 0.03
      offset:
      - 0.0
      - 0.0
    - id: 19
      face: -x
      size: 0.033
      offset:
      - 0.0
      - 0.0
  cyan_box:
    size:
    - 0.065
    - 0.07
    - 0.04
    markers:
    - id: 20
      face: +y
      size: 0.03
      offset:
      - 0.0
      - 0.0
    - id: 21
      face: +z
      size: 0.048
      offset:
      - 0.0
      - 0.0
    - id: 22
      face: +x
      size: 0.03
      offset:
      - 0.0
      - 0.0
    - id: 23
      face: -z
      size: 0.048
      offset:
      - 0.0
      - 0.0
    - id: 24
      face: -x
      size: 0.03
      offset:
      - 0.0
      - 0.0
  gray_box:
    size:
    - 0.055
    - 0.09
    - 0.05
    markers:
    - id: 25
      face: +y
      size: 0.037
      offset:
      - 0.0
      - 0.0
    - id: 26
      face: +z
      size: 0.041
      offset:
      - 0.0
      - 0.0
    - id: 27
      face: +x
      size: 0.037
      offset:
      - 0.0
      - 0.0
    - id: 28
      face: -z
      size: 0.041
      offset:
      - 0.0
      - 0.0
    - id: 29
      face: -x
      size: 0.037
      offset:
      - 0.0
      - 0.0
