# The a priori map of a ctxsar world (DESIGN 3.1): coarse, and only correlated with the
# true hazards. Written by ctxsar_generate_world --seed 2008.
image: occupancy.pgm
resolution: 1.0
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
mobility: mobility.pgm     # 254 easy, 127 medium, 0 hard, 205 unknown
victims: victims.pgm       # 254 easy, 127 medium, 0 hard, 205 unknown
comm_points: [[12.58, 14.97], [101.14, 100.16], [149.34, 152.13]]
