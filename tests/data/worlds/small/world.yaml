# A small world for the loader's tests, in the frame of maps/example.
description: 40 m x 20 m, a wall at x = 19.5 m, a ramp at x = 10..15 m, rubble at x = 20..30 m
apriori: ../../../../maps/example/apriori.yaml
walls:
  image: walls.pgm
  resolution: 0.25
  origin: [0.0, 0.0, 0.0]
  negate: 0
  occupied_thresh: 0.65
  free_thresh: 0.196
  mode: trinary
terrain:
  height: height.pgm
  height_scale_m: 0.01
  roughness: roughness.pgm
  holes: holes.pgm
victims:
  - {pos: [5.0, 15.0], z: 0.0, occlusion: 0.2}
  - {pos: [25.0, 10.0], z: 1.2}
  - {pos: [34.0, 3.0], occlusion: 0.9}
comm_stations:
  - {pos: [2.0, 2.0], range_m: 25.0}
  - {pos: [35.0, 10.0], range_m: 10.0}
events:
  - {at_s: 400, block: [[30.0, 12.0], [33.0, 12.0]], width_m: 0.4}
  - {at_s: 120.5, block: [[18.0, 15.0], [22.0, 15.0]], width_m: 0.3}
start: [2.0, 2.0, 1.57]
