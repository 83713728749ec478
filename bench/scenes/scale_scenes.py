"""Writes the scenes of bench/radiosity_hierarchical.md's scale table: the
Ward room (ward-room.json) with a finely tessellated sphere on its floor, or
with a mesh file standing on it. Usage:
  python3 bench/scenes/scale_scenes.py OUT.json sphere TOLERANCE
  python3 bench/scenes/scale_scenes.py OUT.json mesh FILE SCALE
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
else:
    s = float(sys.argv[4])
    scene["objects"].append({"type": "mesh", "name": "model", "material": "object", "file": os.path.abspath(sys.argv[3]),
                             "transform": {"translate": [5, 0.8, 3], "scale": [s, s, s]}})
json.dump(scene, open(out, "w"), indent=1)
