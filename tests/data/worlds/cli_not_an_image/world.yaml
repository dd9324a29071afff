# A world whose walls "image" is a text file (tests/cli: ctxsar run exits 2 naming the file).
walls:
  image: ../../maps/not_an_image.txt
  resolution: 0.25
  origin: [0.0, 0.0, 0.0]
  negate: 0
  occupied_thresh: 0.65
  free_thresh: 0.196
  mode: trinary
start: [1.0, 1.0, 0.0]
