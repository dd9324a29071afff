# A world whose walls origin is not a number (tests/cli: ctxsar run exits 2 naming file and line).
walls:
  image: ../small/walls.pgm
  resolution: 0.25
  origin: [.nan, 0.0, 0.0]
  negate: 0
  occupied_thresh: 0.65
  free_thresh: 0.196
  mode: trinary
start: [1.0, 1.0, 0.0]
