#!/usr/bin/env python3
"""Writes the small map files of the world layer's unit tests (python3 stdlib only).

Run from anywhere: python3 tests/data/maps/make_test_maps.py. The files are committed; this
script only documents how they were made and regenerates them identically.
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write(name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(HERE, name), mode) as f:
        f.write(data)


def pgm(rows, maxval=255):
    """rows: list of lists of gray values, top row first (image order)."""
    h, w = len(rows), len(rows[0])
    body = bytes(v for row in rows for v in row)
    return b"P5\n# ctxsar test map\n%d %d\n%d\n" % (w, h, maxval) + body


def png(rows, color_type):
    """rows: list of lists of pixel tuples, top row first. color_type 4 = gray+alpha, 6 = RGBA."""
    h, w = len(rows), len(rows[0])
    raw = b"".join(b"\x00" + bytes(c for px in row for c in px) for row in rows)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, color_type, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


NAV2 = """image: {image}
resolution: {resolution}
origin: {origin}
negate: {negate}
occupied_thresh: 0.65
free_thresh: 0.196
mode: {mode}
"""


def bmp(rows):
    """rows: list of lists of gray values, top row first. An uncompressed (BI_RGB) 24-bit BMP, as
    GIMP and ImageMagick save a map: rows bottom-up, each padded to 4 bytes."""
    h, w = len(rows), len(rows[0])
    pad = (4 - (3 * w) % 4) % 4
    body = b"".join(b"".join(bytes((v, v, v)) for v in row) + bytes(pad) for row in reversed(rows))
    header = struct.pack("<IiiHHIIiiII", 40, w, h, 1, 24, 0, len(body), 2835, 2835, 0, 0)
    return b"BM" + struct.pack("<IHHI", 14 + len(header) + len(body), 0, 0, 14 + len(header)) + header + body


def nav2(image, resolution="0.5", origin="[1.0, -2.0, 0.0]", negate=0, mode="trinary", extra=""):
    return NAV2.format(image=image, resolution=resolution, origin=origin, negate=negate, mode=mode) + extra


# A 4 x 3 occupancy image: top row occupied, middle row unknown, bottom row free, except the
# bottom-left pixel (cell 0) which is occupied.
TINY = [[0, 0, 0, 0],
        [205, 205, 205, 205],
        [0, 254, 254, 254]]
write("tiny.pgm", pgm(TINY))
write("tiny.yaml", nav2("tiny.pgm"))
write("tiny_negate.yaml", nav2("tiny.pgm", negate=1))

# The same image as an uncompressed 24-bit BMP: the same cells as tiny.pgm.
write("tiny.bmp", bmp(TINY))
write("tiny_bmp.yaml", nav2("tiny.bmp"))

# A keepout mask as nav2's keepout filter reads one (nav2_bringup's depot_keepout.yaml: trinary,
# free_thresh 0.25): black is keepout (100); white and the 205 gray (occ 0.196 < 0.25) are free.
KEEPOUT = [[254, 254, 0, 0, 254],
           [254, 205, 0, 0, 254],
           [205, 205, 254, 254, 254]]
write("keepout_mask.pgm", pgm(KEEPOUT))
write("keepout_mask.yaml", "image: keepout_mask.pgm\nmode: trinary\nresolution: 0.05\norigin: [0.0, 0.0, 0]\n"
      "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n")

# A speed mask as nav2's speed filter reads one (depot_speed.yaml: scale, thresholds 0 and 1):
# cell = rint((1 - v/255) * 100), so 254 -> 0, 205 -> 20, 191 -> 25, 127 -> 50, 0 -> 100; the
# filter then reads a cell as a speed limit (a percentage, or value * multiplier + base).
write("speed_mask.pgm", pgm([[254, 205, 191, 127, 0],
                              [255, 254, 205, 127, 127]]))
write("speed_mask.yaml", "image: speed_mask.pgm\nmode: scale\nresolution: 0.05\norigin: [0.0, 0.0, 0]\n"
      "negate: 0\noccupied_thresh: 1.0\nfree_thresh: 0.0\n")

# Raw mode keeps 0..100, everything else is unknown.
write("raw.pgm", pgm([[0, 50, 100, 101, 255]]))
write("raw.yaml", nav2("raw.pgm", mode="raw"))

# Scale mode between the thresholds: occ = 1 - v/255; free < 0.196 < occ < 0.65 < occupied.
write("scale.pgm", pgm([[254, 200, 127, 100, 0]]))
write("scale.yaml", nav2("scale.pgm", mode="scale"))

# Alpha: gray+alpha PNG. Pixel 0: gray 254 opaque (free). Pixel 1: gray 254, alpha 0 -> trinary
# shade (3*254+0)/4/255 = 0.747, occ 0.253 -> unknown; scale mode -> unknown (not opaque).
# Pixel 2: gray 0, alpha 0 -> trinary occ 1 -> occupied. Pixel 3: gray 0 opaque -> occupied.
write("alpha.png", png([[(254, 255), (254, 0), (0, 0), (0, 255)]], 4))
write("alpha.yaml", nav2("alpha.png"))
write("alpha_scale.yaml", nav2("alpha.png", mode="scale"))

# A maxval-1 PGM (netpbm scales 1 -> 255): 0 black (occupied), 1 white (free).
write("maxval1.pgm", pgm([[0, 1]], maxval=1))
write("maxval1.yaml", nav2("maxval1.pgm"))

# ---- bad nav2 input ----
write("missing_resolution.yaml", "image: tiny.pgm\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
write("nan_origin.yaml", nav2("tiny.pgm", origin="[.nan, 0.0, 0.0]"))
write("short_origin.yaml", nav2("tiny.pgm", origin="[0.0, 0.0]"))
write("text_resolution.yaml", nav2("tiny.pgm", resolution="fine"))
write("negative_resolution.yaml", nav2("tiny.pgm", resolution="-0.1"))
write("bad_mode.yaml", nav2("tiny.pgm", mode="ternary"))
write("swapped_thresholds.yaml", "image: tiny.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.2\nfree_thresh: 0.6\n")
write("syntax_error.yaml", "image: tiny.pgm\nresolution: [0.5\norigin: [0.0, 0.0, 0.0]\n")
write("not_an_image.txt", "This is not an image.\n")
write("not_an_image.yaml", nav2("not_an_image.txt"))
write("truncated.pgm", pgm(TINY)[:-5])
write("truncated.yaml", nav2("truncated.pgm"))
write("ascii.pgm", "P2\n2 1\n255\n0 254\n")
write("ascii.yaml", nav2("ascii.pgm"))
write("huge.pgm", b"P5\n30000 30000\n255\n" + bytes(16))
write("huge.yaml", nav2("huge.pgm"))
ALPHA = png([[(254, 255), (254, 0), (0, 0), (0, 255)]], 4)
write("png_no_iend.png", ALPHA[:-12])  # the IEND chunk cut off
write("png_no_iend.yaml", nav2("png_no_iend.png"))
write("png_cut_idat.png", ALPHA[:-16])  # the IDAT chunk's CRC and IEND cut off
write("png_cut_idat.yaml", nav2("png_cut_idat.png"))

# ---- a priori maps on tiny.pgm ----
MOB = [[254, 127, 0, 205],
       [254, 127, 0, 205],
       [254, 127, 0, 205]]
VIC = [[0, 0, 0, 0],
       [127, 127, 127, 127],
       [254, 254, 254, 205]]
write("tiny_mobility.pgm", pgm(MOB))
write("tiny_victims.pgm", pgm(VIC))
write("apriori_tiny.yaml", nav2("tiny.pgm", extra="mobility: tiny_mobility.pgm\nvictims: tiny_victims.pgm\n"
                                                 "comm_points: [[1.5, -1.5], [2.0, -0.5]]\n"))
write("apriori_no_layers.yaml", nav2("tiny.pgm"))
write("small_layer.pgm", pgm([[254, 254, 254], [254, 254, 254]]))
write("apriori_mismatch.yaml", nav2("tiny.pgm", extra="mobility: small_layer.pgm\n"))
# Gray 50 at image column 2, row 1 (counted from the top).
BAD = [row[:] for row in VIC]
BAD[1][2] = 50
write("gray50_victims.pgm", pgm(BAD))
write("apriori_gray50.yaml", nav2("tiny.pgm", extra="victims: gray50_victims.pgm\n"))
write("apriori_unknown_key.yaml", nav2("tiny.pgm", extra="mobilty: tiny_mobility.pgm\n"))
write("apriori_missing_layer.yaml", nav2("tiny.pgm", extra="mobility: no_such_layer.pgm\n"))
write("apriori_bad_comm.yaml", nav2("tiny.pgm", extra="comm_points: [[1.0, 2.0], [3.0]]\n"))

# Strict thresholds: with free_thresh 0 and occupied_thresh 1, white (occ exactly 0) is not free
# and black (occ exactly 1) is not occupied: nav2 compares with < and >, never <= or >=.
write("strict.pgm", pgm([[255, 0, 127]]))
write("strict.yaml", "image: strict.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 1.0\nfree_thresh: 0.0\n")
