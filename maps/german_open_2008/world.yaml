# The ground truth of a ctxsar world (DESIGN 3.2); the robot never reads this file.
# Written by ctxsar_generate_world --seed 2008 (docs/worlds.md); regenerate rather than edit.
description: "RoboCup-Rescue-scale arena, ctxsar_generate_world --seed 2008"
apriori: apriori.yaml
walls:
  image: walls.pgm
  resolution: 0.2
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
  - {pos: [158.90, 67.21], z: 0.24, occlusion: 0.73}
  - {pos: [80.47, 68.76], z: 0.22, occlusion: 0.49}
  - {pos: [64.21, 146.27], z: 0.16, occlusion: 0.15}
  - {pos: [83.78, 59.93], z: 0.84, occlusion: 0.20}
  - {pos: [83.81, 53.88], z: 0.08, occlusion: 0.27}
  - {pos: [144.86, 181.26], z: 0.30, occlusion: 0.21}
  - {pos: [13.01, 140.83], z: 0.07, occlusion: 0.51}
  - {pos: [15.76, 89.93], z: 0.30, occlusion: 0.61}
  - {pos: [39.86, 170.47], z: 0.23, occlusion: 0.51}
  - {pos: [59.26, 21.50], z: 0.19, occlusion: 0.56}
  - {pos: [57.13, 80.23], z: 0.05, occlusion: 0.21}
  - {pos: [184.78, 169.02], z: 0.25, occlusion: 0.51}
  - {pos: [64.97, 46.91], z: 1.16, occlusion: 0.07}
  - {pos: [41.12, 46.22], z: 0.30, occlusion: 0.12}
  - {pos: [108.33, 1.33], z: 0.19, occlusion: 0.20}
  - {pos: [115.89, 46.28], z: 0.93, occlusion: 0.44}
  - {pos: [181.27, 62.53], z: 1.12, occlusion: 0.74}
  - {pos: [199.00, 36.39], z: 0.15, occlusion: 0.36}
  - {pos: [170.52, 198.22], z: 0.24, occlusion: 0.71}
  - {pos: [68.16, 167.90], z: 0.26, occlusion: 0.21}
  - {pos: [133.56, 124.63], z: 0.95, occlusion: 0.24}
  - {pos: [142.47, 145.59], z: 0.02, occlusion: 0.16}
comm_stations:
  - {pos: [12.58, 14.97], range_m: 30.00}
  - {pos: [101.14, 100.16], range_m: 35.00}
  - {pos: [149.34, 152.13], range_m: 35.00}
events:
  - {at_s: 370.00, block: [[20.55, 193.38], [23.95, 193.38]], width_m: 0.40}
  - {at_s: 450.00, block: [[20.55, 94.12], [20.55, 96.62]], width_m: 0.40}
start: [10.58, 12.97, 0.00]
