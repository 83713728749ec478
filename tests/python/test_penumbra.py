"""The Python module against the CLI and the loader (ctest's "python" test).

PENUMBRA_CLI names the built CLI, PENUMBRA_SOURCE_DIR the repository; the
module comes from the build tree (PYTHONPATH)."""
import os
import struct
import subprocess
import threading

import numpy as np
import pytest

import penumbra

SOURCE = os.environ["PENUMBRA_SOURCE_DIR"]
CLI = os.environ["PENUMBRA_CLI"]
CORNELL = os.path.join(SOURCE, "scenes", "cornell-box.json")
SMALL = ["camera.resolution=[32,32]", "render.integrator=path", "render.spp=4", "render.seed=7"]


def read_pfm(path):
    """PFM as written by the CLI: bottom row first, little-endian floats."""
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        width, height = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return data.reshape(height, width, 3)[::-1]


def test_version():
    assert penumbra.__version__.count(".") == 2


def test_render_equals_cli_bit_for_bit(tmp_path):
    out = tmp_path / "cli.pfm"
    sets = [a for s in SMALL for a in ("--set", s)]
    subprocess.run([CLI, "render", CORNELL, *sets, "-q", "-o", str(out)], check=True)
    scene = penumbra.load_file(CORNELL, SMALL)
    result = penumbra.render(scene)
    image = result["image"]
    assert image.dtype == np.float32 and image.shape == (32, 32, 3)
    assert not result["partial"]
    np.testing.assert_array_equal(image, read_pfm(out))


def test_aovs():
    scene = penumbra.load_file(CORNELL, SMALL)
    result = penumbra.render(scene, aovs="albedo,depth")
    assert result["aovs"]["albedo"].shape == (32, 32, 3)
    assert result["aovs"]["depth"].shape == (32, 32, 1)


def test_radiosity_equals_cli(tmp_path):
    """The CLI's CSV files print doubles with 9 significant digits
    (docs/outputs.md): the module's arrays, printed so, are the same text."""
    import csv

    patches, report = tmp_path / "patches.csv", tmp_path / "report.csv"
    sets = ["--set", "radiosity.max_element_area=20000"]
    subprocess.run([CLI, "radiosity", CORNELL, *sets, "-q", "--patches", str(patches), "--report", str(report)],
                   check=True)
    scene = penumbra.load_file(CORNELL, ["radiosity.max_element_area=20000"])
    r = penumbra.radiosity(scene)
    rows = list(csv.DictReader(open(patches)))
    assert len(rows) == len(r["areas"])
    g = lambda x: f"{x:.9g}"
    for i, row in enumerate(rows):
        assert row["area"] == g(r["areas"][i])
        assert [row["cx"], row["cy"], row["cz"]] == [g(x) for x in r["centres"][i]]
        assert [row["nx"], row["ny"], row["nz"]] == [g(x) for x in r["normals"][i]]
        assert [row["b_r"], row["b_g"], row["b_b"]] == [g(x) for x in r["B"][i]]
    residuals = [row["residual"] for row in csv.DictReader(open(report))]
    assert residuals == [g(x) for x in r["residuals"]]
    assert r["converged"] and len(residuals) > 0


def test_form_factor_rows_and_balance():
    scene = penumbra.load_file(CORNELL, ["radiosity.max_element_area=20000"])
    r = penumbra.radiosity(scene, form_factors="analytic", tolerance=1e-9, max_iterations=10000, keep_form_factors=True)
    row = r["form_factor_row"](0)
    assert row.shape == (len(r["areas"]),) and 0 < row.sum() <= 1 + 1e-3
    emitted = np.array(r["emitted"])
    assert np.all(np.abs(emitted - np.array(r["absorbed"]) - np.array(r["escaped"])) <= 1e-3 * emitted)
    with pytest.raises(ValueError, match="there are"):
        r["form_factor_row"](len(r["areas"]))


