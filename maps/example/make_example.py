#!/usr/bin/env python3
"""Writes maps/example/: a 40 m x 20 m a priori map (80 x 40 cells of 0.5 m, origin (0, 0)).

python3 stdlib only; run it from anywhere: python3 maps/example/make_example.py.
- occupancy.pgm: a one-cell wall border (gray 0, occupied), free inside (254).
- mobility.pgm, by x: [0, 10) easy 254, [10, 20) medium 127, [20, 30) hard 0, x >= 30 unknown 205.
- victims.pgm, by y: [0, 7) easy, [7, 14) medium, [14, 20) hard; unknown wherever x >= 30.
A cell's level is the level of its centre; rows are written top first (image order), so image
row r holds cells whose centre is at y = (HEIGHT - r - 0.5) * RES.
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
RES = 0.5
WIDTH, HEIGHT = 80, 40
EASY, MEDIUM, HARD, UNKNOWN = 254, 127, 0, 205


def centre(column, row):
    return (column + 0.5) * RES, (HEIGHT - row - 0.5) * RES


def occupancy(column, row):
    border = column in (0, WIDTH - 1) or row in (0, HEIGHT - 1)
    return 0 if border else 254


def mobility(column, row):
    x, _ = centre(column, row)
    if x < 10:
        return EASY
    if x < 20:
        return MEDIUM
    if x < 30:
        return HARD
    return UNKNOWN


def victims(column, row):
    x, y = centre(column, row)
    if x >= 30:
        return UNKNOWN
    if y < 7:
        return EASY
    if y < 14:
        return MEDIUM
    return HARD


def write_pgm(name, value, comment):
    body = bytes(value(c, r) for r in range(HEIGHT) for c in range(WIDTH))
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(b"P5\n# %s\n%d %d\n255\n" % (comment.encode(), WIDTH, HEIGHT) + body)


YAML = """# The ctxsar example a priori map (DESIGN 3.1), written by make_example.py.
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
"""

if __name__ == "__main__":
    write_pgm("occupancy.pgm", occupancy, "ctxsar example: occupancy")
    write_pgm("mobility.pgm", mobility, "ctxsar example: mobility")
    write_pgm("victims.pgm", victims, "ctxsar example: victims")
    with open(os.path.join(HERE, "apriori.yaml"), "w") as f:
        f.write(YAML)
