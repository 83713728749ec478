#!/usr/bin/python3
"""The speed/accuracy trade of the Whitted tracer and the path tracer, measured.

Renders scenes/cornell-glass.json with the Whitted integrator over max-depth
1..16 and several min-weight values, and with the path tracer over spp
1..1024, and measures each image's error against a high-spp path-traced
reference rendered in the same run. Writes a CSV table, a markdown table and a
PNG plot (render time against RMSE and relative L2).

  tools/studies/speed_accuracy.py --build build           # 512x512, some 25 minutes on 2 cores
  tools/studies/speed_accuracy.py --build build --quick   # 128x128, about a minute on 2 cores
  tools/studies/speed_accuracy.py --build build --size 256 --reference-spp 2048 \
      --out bench/speed_accuracy_256   # every setting of the full study at 256x256, some 10 minutes on 2 cores

It renders through the Python module `penumbra` of the build tree --build
(BUILD/python; docs/embedding.md). Needs Debian's python3-matplotlib
(tools/install-deps.sh installs it), which brings numpy; run it with
/usr/bin/python3 (the shebang) where another python3 comes first on PATH.
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np


def errors(image, reference):
    diff = image - reference
    rmse = math.sqrt(float(np.mean(diff * diff)))
    rel = math.sqrt(float(np.sum(diff * diff)) / float(np.sum(reference * reference)))
    return rmse, rel


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    parser.add_argument("--build", default=os.path.join(root, "build"), help="the build tree whose python/ holds the module")
    parser.add_argument("--penumbra", help="the CLI of a build tree: its build tree is --build (the older form)")
    parser.add_argument("--scene", default=os.path.join(root, "scenes", "cornell-glass.json"))
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="128x128, fewer settings, a 1024-spp reference")
    parser.add_argument("--reference-spp", type=int, default=None)
    parser.add_argument("--size", type=int, default=None,
                        help="image side in pixels (default 512, or 128 with --quick); the full settings otherwise")
    parser.add_argument("--out", default=os.path.join(root, "bench", "speed_accuracy"),
                        help="prefix of the .csv, .md and .png written")
    args = parser.parse_args()

    size = args.size or (128 if args.quick else 512)
    depths = [1, 2, 4, 8, 16] if args.quick else list(range(1, 17))
    weights = [0.0, 0.01, 0.1] if args.quick else [0.0, 0.001, 0.01, 0.05, 0.1]
    spps = [1, 4, 16, 64] if args.quick else [1, 4, 16, 64, 256, 1024]
    reference_spp = args.reference_spp or (1024 if args.quick else 8192)

    build = os.path.dirname(os.path.dirname(os.path.abspath(args.penumbra))) if args.penumbra else args.build
    sys.path.insert(0, os.path.join(build, "python"))
    import penumbra

    scene = penumbra.load_file(args.scene, [f"camera.resolution=[{size},{size}]"])

    def run(integrator, spp, max_depth, seed=-1, min_weight=None):
        sets = [] if min_weight is None else [f"render.min_weight={min_weight}"]
        s = penumbra.load_file(args.scene, [f"camera.resolution=[{size},{size}]", *sets]) if sets else scene
        result = penumbra.render(s, integrator=integrator, spp=spp, max_depth=max_depth, seed=seed,
                                 threads=args.threads)
        return result["image"].astype(np.float64), json.loads(result["stats"])

    print(f"reference: path, {reference_spp} spp, {size}x{size}", file=sys.stderr)
    reference, ref_stats = run("path", reference_spp, 64, seed=7)
    rows = []
    for w in weights:
        for d in depths:
            image, stats = run("whitted", 16, d, min_weight=w)
            rmse, rel = errors(image, reference)
            rows.append({"integrator": "whitted", "max_depth": d, "min_weight": w, "spp": 16,
                         "seconds": stats["render"]["seconds"], "rays": stats["rays"]["total"],
                         "rmse": rmse, "rel_l2": rel})
            print(rows[-1], file=sys.stderr)
    for s in spps:
        image, stats = run("path", s, 64)
        rmse, rel = errors(image, reference)
        rows.append({"integrator": "path", "max_depth": 64, "min_weight": 0.0, "spp": s,
                     "seconds": stats["render"]["seconds"], "rays": stats["rays"]["total"], "rmse": rmse,
                     "rel_l2": rel})
        print(rows[-1], file=sys.stderr)

    keys = ["integrator", "max_depth", "min_weight", "spp", "seconds", "rays", "rmse", "rel_l2"]
    with open(args.out + ".csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)
    with open(args.out + ".md", "w") as f:
        f.write(f"cornell-glass {size}x{size}, {args.threads} threads; reference: path tracer, {reference_spp} spp "
                f"({ref_stats['render']['seconds']:.1f} s). Whitted at 16 spp.\n\n")
        f.write("| integrator | max depth | min weight | spp | seconds | Mrays | RMSE | relative L2 |\n")
        f.write("|---|---:|---:|---:|---:|---:|---:|---:|\n")
        for r in rows:
            f.write(f"| {r['integrator']} | {r['max_depth']} | {r['min_weight']} | {r['spp']} | {r['seconds']:.3f} | "
                    f"{r['rays'] / 1e6:.2f} | {r['rmse']:.4f} | {r['rel_l2']:.4f} |\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, metric, label in ((axes[0], "rmse", "RMSE"), (axes[1], "rel_l2", "relative L2")):
        for w in weights:
            pts = [r for r in rows if r["integrator"] == "whitted" and r["min_weight"] == w]
            ax.plot([r["seconds"] for r in pts], [r[metric] for r in pts], "o-", label=f"whitted, min-weight {w}")
        pts = [r for r in rows if r["integrator"] == "path"]
        ax.plot([r["seconds"] for r in pts], [r[metric] for r in pts], "s-k", label="path, spp 1..")
        for r in pts:
            ax.annotate(str(r["spp"]), (r["seconds"], r[metric]), fontsize=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("render seconds")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"cornell-glass {size}x{size}: time against error (reference: path, {reference_spp} spp)")
    fig.tight_layout()
    fig.savefig(args.out + ".png", dpi=110)
    print(f"wrote {args.out}.csv, .md, .png", file=sys.stderr)


if __name__ == "__main__":
    main()
