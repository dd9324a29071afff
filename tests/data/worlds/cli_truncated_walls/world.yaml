# A world whose walls image is truncated (tests/cli: ctxsar run exits 2 naming the image).
walls:
  image: ../../maps/truncated.pgm
  resolution: 0.5
  origin: [0.0, 0.0, 0.0]
  negate: 0
  occupied_thresh: 0.65
  free_thresh: 0.196
  mode: trinary
start: [0.5, 0.5, 0.0]
