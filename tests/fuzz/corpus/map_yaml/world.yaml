apriori: apriori_tiny.yaml
walls:
  image: tiny.pgm
  resolution: 0.5
  origin: [1.0, -2.0, 0.0]
  negate: 0
  occupied_thresh: 0.65
  free_thresh: 0.196
  mode: trinary
terrain:
  height: tiny_mobility.pgm
  height_scale_m: 0.01
  roughness: tiny_victims.pgm
  holes: tiny.pgm
victims:
  - {pos: [1.5, -1.5], z: 0.0, occlusion: 0.2}
comm_stations:
  - {pos: [1.5, -1.5], range_m: 25.0}
events:
  - {at_s: 4, block: [[1.0, -1.0], [2.0, -1.0]], width_m: 0.4}
start: [1.5, -1.5, 0.0]
