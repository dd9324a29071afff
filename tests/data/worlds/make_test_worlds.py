#!/usr/bin/env python3
"""Writes the simulator world-loader test data (python3 stdlib only):
small/ a 40 m x 20 m world in the frame of maps/example, and bad/ worlds with one error each.

Run from anywhere: python3 tests/data/worlds/make_test_worlds.py. The files are committed.
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
RES = 0.25
W, H = 160, 80  # 40 m x 20 m


def path(*parts):
    p = os.path.join(HERE, *parts)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    return p


def write(name, text):
    with open(path(*name.split("/")), "w") as f:
        f.write(text)


def pgm(name, value, w=W, h=H):
    """value(ix, iy) with iy counted from the bottom (grid order); written top row first."""
    body = bytes(value(ix, h - 1 - r) for r in range(h) for ix in range(w))
    with open(path(*name.split("/")), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h) + body)


def centre(ix, iy):
    return (ix + 0.5) * RES, (iy + 0.5) * RES


def walls(ix, iy):
    x, y = centre(ix, iy)
    if x >= 36 and y >= 16:
        return 205  # the top-right corner is outside the world
    if ix in (0, W - 1) or iy in (0, H - 1):
        return 0
    if 19.5 <= x < 20.0 and y < 12.0:
        return 0  # an interior wall at x = 19.5..20 m from the bottom up to y = 12 m
    return 254


def height(ix, iy):
    x, _ = centre(ix, iy)
    if x < 10:
        return 0
    if x < 15:
        return int((x - 10) / 5 * 100)  # a 5 m ramp up to 1.0 m (gray 100 * 0.01 m), floored
    return 100


def roughness(ix, iy):
    x, _ = centre(ix, iy)
    return 200 if 20 <= x < 30 else 0


def holes(ix, iy):
    x, y = centre(ix, iy)
    return 0 if (25 <= x < 26 and 5 <= y < 6) else 254


pgm("small/walls.pgm", walls)
pgm("small/height.pgm", height)
pgm("small/roughness.pgm", roughness)
pgm("small/holes.pgm", holes)
pgm("small/height_small.pgm", height, w=80, h=40)

SMALL = """# A small world for the loader's tests, in the frame of maps/example.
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
"""
write("small/world.yaml", SMALL)

# Minimal: walls given as the path of a nav2 map YAML, nothing optional.
write("small/walls_map.yaml", "image: walls.pgm\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
write("small/minimal.yaml", "walls: walls_map.yaml\nstart: [1.0, 1.0, 0.0]\n")

WALLS = """walls:
  image: ../small/walls.pgm
  resolution: 0.25
  origin: [0.0, 0.0, 0.0]
  negate: 0
  occupied_thresh: 0.65
  free_thresh: 0.196
"""
START = "start: [2.0, 2.0, 0.0]\n"

# name -> (text, line of the error, a phrase of the message)
BAD = {
    "unknown_key": (WALLS + START + "victim:\n  - {pos: [5.0, 5.0]}\n", 9, "unknown key 'victim'"),
    "missing_walls": (START, 1, "missing key 'walls'"),
    "missing_start": (WALLS, 1, "missing key 'start'"),
    "walls_bad_key": (WALLS.replace("resolution", "resolutoin") + START, 3, "unknown key 'resolutoin'"),
    "walls_missing_file": ("walls: no_such_map.yaml\n" + START, 1, "does not exist"),
    "walls_nan_origin": (WALLS.replace("[0.0, 0.0, 0.0]", "[0.0, .nan, 0.0]") + START, 4, "finite"),
    "apriori_missing": ("apriori: nowhere.yaml\n" + WALLS + START, 1, "does not exist"),
    "start_in_wall": (WALLS + "start: [19.75, 5.0, 0.0]\n", 8, "inside a wall"),
    "start_outside": (WALLS + "start: [38.0, 18.0, 0.0]\n", 8, "outside the world"),
    "start_off_map": (WALLS + "start: [41.0, 5.0, 0.0]\n", 8, "off the walls map"),
    "start_short": (WALLS + "start: [1.0, 1.0]\n", 8, "3 numbers"),
    "victim_off_map": (WALLS + START + "victims:\n  - {pos: [5.0, 5.0]}\n  - {pos: [5.0, -1.0]}\n", 11,
                       "victims[1] pos"),
    "victim_bad_occlusion": (WALLS + START + "victims:\n  - {pos: [5.0, 5.0], occlusion: 1.5}\n", 10,
                             "occlusion must be in [0, 1]"),
    "victim_text_z": (WALLS + START + "victims:\n  - {pos: [5.0, 5.0], z: high}\n", 10, "must be a number"),
    "victims_not_a_list": (WALLS + START + "victims: {pos: [5.0, 5.0]}\n", 9, "must be a sequence"),
    "comm_bad_range": (WALLS + START + "comm_stations:\n  - {pos: [2.0, 2.0], range_m: 0}\n", 10, "range_m must be > 0"),
    "comm_missing_range": (WALLS + START + "comm_stations:\n  - {pos: [2.0, 2.0]}\n", 10, "missing key 'range_m'"),
    "event_bad_block": (WALLS + START + "events:\n  - {at_s: 10, block: [[1.0, 1.0]], width_m: 0.4}\n", 10,
                        "block must be"),
    "event_negative_time": (WALLS + START + "events:\n  - {at_s: -1, block: [[1.0, 1.0], [2.0, 2.0]], width_m: 0.4}\n",
                            10, "at_s must be >= 0"),
    "terrain_mismatch": (WALLS + START + "terrain:\n  height: ../small/height_small.pgm\n  height_scale_m: 0.01\n", 0,
                         "80 x 40"),
    "terrain_no_scale": (WALLS + START + "terrain:\n  height: ../small/height.pgm\n", 10, "missing key 'height_scale_m'"),
    "terrain_bad_key": (WALLS + START + "terrain:\n  rough: ../small/roughness.pgm\n", 10, "unknown key 'rough'"),
    "terrain_missing_file": (WALLS + START + "terrain:\n  holes: ../small/no_holes.pgm\n", 10, "does not exist"),
    "syntax_error": (WALLS + "start: [1.0, 1.0\n", 9, "YAML syntax error"),
}
listing = []
for name, (text, line, phrase) in sorted(BAD.items()):
    write("bad/%s.yaml" % name, text)
    listing.append("%s.yaml\t%d\t%s" % (name, line, phrase))
# The test reads this table: file, expected line (0 = the error names an image), message phrase.
write("bad/expected.tsv", "\n".join(listing) + "\n")
