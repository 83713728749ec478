#!/usr/bin/python3
"""Convergence of the radiosity solvers and form-factor methods on the Cornell box.

Runs `penumbra radiosity` on scenes/cornell-box.json and writes, under --out:
  *_solvers.csv / .png        residual against iteration for jacobi, gauss-seidel, southwell
  *_form_factors.csv / .png   error against element count and against seconds for
                              hemicube, raycast and analytic form factors
The error is the relative L2 difference, area-weighted over the scene's patches (walls,
block faces, light), of each patch's area-mean radiosity B from a fine reference solution:
analytic form factors, Gauss-Seidel to 1e-9, at the finest element area (--reference-area).
Patch means compare meshes of different element counts; the element-level detail is not scored.

  tools/studies/radiosity_convergence.py --penumbra build/tools/penumbra            # under a minute on 2 cores
  tools/studies/radiosity_convergence.py --penumbra build/tools/penumbra --quick    # a few seconds

Needs Debian's python3-matplotlib (which brings numpy); run it with /usr/bin/python3.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import tempfile
import time


def run(penumbra, scene, workdir, tag, args):
    stats = os.path.join(workdir, tag + ".json")
    patches = os.path.join(workdir, tag + "_patches.csv")
    report = os.path.join(workdir, tag + "_report.csv")
    cmd = [penumbra, "radiosity", scene, "-q", "--stats", stats, "--patches", patches, "--report", report] + args
    start = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - start
    with open(stats) as f:
        figures = json.load(f)
    with open(report) as f:
        rows = list(csv.DictReader(f))
    return figures, read_patch_means(patches), rows, wall


def read_patch_means(path):
    """Per patch: (area, area-mean B as (r, g, b))."""
    sums = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            a = float(row["area"])
            b = [float(row["b_r"]), float(row["b_g"]), float(row["b_b"])]
            s = sums.setdefault(int(row["patch"]), [0.0, [0.0, 0.0, 0.0]])
            s[0] += a
            for c in range(3):
                s[1][c] += a * b[c]
    return {p: (a, [v / a for v in b]) for p, (a, b) in sums.items()}


def patch_error(means, reference):
    num = den = 0.0
    for p, (area, ref) in reference.items():
        b = means[p][1]
        num += area * sum((b[c] - ref[c]) ** 2 for c in range(3))
        den += area * sum(ref[c] ** 2 for c in range(3))
    return math.sqrt(num / den)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    parser.add_argument("--penumbra", default=os.path.join(root, "build", "tools", "penumbra"))
    parser.add_argument("--scene", default=os.path.join(root, "scenes", "cornell-box.json"))
    parser.add_argument("--quick", action="store_true", help="coarser meshes and reference")
    parser.add_argument("--reference-area", type=float, default=None, help="element area of the reference (default 1250, quick 2500)")
    parser.add_argument("--out", default=os.path.join(root, "bench", "radiosity_convergence"),
                        help="prefix of the .csv and .png files")
    args = parser.parse_args()

    try:  # the tables need nothing beyond the standard library; the figures need matplotlib
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        plt = None

    areas = [40000, 20000, 10000, 5000] if args.quick else [40000, 20000, 10000, 5000, 2500]
    reference_area = args.reference_area or (2500 if args.quick else 1250)
    solver_area = 10000 if args.quick else 5000
    methods = ["hemicube", "raycast", "analytic"]
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)

    with tempfile.TemporaryDirectory() as work:
        # Solvers: the same F (analytic), residual per iteration.
        solver_rows = []
        for solver in ["jacobi", "gauss-seidel", "southwell"]:
            iterations = "20000" if solver == "southwell" else "2000"
            _, _, report, _ = run(args.penumbra, args.scene, work, "solver_" + solver,
                                  ["--form-factors", "analytic", "--solver", solver, "--tolerance", "1e-10",
                                   "--max-iterations", iterations, "--max-element-area", str(solver_area)])
            for r in report:
                solver_rows.append({"solver": solver, "iteration": int(r["iteration"]), "residual": float(r["residual"]),
                                    "unshot": r["unshot"], "seconds": float(r["seconds"])})
            print(f"{solver}: {len(report)} iterations to residual {report[-1]['residual']}")

        _, reference, _, _ = run(args.penumbra, args.scene, work, "reference",
                                 ["--form-factors", "analytic", "--solver", "gauss-seidel", "--tolerance", "1e-9",
                                  "--max-element-area", str(reference_area)])
        ff_rows = []
        for method in methods:
            for area in areas:
                figures, means, _, wall = run(args.penumbra, args.scene, work, f"{method}_{area}",
                                              ["--form-factors", method, "--solver", "gauss-seidel", "--tolerance", "1e-8",
                                               "--max-element-area", str(area)])
                row = {"method": method, "max_element_area": area, "elements": figures["mesh"]["elements"],
                       "form_factor_seconds": figures["form_factors"]["seconds"],
                       "seconds": figures["mesh"]["seconds"] + figures["form_factors"]["seconds"]
                       + figures["solver"]["seconds"], "wall_seconds": wall, "error": patch_error(means, reference)}
                ff_rows.append(row)
                print(f"{method} area {area}: {row['elements']} elements, {row['seconds']:.2f} s, error {row['error']:.4f}")

    with open(args.out + "_solvers.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["solver", "iteration", "residual", "unshot", "seconds"])
        w.writeheader()
        w.writerows(solver_rows)
    with open(args.out + "_form_factors.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["method", "max_element_area", "elements", "form_factor_seconds", "seconds",
                                          "wall_seconds", "error"])
        w.writeheader()
        w.writerows(ff_rows)

    if plt is None:
        print("wrote", args.out + "_{solvers,form_factors}.csv; matplotlib is missing, so the .png figures were not redrawn")
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for solver in ["jacobi", "gauss-seidel", "southwell"]:
        rows = [r for r in solver_rows if r["solver"] == solver]
        ax.semilogy([r["iteration"] for r in rows], [r["residual"] for r in rows], label=solver)
    ax.set_xlabel("iteration (southwell: one shot per iteration)")
    ax.set_ylabel("relative residual ||B - E - rho F B|| / ||B||")
    ax.set_title(f"Cornell box, analytic F, max element area {solver_area}")
    ax.set_xscale("symlog", linthresh=10)
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out + "_solvers.png", dpi=120)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for method in methods:
        rows = [r for r in ff_rows if r["method"] == method]
        axes[0].loglog([r["elements"] for r in rows], [r["error"] for r in rows], "o-", label=method)
        axes[1].loglog([r["seconds"] for r in rows], [r["error"] for r in rows], "o-", label=method)
    axes[0].set_xlabel("elements")
    axes[1].set_xlabel("seconds (mesh + form factors + solve)")
    for a in axes:
        a.set_ylabel(f"patch-mean B error vs analytic at area {reference_area:g}")
        a.grid(True, which="both", alpha=0.3)
        a.legend()
    fig.tight_layout()
    fig.savefig(args.out + "_form_factors.png", dpi=120)
    print("wrote", args.out + "_{solvers,form_factors}.{csv,png}")


if __name__ == "__main__":
    main()
