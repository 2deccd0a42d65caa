#!/usr/bin/env python3
"""Rays per second of rayscope and of Mitsuba 3 on the same 486 spheres (scenes/rtiow-final.json).

Run by scripts/compare-mitsuba.sh inside the virtual environment it makes (Python 3.11, the
`mitsuba` wheel from PyPI); see that script for the why and the how. Optional, outside CI.

What is compared:
- Mitsuba renders the scene's geometry and camera with its `direct` integrator, one emitter
  sample and no BSDF sample, lit only by a point light where the scene's "sun" is (no
  `constant` emitter for the sky: a miss costs nothing more, so the background does not
  change the ray count). Every sphere is a `sphere` shape with a `diffuse` BSDF of its colour;
  the materials do not matter for the timing. Its rays are width x height x spp x (1 + hit
  fraction): one camera ray per sample and one shadow ray per camera ray that hits.
- The hit fraction is counted by rayscope itself: `rayscope render --max-depth 0` traces the
  camera rays and one shadow ray per hit (one light) and prints the total, so
  hit fraction = rays / (width x height x spp) - 1, at the same size and spp. A coarse estimate
  with Mitsuba's own `scene.ray_intersect` on its sensor's rays is printed as a cross-check.
- rayscope is timed with its own `rayscope bench --accel bvh,wide` (Mrays/s, 1 thread and all
  threads, median of --runs) twice per round: on the scene as it is (Whitted, max_depth 5:
  camera, shadow, reflected and refracted rays) and on a copy with max_depth 0 (camera rays and
  one shadow ray per hit: the same rays as Mitsuba's direct integrator traces).
- Each Mitsuba variant (scalar_rgb, and llvm_ad_rgb when Dr.Jit finds libLLVM) is timed on one
  thread and on all threads (`dr.set_thread_count`, set in a fresh process before anything
  runs: resizing the pool after a render hung once), one warm-up render, then --runs timed
  renders, each `mi.render(scene, spp=...)` with `dr.eval` and `dr.sync_thread` inside the
  timing. The process's CPU time over wall time is printed per measurement: near 1 on "all
  threads" means the cores were busy with other work. Scene loading (Embree's build) is not timed; for llvm_ad_rgb the tracing of the
  Python program into a kernel is, as it is part of every `mi.render` call.
- Rounds (--rounds) alternate rayscope and Mitsuba so that both see the same load; the table
  gives the median over rounds (rayscope: of its per-round medians; Mitsuba: of all timed runs).
"""
import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import drjit as dr
import mitsuba as mi

REPO = Path(__file__).resolve().parent.parent


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scene", default=str(REPO / "scenes/rtiow-final.json"))
    p.add_argument("--width", type=int, default=1024)
    p.add_argument("--height", type=int, default=576)
    p.add_argument("--runs", type=int, default=3, help="timed runs per measurement (median)")
    p.add_argument("--rounds", type=int, default=2, help="rayscope/Mitsuba rounds, alternated")
    p.add_argument("--spp", type=int, default=None, help="samples per pixel (default: the scene's)")
    p.add_argument("--variants", default="scalar_rgb,llvm_ad_rgb")
    p.add_argument("--image", default="/tmp/mitsuba-rtiow.png", help="Mitsuba's render, as PNG")
    p.add_argument("--rayscope", default=os.environ.get("RAYSCOPE", str(REPO / "target/release/rayscope")))
    p.add_argument("--timeout", type=float, default=600, help="seconds for one Mitsuba measurement")
    # Internal: one Mitsuba measurement in this process (VARIANT THREADS; THREADS 0: the default).
    p.add_argument("--measure", nargs=2, metavar=("VARIANT", "THREADS"), help=argparse.SUPPRESS)
    return p.parse_args()


