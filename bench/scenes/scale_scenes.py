"""Writes the scenes of bench/radiosity_hierarchical.md's scale table: the
Ward room (ward-room.json) with a finely tessellated sphere on its floor, or
with a mesh file standing on it. Usage:
  python3 bench/scenes/scale_scenes.py OUT.json sphere TOLERANCE
  python3 bench/scenes/scale_scenes.py OUT.json mesh FILE SCALE
  python3 bench/scenes/scale_scenes.py OUT.json icosphere LEVEL
The icosphere (20 * 4^LEVEL triangles, written as OUT.obj beside OUT.json)
is a triangle mesh, so the radiosity mesh and the traced geometry are the
same surfaces; the analytic sphere's facets lie inside the sphere Embree
traces, which makes them buried (radiosity/open_area.h).
"""
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
scene = json.load(open(os.path.join(here, "ward-room.json")))
out = sys.argv[1]
scene["$schema"] = os.path.relpath(os.path.join(here, "..", "..", "scenes", "penumbra.schema.json"), os.path.dirname(os.path.abspath(out)))
scene["materials"]["object"] = {"diffuse": [0.5, 0.5, 0.5]}
scene["radiosity"] = {"max_element_edge": 0.25, "solver": "hierarchical"}
if sys.argv[2] == "sphere":
    scene["objects"].append({"type": "sphere", "name": "sphere", "material": "object", "center": [5, 1, 3], "radius": 1})
    scene["radiosity"]["tessellation_tolerance"] = float(sys.argv[3])
elif sys.argv[2] == "icosphere":
    t = (1 + 5 ** 0.5) / 2
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
             (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    norm = lambda v: tuple(c / sum(x * x for x in v) ** 0.5 for c in v)
    verts = [norm(v) for v in verts]
    for _ in range(int(sys.argv[3])):
        cache, out_faces = {}, []
        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                verts.append(norm(tuple((x + y) / 2 for x, y in zip(verts[a], verts[b]))))
                cache[key] = len(verts) - 1
            return cache[key]
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            out_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = out_faces
    obj = os.path.splitext(os.path.abspath(out))[0] + ".obj"
    with open(obj, "w") as f:
        for v in verts:
            f.write("v %.9f %.9f %.9f\n" % v)
        for a, b, c in faces:
            f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))
    scene["objects"].append({"type": "mesh", "name": "icosphere", "material": "object", "file": obj,
                             "transform": {"translate": [5, 1.01, 3], "scale": 1}})
else:
    s = float(sys.argv[4])
    scene["objects"].append({"type": "mesh", "name": "model", "material": "object", "file": os.path.abspath(sys.argv[3]),
                             "transform": {"translate": [5, 0.8, 3], "scale": [s, s, s]}})
json.dump(scene, open(out, "w"), indent=1)
