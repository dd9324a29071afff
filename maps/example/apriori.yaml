# The ctxsar example a priori map (DESIGN 3.1), written by make_example.py.
# 80 x 40 cells of 0.5 m: 40 m x 20 m from the origin.
image: occupancy.pgm
resolution: 0.5
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
mobility: mobility.pgm   # by x: easy < 10 m <= medium < 20 m <= hard < 30 m <= unknown
victims: victims.pgm     # by y: easy < 7 m <= medium < 14 m <= hard; unknown where x >= 30 m
comm_points: [[2.0, 2.0], [35.0, 18.0]]
