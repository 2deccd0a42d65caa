#!/usr/bin/env python3
"""Writes scenes/rtiow-final.json from ../shared/data/rtiow-final-spheres.json: the 486-sphere
final scene of "Ray Tracing in One Weekend", the common benchmark geometry. The book's path-traced
materials are mapped onto rayscope's Whitted model: diffuse albedo -> Phong colour; metal ->
a reflective material whose roughness is the book's fuzz (the lecture's square lobe); glass ->
reflective and transparent with the book's index. The book lights everything with its sky; here
a sun and the same sky colour as the background do. Standard library only."""
import json, math, sys

src = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/rtiow-final-spheres.json"
out = sys.argv[2] if len(sys.argv) > 2 else "scenes/rtiow-final.json"
data = json.load(open(src))
cam = data["camera"]
aperture = 2 * cam["focus_distance"] * math.tan(math.radians(cam["defocus_angle_degrees"]) / 2)

def material(m):
    r = lambda v: [round(x, 6) for x in v]
    if m["type"] == "diffuse":
        return {"color": r(m["albedo"]), "ambient": 0.15, "diffuse": 0.85}
    if m["type"] == "metal":
        fuzz = round(min(1.0, m["fuzz"]), 6)
        mat = {"color": r(m["albedo"]), "ambient": 0.05, "diffuse": 0.1, "specular": 0.5, "shininess": 80, "reflective": 0.85}
        if fuzz > 0:
            mat["roughness"] = fuzz
        return mat
    return {"color": [1, 1, 1], "ambient": 0, "diffuse": 0, "specular": 0.8, "shininess": 300,
            "reflective": 1, "transparency": 1, "ior": m["ior"]}

scene = {
    "name": "rtiow-final",
    "description": "The final scene of Ray Tracing in One Weekend (486 spheres), the benchmark "
                   "geometry; made by scripts/make-rtiow-scene.py, which documents the material mapping.",
    "camera": {"position": cam["look_from"], "look_at": cam["look_at"], "up": cam["up"],
               "fov": cam["vfov_degrees"], "width": 640, "height": 360,
               "aperture": round(aperture, 6), "focus_distance": cam["focus_distance"]},
    "background": [0.5, 0.7, 1.0],
    "settings": {"max_depth": 5, "samples_per_pixel": 4},
    "lights": [{"name": "sun", "position": [40, 60, 20], "intensity": 1.0}],
    "objects": [{"type": "sphere", "name": f"sphere {i}", "center": s["center"], "radius": s["radius"],
                 "material": material(s["material"])} for i, s in enumerate(data["spheres"])],
}
lines = ["{"]
for k, v in scene.items():
    if k == "objects":
        lines.append('  "objects": [')
        lines.append(",\n".join("    " + json.dumps(o) for o in v))
        lines.append("  ]")
    else:
        lines.append(f"  {json.dumps(k)}: {json.dumps(v)},")
open(out, "w").write("\n".join(lines) + "\n}\n")
print(f"wrote {out}: {len(scene['objects'])} spheres")
