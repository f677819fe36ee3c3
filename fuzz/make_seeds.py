#!/usr/bin/env python3
"""Writes the hand-made seed inputs of fuzz/corpus/ (small, made here; no outside data).

Run from fuzz/: python3 make_seeds.py. The fuzzers' own finds are added beside these after
`cargo fuzz cmin`; see docs/reliability.md.
"""
import os, struct, zlib, random

def put(target, name, data):
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join("corpus", target, "seed-" + name), "wb") as f:
        f.write(data)

GOOD = """region = [[0, 0], [6, 0], [6, 4], [0, 4]]
[start]
position = [1.0, 1.0]
heading_deg = 90
[[wall]]
points = [[0, 0], [6, 0], [6, 4], [0, 4]]
closed = true
[[wall]]
points = [[3, 0], [3, 2.5]]
"""
put("scene_toml", "two-rooms.toml", GOOD)
put("scene_toml", "box.toml", """name = "box"
description = "a pillar"
region = [[0, 0], [5, 0], [5, 5], [0, 5]]
[start]
position = [1.0, 1.0]
[[wall]]
points = [[0, 0], [5, 0], [5, 5], [0, 5]]
closed = true
[[wall]]
points = [[2, 2], [3, 2], [3, 3], [2, 3]]
closed = true
""")
put("scene_toml", "no-walls.toml", "region = [[0, 0], [2, 0], [1, 2]]\n[start]\nposition = [1.0, 0.5]\nheading_deg = -45.5\n")
put("scene_toml", "bad-nan.toml", GOOD.replace("[3, 2.5]", "[3, nan]"))

def pgm(w, h, px):
    return b"P5\n%d %d\n255\n" % (w, h) + bytes(px)

def room(w, h, unknown_cols=0, pillar=False):
    px = []
    for r in range(h):
        for c in range(w):
            if c < unknown_cols:
                v = 205
            elif r < 2 or r >= h - 2 or c < 2 or c >= w - 2:
                v = 0
            elif pillar and 14 <= r < 20 and 14 <= c < 20:
                v = 0
            else:
                v = 254
            px.append(v)
    return px

def png(w, h, px, color_type=0):
    # 8-bit greyscale (0) or RGBA (6) PNG, no filtering.
    ch = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
    raw = b""
    for r in range(h):
        row = px[r * w:(r + 1) * w]
        line = []
        for v in row:
            line += {1: [v], 3: [v, v, v], 2: [v, 255], 4: [v, v, v, 255]}[ch]
        raw += b"\x00" + bytes(line)
    def chunk(t, d):
        c = struct.pack(">I", len(d)) + t + d
        return c + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, color_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))

YAML = "image: room.pgm\nresolution: 0.05\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
put("ros_map", "room-pgm", YAML.encode() + b"\0" + pgm(32, 32, room(32, 32)))
put("ros_map", "pillar-png", YAML.replace("room.pgm", "room.png").replace("negate: 0", "negate: false\nmode: scale").encode()
    + b"\0" + png(36, 36, room(36, 36, pillar=True), 6))
put("ros_map", "unknown-raw", YAML.replace("negate: 0", "negate: 1\nmode: raw").encode() + b"\0" + pgm(30, 24, room(30, 24, 3)))
put("ros_map", "bad-thresh", YAML.replace("free_thresh: 0.196", "free_thresh: 0.9").encode() + b"\0" + pgm(4, 4, [254] * 16))

put("raw_image", "room-pgm", b"\0" + pgm(32, 32, room(32, 32)))
put("raw_image", "room-png-grey", b"\0" + png(30, 30, room(30, 30, 2), 0))
put("raw_image", "room-png-rgb", b"\3" + png(20, 20, room(20, 20), 2))
put("raw_image", "tiny-pgm", b"\0" + pgm(3, 2, [254, 0, 254, 0, 254, 0]))

put("houseexpo", "rect.json", '{"id": "r1", "room_num": 1, "bbox": {"min": [0, 0], "max": [5.2, 3.5]}, "verts": [[0, 0], [5.2, 0], [5.2, 3.5], [0, 3.5]]}')
put("houseexpo", "l-shape.json", '{"id": "l", "verts": [[0, 0], [6, 0], [6, 4], [1, 4], [1, 8], [0, 8], [0, 0]], "room_category": {"kitchen": [[0, 0, 6, 4]]}}')
put("houseexpo", "notch.json", '{"id": "n", "room_num": 2, "verts": [[0,0],[8,0],[8,5],[4.05,5],[4.05,3],[3.95,3],[3.95,5],[0,5]]}')
put("houseexpo", "two-points.json", '{"verts": [[0, 0], [1, 1]]}')

def le16(v): return struct.pack("<h", v)
def view(cam, obs, heading=0, fov=255, rng=100):
    b = bytes([0]) + le16(cam[0]) + le16(cam[1]) + bytes([heading, fov, rng, len(obs)])
    for (x, y, var, conf) in obs:
        b += le16(x) + le16(y) + bytes([var, conf])
    return b
# scale byte 2: 0.1 m per unit.
square = [(-20, -20, 0, 0), (20, -20, 0, 0), (20, 20, 0, 0), (-20, 20, 0, 0)]
put("world_map", "square-views", b"\x02" + view((0, 0), square) * 3 + view((0, -30), square + [(0, 60, 0, 0)], 64))
put("world_map", "collinear", b"\x02" + view((0, -10), [(x, 0, 0, 0) for x in range(-30, 31, 10)]) * 2)
put("world_map", "close-mm", b"\x00" + view((0, -500), [(0, 0, 0, 0), (10, 0, 0, 0), (30, 0, 3, 200), (5, 5, 1, 0)]) * 2)
put("world_map", "body-path", b"\x02" + view((0, 0), square) + bytes([2]) + le16(-30) + le16(0) + le16(30) + le16(0) + bytes([20]) + view((0, 0), square))
raw = bytes([3]) + b"".join(struct.pack("<d", v) for v in [0.0, 0.0, 0.0, 6.0, 100.0, 2e9, 1.0])
put("world_map", "raw-huge", b"\x03" + view((0, 0), square[:2]) + raw + view((0, 0), square))
random.seed(8)
for i in range(3):
    put("world_map", "random-%d" % i, bytes(random.randrange(256) for _ in range(200)))