def cornell_from_numpy():
    """The Cornell box of scenes/cornell-box.json, built from numpy arrays."""
    import json

    doc = json.load(open(CORNELL))
    b = penumbra.SceneBuilder()
    c = doc["camera"]
    b.camera(c["eye"], c["look_at"], c["up"], c["fov_y"], *c["resolution"])
    for key, value in doc["render"].items():
        b.set("render." + key, json.dumps(value))
    for key, value in doc["radiosity"].items():
        b.set("radiosity." + key, json.dumps(value))
    for name, m in doc["materials"].items():
        b.material(name, m["diffuse"], m.get("emission", [0, 0, 0]))

    def leaves(objects, material=None):
        for o in objects:
            if o["type"] == "group":
                yield from leaves(o["children"], o.get("material", material))
            else:
                yield o, o.get("material", material)

    for o, material in leaves(doc["objects"]):
        b.polygon(o["name"], material, np.array(o["vertices"], dtype=np.float64))
    return b


def test_numpy_scene_equals_json_scene():
    from_json = penumbra.render(penumbra.load_file(CORNELL, SMALL))["image"]
    b = cornell_from_numpy()
    for s in SMALL:
        key, value = s.split("=", 1)
        b.set(key, value)
    from_numpy = penumbra.render(b.build())["image"]
    np.testing.assert_array_equal(from_numpy, from_json)


def test_mesh_from_arrays():
    b = penumbra.SceneBuilder()
    b.camera([0, 0, -3], [0, 0, 0], [0, 1, 0], 40, 16, 16).material("white", [0.8, 0.8, 0.8])
    b.mesh("tri", "white", np.array([[-1, -1, 0], [0, 1, 0], [1, -1, 0]], dtype=np.float32),
           np.array([0, 1, 2], dtype=np.uint32))
    b.point_light("lamp", [0, 0, -2], [5, 5, 5])
    image = penumbra.render(b.build(), integrator="raycast", spp=1)["image"]
    assert image[8, 8].sum() > 0 and image[0, 0].sum() == 0
    b.mesh("bad", "white", np.zeros((3, 3), dtype=np.float32), np.array([0, 1, 5], dtype=np.uint32))
    with pytest.raises(ValueError, match="out of range"):
        b.build()


def test_bad_scene_raises_the_loaders_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "penumbra/1", "camera": {"fov_y": "wide"}}\n')
    cli = subprocess.run([CLI, "info", str(bad)], capture_output=True, text=True)
    assert cli.returncode != 0
    with pytest.raises(ValueError) as e:
        penumbra.load_file(str(bad))
    assert str(e.value).startswith(str(bad) + ":1:")
    assert str(e.value) in cli.stderr


def test_cancellation():
    scene = penumbra.load_file(CORNELL, ["camera.resolution=[256,256]", "render.integrator=path", "render.spp=1024"])
    token = penumbra.CancelToken()
    threading.Timer(0.3, token.cancel).start()
    result = penumbra.render(scene, cancel=token)
    assert result["partial"] and result["samples"] < 1024


