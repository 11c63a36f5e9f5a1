#!/usr/bin/python3
"""Writes config/scenes/meshes/table.obj: the example mesh obstacle of config/scenes/table.yaml.

A small table in the training workspace (x 0.3..0.5, y -0.25..0.25, z 0.3..0.6): a top of
0.2 x 0.2 x 0.02 m at z 0.43..0.45 on four legs of 2 x 2 cm. Each part is a closed box of its
own (no shared vertices), so the collision world sees its inside and MuJoCo, which collides a
mesh through its convex hull, gets one exact geom per part. Faces point outward.
    scripts/make_table_mesh.py [OUT.obj]
"""
import sys

TOP = ((0.30, -0.10, 0.43), (0.50, 0.10, 0.45))
LEG = 0.02
QUADS = ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5))


def boxes():
    yield TOP
    (x0, y0, _), (x1, y1, _) = TOP
    for x in (x0, x1 - LEG):
        for y in (y0, y1 - LEG):
            yield (x, y, 0.30), (x + LEG, y + LEG, TOP[0][2])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "config/scenes/meshes/table.obj"
    lines = ["# A table of five boxes: written by scripts/make_table_mesh.py"]
    base = 1
    for lo, hi in boxes():
        lines.append("o part%d" % (base // 8))
        for i in range(8):
            lines.append("v %.4f %.4f %.4f" % tuple(hi[k] if i >> k & 1 else lo[k] for k in range(3)))
        for a, b, c, d in QUADS:
            lines.append("f %d %d %d" % (base + a, base + b, base + c))
            lines.append("f %d %d %d" % (base + a, base + c, base + d))
        base += 8
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote %s: %d boxes, %d triangles" % (out, base // 8, 12 * (base // 8)))


if __name__ == "__main__":
    main()
