#!/usr/bin/python3
"""Convergence of the radiosity solvers and form-factor methods on the Cornell box.

Solves scenes/cornell-box.json through the Python module `penumbra` of the build tree
--build (BUILD/python; docs/embedding.md) and writes, under --out:
  *_solvers.csv / .png        residual against iteration for jacobi, gauss-seidel, southwell
  *_form_factors.csv / .png   error against element count and against seconds for
                              hemicube, raycast and analytic form factors
The error is the relative L2 difference, area-weighted over the scene's patches (walls,
block faces, light), of each patch's area-mean radiosity B from a fine reference solution:
analytic form factors, Gauss-Seidel to 1e-9, at the finest element area (--reference-area).
Patch means compare meshes of different element counts; the element-level detail is not scored.

  tools/studies/radiosity_convergence.py --build build            # under a minute on 2 cores
  tools/studies/radiosity_convergence.py --build build --quick    # a few seconds

Needs Debian's python3-matplotlib (which brings numpy); run it with /usr/bin/python3.
"""
import argparse
import csv
import json
import math
import os
import sys
import time


def run(penumbra, scene, **options):
    """The solve's figures, per-patch means and iteration history, and its wall time."""
    start = time.monotonic()
    r = penumbra.radiosity(scene, **options)
    wall = time.monotonic() - start
    history = [{"iteration": int(i), "residual": float(res), "unshot": "" if math.isnan(u) else f"{u:.9g}",
                "seconds": float(sec)}
               for i, res, u, sec in zip(r["iteration_numbers"], r["residuals"], r["unshot"], r["iteration_seconds"])]
    return json.loads(r["stats"]), patch_means(r), history, wall


def patch_means(r):
    """Per patch: (area, area-mean B as (r, g, b))."""
    sums = {}
    for p, a, b in zip(r["patches"], r["areas"], r["B"]):
        s = sums.setdefault(int(p), [0.0, [0.0, 0.0, 0.0]])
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
    parser.add_argument("--build", default=os.path.join(root, "build"), help="the build tree whose python/ holds the module")
    parser.add_argument("--penumbra", help="the CLI of a build tree: its build tree is --build (the older form)")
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

    build = os.path.dirname(os.path.dirname(os.path.abspath(args.penumbra))) if args.penumbra else args.build
    sys.path.insert(0, os.path.join(build, "python"))
    import penumbra

    scene = penumbra.load_file(args.scene)
    # Solvers: the same F (analytic), residual per iteration.
    solver_rows = []
    for solver in ["jacobi", "gauss-seidel", "southwell"]:
        iterations = 20000 if solver == "southwell" else 2000
        _, _, report, _ = run(penumbra, scene, form_factors="analytic", solver=solver, tolerance=1e-10,
                              max_iterations=iterations, max_element_area=solver_area)
        solver_rows += [{"solver": solver, **r} for r in report]
        print(f"{solver}: {len(report)} iterations to residual {report[-1]['residual']:.9g}")

    _, reference, _, _ = run(penumbra, scene, form_factors="analytic", solver="gauss-seidel", tolerance=1e-9,
                             max_element_area=reference_area)
    ff_rows = []
    for method in methods:
        for area in areas:
            figures, means, _, wall = run(penumbra, scene, form_factors=method, solver="gauss-seidel", tolerance=1e-8,
                                          max_element_area=area)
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