def load_dict(js, width, height, spp):
    """The Mitsuba scene dictionary of a rayscope scene (spheres and point lights only)."""
    cam = js["camera"]
    T = mi.ScalarTransform4f
    aperture = float(cam.get("aperture", 0.0))
    sensor = {
        "type": "thinlens" if aperture > 0 else "perspective",
        "fov": float(cam["fov"]),
        "fov_axis": "y",  # rayscope's fov is vertical
        "to_world": T().look_at(origin=cam["position"], target=cam["look_at"], up=cam["up"]),
        "sampler": {"type": "independent", "sample_count": spp},
        "film": {"type": "hdrfilm", "width": width, "height": height,
                 "rfilter": {"type": "box"}, "pixel_format": "rgb"},
    }
    if aperture > 0:
        # rayscope's aperture is the lens diameter; its focus distance is along the view axis,
        # as Mitsuba's is.
        sensor["aperture_radius"] = aperture / 2
        look = [b - a for a, b in zip(cam["position"], cam["look_at"])]
        sensor["focus_distance"] = float(cam.get("focus_distance", sum(x * x for x in look) ** 0.5))
    scene = {"type": "scene",
             "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
             "sensor": sensor}
    for i, light in enumerate(js.get("lights", [])):
        if "position" not in light or light.get("type", "point") != "point":
            sys.exit(f"compare-mitsuba: light {i} is not a point light; only point lights are mapped")
        # rayscope's point light does not fall off with distance, Mitsuba's does (1/r^2): scale
        # the intensity by the squared distance to the look-at point so the image is as bright.
        d2 = sum((p - q) ** 2 for p, q in zip(light["position"], cam["look_at"]))
        value = light.get("intensity", 1.0)
        value = [v * d2 for v in value] if isinstance(value, list) else value * d2
        scene[f"light_{i}"] = {"type": "point", "position": light["position"],
                               "intensity": {"type": "rgb", "value": value}}
    for i, obj in enumerate(js["objects"]):
        if obj.get("type") != "sphere":
            sys.exit(f"compare-mitsuba: object {i} is a {obj.get('type')}; only spheres are mapped")
        color = obj.get("material", {}).get("color", [0.8, 0.8, 0.8])
        scene[f"sphere_{i}"] = {"type": "sphere", "center": obj["center"], "radius": float(obj["radius"]),
                                "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": color}}}
    return scene


def mitsuba_hit_fraction(scene, grid_w, grid_h, seed=1):
    """Fraction of the sensor's rays that hit a shape, on a coarse jittered grid (scalar variant)."""
    rng = random.Random(seed)
    sensor = scene.sensors()[0]
    hits = 0
    for j in range(grid_h):
        for i in range(grid_w):
            pos = mi.Point2f((i + rng.random()) / grid_w, (j + rng.random()) / grid_h)
            ray, _ = sensor.sample_ray(0.0, 0.5, pos, mi.Point2f(rng.random(), rng.random()))
            hits += bool(scene.ray_intersect(ray).is_valid())
    return hits / (grid_w * grid_h)


def render_once(scene, spp):
    img = mi.render(scene, spp=spp)
    dr.eval(img)
    dr.sync_thread()
    return img


def time_mitsuba(scene, spp, runs):
    """Wall-clock seconds of each timed render, and the process's CPU seconds over them all."""
    render_once(scene, spp)  # warm-up (and, for llvm, the kernel compilation)
    times = []
    cpu0 = time.process_time()
    for _ in range(runs):
        t0 = time.perf_counter()
        render_once(scene, spp)
        times.append(time.perf_counter() - t0)
    return times, time.process_time() - cpu0


def measure(a, variant, threads, spp):
    """Worker: the thread count is set before anything runs (resizing Dr.Jit's pool after a
    render once hung here), then the scene is loaded, rendered once untimed and --runs times
    timed. Prints the times as JSON on its last line."""
    mi.set_variant(variant)
    mi.set_log_level(mi.LogLevel.Warn)
    if threads:
        dr.set_thread_count(threads)
    js = json.loads(Path(a.scene).read_text())
    scene = mi.load_dict(load_dict(js, a.width, a.height, spp))
    times, cpu = time_mitsuba(scene, spp, a.runs)
    print(json.dumps({"times": times, "cpu": cpu}), flush=True)


def measure_in_subprocess(a, variant, threads, spp):
    """One Mitsuba measurement in a fresh process, with a timeout and one retry on a hang."""
    cmd = [sys.executable, __file__, "--scene", a.scene, "--width", str(a.width), "--height", str(a.height),
           "--runs", str(a.runs), "--spp", str(spp), "--measure", variant, str(threads or 0)]
    for attempt in (1, 2):
        try:
            out = subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=a.timeout)
            return json.loads(out.stdout.strip().splitlines()[-1])
        except subprocess.TimeoutExpired:
            print(f"mitsuba {variant}, {threads} thread(s): no answer in {a.timeout:.0f} s "
                  f"(attempt {attempt}); killed", flush=True)
        except subprocess.CalledProcessError as e:
            sys.exit(f"compare-mitsuba: {' '.join(cmd)} failed:\n{e.stdout}{e.stderr}")
    sys.exit(f"compare-mitsuba: mitsuba {variant} on {threads} thread(s) hung twice")