def test_ctrl_c_cancels():
    """SIGINT during a render raises KeyboardInterrupt soon, not after the render."""
    import signal
    import sys
    import time

    code = (
        "import penumbra, sys\n"
        f"s = penumbra.load_file({CORNELL!r}, ['camera.resolution=[256,256]', 'render.integrator=path', 'render.spp=4096'])\n"
        "print('ready', flush=True)\n"
        "try:\n"
        "    penumbra.render(s)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=os.environ)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    start = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert "interrupted" in out
    assert time.monotonic() - start < 10


def test_cuda_device_equals_cli(tmp_path, monkeypatch):
    """device="cuda" runs the CLI's --device cuda renderer; its host backend
    (PENUMBRA_GPU_BACKEND=host) runs the same stages without a GPU."""
    monkeypatch.setenv("PENUMBRA_GPU_BACKEND", "host")
    sets = ["camera.resolution=[16,16]", "render.integrator=whitted", "render.spp=2"]
    out = tmp_path / "gpu.pfm"
    subprocess.run([CLI, "render", CORNELL, *[a for s in sets for a in ("--set", s)], "--device", "cuda", "-q", "-o",
                    str(out)], check=True)
    image = penumbra.render(penumbra.load_file(CORNELL, sets), device="cuda")["image"]
    np.testing.assert_array_equal(image, read_pfm(out))


def test_csg_from_json_object():
    b = penumbra.SceneBuilder()
    b.camera([0, 0, -4], [0, 0, 0], [0, 1, 0], 40, 24, 24).material("white", [0.8, 0.8, 0.8])
    b.object_json('{"type": "csg", "op": "difference", "material": "white", "children": ['
                  '{"type": "sphere", "radius": 1}, {"type": "box", "min": [-0.5, -0.5, -2], "max": [0.5, 0.5, 2]}]}')
    b.point_light("lamp", [0, 0, -3], [10, 10, 10])
    image = penumbra.render(b.build(), integrator="raycast", spp=1)["image"]
    # The box drills a square hole through the sphere's middle: the centre sees through it.
    assert image[12, 12].sum() == 0 and image[12, 5].sum() > 0


def test_cuda_progress_cancel_time_limit_and_aovs(monkeypatch):
    """device="cuda" (its host backend here) reports progress up to 1,
    stops at a cancellation or a time limit with the samples done, and
    makes the AOV layers."""
    monkeypatch.setenv("PENUMBRA_GPU_BACKEND", "host")
    scene = penumbra.load_file(CORNELL, ["camera.resolution=[16,16]", "render.integrator=raycast", "render.spp=16"])
    fractions = []
    result = penumbra.render(scene, device="cuda", aovs="albedo,depth,variance", progress=fractions.append)
    assert not result["partial"] and result["samples"] == 16
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert result["aovs"]["albedo"].shape == (16, 16, 3)
    assert result["aovs"]["depth"].shape == (16, 16, 1)
    assert result["aovs"]["variance"].shape == (16, 16, 3)

    token = penumbra.CancelToken()

    def cancel_after_two_passes(fraction):
        if fraction >= 2 / 16:
            token.cancel()

    stopped = penumbra.render(scene, device="cuda", cancel=token, progress=cancel_after_two_passes)
    assert stopped["partial"] and stopped["samples"] == 2

    big = penumbra.load_file(CORNELL, ["camera.resolution=[16,16]", "render.integrator=raycast", "render.spp=1048576"])
    limited = penumbra.render(big, device="cuda", time_limit=0.3)
    assert limited["partial"] and 0 < limited["samples"] < 1048576


def test_progress_callback_exception_stops_the_render(monkeypatch):
    monkeypatch.setenv("PENUMBRA_GPU_BACKEND", "host")
    scene = penumbra.load_file(CORNELL, ["camera.resolution=[64,64]", "render.integrator=raycast", "render.spp=4096"])

    def fail(fraction):
        raise RuntimeError("stop here")

    for device in ("cpu", "cuda"):
        with pytest.raises(RuntimeError, match="stop here"):
            penumbra.render(scene, device=device, progress=fail)


def test_ctrl_c_cancels_a_cuda_render():
    """SIGINT during a device="cuda" render (host backend) raises KeyboardInterrupt soon."""
    import signal
    import sys
    import time

    code = (
        "import penumbra, sys\n"
        f"s = penumbra.load_file({CORNELL!r}, ['camera.resolution=[64,64]', 'render.integrator=whitted', 'render.spp=1048576'])\n"
        "print('ready', flush=True)\n"
        "try:\n"
        "    penumbra.render(s, device='cuda')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
    )
    env = dict(os.environ, PENUMBRA_GPU_BACKEND="host")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(0.5)
        start = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=60)
        assert "interrupted" in out
        assert time.monotonic() - start < 10
    finally:
        p.kill()  # a render that did not stop would otherwise outlive the test
        p.wait()