def rayscope_bench(binary, scene_path, width, height, runs):
    """Runs `rayscope bench --accel bvh,wide`; returns {accel: {threads: Mrays/s}} and its table."""
    cmd = [binary, "bench", str(scene_path), "--accel", "bvh,wide", "--width", str(width),
           "--height", str(height), "--runs", str(runs)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    header, result = None, {}
    for line in out.splitlines():
        if not line.startswith("|"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = cells
            continue
        if set(cells[0]) <= set("-:"):
            continue
        row = dict(zip(header, cells))
        per = {}
        for name, value in row.items():
            if name.startswith("Mrays/s, "):
                n = name.split(", ")[1].split()[0]
                per[int(n)] = float(value)
        result[row["accel"]] = per
    if "wide" not in result:
        sys.exit(f"compare-mitsuba: no 'wide' row in the output of {' '.join(cmd)}:\n{out}")
    return result, out


def rayscope_rays(binary, scene_path, width, height, spp):
    """rayscope's ray count at max depth 0 (camera rays + one shadow ray per hit per light)."""
    with tempfile.TemporaryDirectory() as d:
        cmd = [binary, "render", str(scene_path), "-o", str(Path(d) / "r.png"), "--width", str(width),
               "--height", str(height), "--max-depth", "0", "--spp", str(spp)]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    text = out.stdout + out.stderr
    # "... in 0.37 s (1081272 rays, 2.95 Mrays/s)"
    try:
        return int(text.split("(")[-1].split(" rays")[0])
    except ValueError:
        sys.exit(f"compare-mitsuba: cannot read the ray count in: {text}")


def main():
    a = parse_args()
    js = json.loads(Path(a.scene).read_text())
    spp = a.spp or js.get("settings", {}).get("samples_per_pixel", 1)
    if a.measure:
        return measure(a, a.measure[0], int(a.measure[1]), spp)
    W, H = a.width, a.height
    ncpu = os.cpu_count() or 1
    thread_counts = [1] if ncpu == 1 else [1, ncpu]
    if not os.access(a.rayscope, os.X_OK):
        sys.exit(f"compare-mitsuba: no rayscope binary at {a.rayscope} (set RAYSCOPE, or cargo build --release)")
    if len(js.get("lights", [])) != 1:
        print("note: the hit fraction from rayscope's count assumes one light", file=sys.stderr)

    print(f"mitsuba {mi.__version__}, drjit {dr.__version__}, python {sys.version.split()[0]}; "
          f"{W}x{H}, {spp} spp, {a.runs} runs x {a.rounds} rounds, {ncpu} cores")

    # The scene at max depth 0 for rayscope: the same rays as Mitsuba's direct integrator.
    tmp = tempfile.TemporaryDirectory()
    depth0 = Path(tmp.name) / "rtiow-final-depth0.json"
    js0 = json.loads(json.dumps(js))
    js0.setdefault("settings", {})["max_depth"] = 0
    js0["name"] = js.get("name", "scene") + "-depth0"
    depth0.write_text(json.dumps(js0))

    # The hit fraction, counted by rayscope at this size and spp.
    primary = W * H * spp
    rays0 = rayscope_rays(a.rayscope, a.scene, W, H, spp)
    hit = rays0 / primary - 1
    mitsuba_rays = primary * (1 + hit)
    print(f"hit fraction {hit:.4f} (rayscope --max-depth 0: {rays0} rays for {primary} camera rays); "
          f"Mitsuba rays per render {mitsuba_rays:.0f}")

    # Which variants can run.
    variants = []
    for v in [s for s in a.variants.split(",") if s]:
        if v not in mi.variants():
            print(f"skipping {v}: not in this Mitsuba build ({', '.join(mi.variants())})")
            continue
        try:
            mi.set_variant(v)
            if v.startswith("llvm") and not dr.has_backend(dr.JitBackend.LLVM):
                raise RuntimeError("Dr.Jit's LLVM backend is not available")
        except Exception as e:  # noqa: BLE001 - a missing libLLVM shows up in many ways
            print(f"skipping {v}: {e} (it needs libLLVM: Debian's libllvm19, and DRJIT_LIBLLVM_PATH "
                  f"pointing at libLLVM-19.so; now {os.environ.get('DRJIT_LIBLLVM_PATH', 'unset')})")
            continue
        variants.append(v)
    mi.set_log_level(mi.LogLevel.Warn)
    if not variants:
        sys.exit("compare-mitsuba: no Mitsuba variant to run")
    can_set_threads = hasattr(dr, "set_thread_count")
    if not can_set_threads:
        print("note: this Dr.Jit has no set_thread_count; Mitsuba runs on its default thread count only")
        thread_counts = [dr.thread_count() if hasattr(dr, "thread_count") else ncpu]

    # Cross-check the hit fraction with Mitsuba's own sensor rays, and write its image.
    mi.set_variant("scalar_rgb" if "scalar_rgb" in mi.variants() else variants[0])
    scene = mi.load_dict(load_dict(js, W, H, spp))
    if mi.variant().startswith("scalar"):
        gw, gh = 160, max(1, round(160 * H / W))
        est = mitsuba_hit_fraction(scene, gw, gh)
        print(f"cross-check: Mitsuba's ray_intersect on a {gw}x{gh} jittered grid: hit fraction {est:.4f}")
    img = render_once(scene, spp)
    mi.util.write_bitmap(a.image, img)
    print(f"wrote Mitsuba's {mi.variant()} render to {a.image}")

    rs = {"depth 5": [], "depth 0": []}  # per round: {accel: {threads: Mrays/s}}
    mt = {(v, t): [] for v in variants for t in thread_counts}  # seconds per timed render
    for r in range(a.rounds):
        for key, path in (("depth 5", a.scene), ("depth 0", depth0)):
            res, _ = rayscope_bench(a.rayscope, path, W, H, a.runs)
            rs[key].append(res)
            print(f"round {r + 1}: rayscope {key}: " + ", ".join(
                f"{acc} {res[acc][t]:.2f} ({t} thr)" for acc in res for t in sorted(res[acc])) + " Mrays/s",
                flush=True)
        for v in variants:
            for t in thread_counts:
                res = measure_in_subprocess(a, v, t if can_set_threads else None, spp)
                times = res["times"]
                mt[(v, t)] += times
                print(f"round {r + 1}: mitsuba {v}, {t} thread(s): "
                      + ", ".join(f"{x:.3f}" for x in times)
                      + f" s -> {mitsuba_rays / statistics.median(times) / 1e6:.2f} Mrays/s"
                      + f" (CPU/wall {res['cpu'] / sum(times):.2f})", flush=True)

    def rs_med(key, acc, t):
        vals = [res[acc][t] for res in rs[key] if t in res.get(acc, {})]
        return statistics.median(vals) if vals else None

    rs_threads = sorted({t for res in rs["depth 5"] for acc in res for t in res[acc]})
    print()
    print(f"rays/s on the 486 spheres, {W}x{H}, {spp} spp; medians ({a.runs} runs x {a.rounds} rounds)")
    print()
    print("| renderer | what | threads | Mrays/s | rayscope wide (depth 0) / this | rayscope wide (depth 5) / this |")
    print("|---|---|---:|---:|---:|---:|")
    for key, what in (("depth 5", "Whitted, max_depth 5"), ("depth 0", "max_depth 0: camera + shadow rays")):
        for acc in ("bvh", "wide"):
            for t in rs_threads:
                m = rs_med(key, acc, t)
                if m is None:
                    continue
                r0, r5 = rs_med("depth 0", "wide", t), rs_med("depth 5", "wide", t)
                print(f"| rayscope {acc} | {what} | {t} | {m:.2f} | {r0 / m:.2f}x | {r5 / m:.2f}x |")
    for (v, t), times in mt.items():
        m = mitsuba_rays / statistics.median(times) / 1e6
        t_rs = t if t in rs_threads else max(rs_threads)
        r0, r5 = rs_med("depth 0", "wide", t_rs), rs_med("depth 5", "wide", t_rs)
        print(f"| Mitsuba {mi.__version__} {v} | direct, 1 emitter sample, 0 BSDF samples | {t} | {m:.2f} "
              f"| {r0 / m:.2f}x | {r5 / m:.2f}x |")
    print()
    print(f"Mitsuba's rays: {W}x{H}x{spp}x(1 + {hit:.4f}) = {mitsuba_rays:.0f} per render (hit fraction from "
          f"rayscope --max-depth 0). rayscope's rays are its own count. A ratio compares rayscope's wide "
          f"hierarchy on the same number of threads. This machine has {ncpu} cores, maybe shared with other "
          f"work: see Mitsuba's CPU/wall above for how many it got.")
    tmp.cleanup()


if __name__ == "__main__":
    main()
