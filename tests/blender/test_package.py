"""`make package`: build this platform's extension zips (one per Python), check what they hold, install
each into an isolated Blender (bpy) user directory, render a tiny scene with the installed engine, and
run a compiled kernel on numba and llvmlite imported from the zip's own wheels.

- cp313 installs into the test venv's bpy (5.3), cp311 into bpy 4.2 (.venv-bpy42, bootstrapped like
  tests/blender/test_compat_bpy42.py); each Blender must first refuse the other zip (cp311's
  blender_version_max is 5.1.0, cp313's blender_version_min 5.1.0).

Skips only when the wheels cannot be downloaded (no network) and none are cached under build/wheels/.
"""
import json
import os
import platform
import subprocess
import sys
import textwrap
import tomllib
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXIT_NO_NETWORK = 3  # tools/package.py: required wheels not downloadable, nothing cached
PYTHONS = {"3.11": ("4.2.0", "5.1.0"), "3.13": ("5.1.0", None)}   # Python -> Blender [min, max)
BUNDLED_WHEELS = ("numba", "llvmlite", "embreex", "openexr")
ZIP_TOP_LEVEL = {"__init__.py", "blender_manifest.toml", "README.md", "addon", "core", "wheels"}

# Runs in a fresh Python with BLENDER_USER_RESOURCES pointing at a temporary dir.
INSTALL_AND_RENDER = textwrap.dedent(r"""
    import importlib.machinery, importlib.metadata, json, os, sys

    zip_path, exr_path, result_path = sys.argv[1:4]
    refused_zip = sys.argv[4] if len(sys.argv) > 4 else None
    user_dir = os.environ["BLENDER_USER_RESOURCES"]
    BUNDLED = ("embreex", "OpenEXR", "Imath", "numba", "llvmlite")
    BUNDLED_DISTRIBUTIONS = ("embreex", "openexr", "numba", "llvmlite")
    result = {}


    class OnlyBundledWheels:
        # The test's own Python has these installed too, and Blender appends the extensions'
        # site-packages after it while installing: import the bundled modules, and look up their
        # distributions' metadata (embree.py finds libembree4 through it), only in the wheels
        # Blender unpacked under BLENDER_USER_RESOURCES, as a Blender without them would.
        @staticmethod
        def _dirs():
            return [p for p in sys.path if p.startswith(user_dir)]

        @classmethod
        def find_spec(cls, name, path=None, target=None):
            if name.partition(".")[0] not in BUNDLED or "." in name:
                return None
            spec = importlib.machinery.PathFinder.find_spec(name, cls._dirs())
            if spec is None:
                raise ModuleNotFoundError(f"{name} is not among the wheels installed from the zip ({cls._dirs()})")
            return spec

        @classmethod
        def find_distributions(cls, context=importlib.metadata.DistributionFinder.Context()):
            if not context.name or context.name.lower().replace("_", "-") not in BUNDLED_DISTRIBUTIONS:
                return iter(())
            found = list(importlib.machinery.PathFinder.find_distributions(
                importlib.metadata.DistributionFinder.Context(name=context.name, path=cls._dirs())))
            if not found:
                raise importlib.metadata.PackageNotFoundError(f"{context.name} (not in the zip's wheels)")
            return iter(found)


    sys.meta_path.insert(0, OnlyBundledWheels)
    import bpy
    assert not any(m in sys.modules for m in BUNDLED), "bundled modules imported before install"
    assert bpy.utils.user_resource("EXTENSIONS").startswith(user_dir), bpy.utils.user_resource("EXTENSIONS")

    repos = bpy.context.preferences.extensions.repos
    repo = next((r for r in repos if r.module == "user_default"), None)
    if repo is None:
        repo = repos.new(name="User Default", module="user_default")
    repo.enabled = True
    module = "bl_ext.user_default.ovtigre"
    installed_dir = os.path.join(bpy.utils.user_resource("EXTENSIONS"), "user_default", "ovtigre")

    if refused_zip:     # a zip for another Blender range must not install here (Blender says why on stdout)
        print("REFUSED ZIP BEGIN", flush=True)
        try:
            result["refused"] = str(bpy.ops.extensions.package_install_files(
                filepath=refused_zip, repo="user_default", enable_on_install=True, overwrite=True))
        except RuntimeError as ex:
            result["refused"] = str(ex)
        print("REFUSED ZIP END", flush=True)
        assert module not in [a.module for a in bpy.context.preferences.addons], result
        assert not os.path.exists(installed_dir), result

    res = bpy.ops.extensions.package_install_files(
        filepath=zip_path, repo="user_default", enable_on_install=True, overwrite=True)
    assert res == {"FINISHED"}, res
    assert os.path.isdir(installed_dir), installed_dir

    addons = [a.module for a in bpy.context.preferences.addons]
    assert module in addons, addons
    engines = [getattr(c, "bl_idname", None) for c in bpy.types.RenderEngine.__subclasses__()]
    assert "OVTIGRE" in engines, engines
    engine_cls = next(c for c in bpy.types.RenderEngine.__subclasses__()
                      if getattr(c, "bl_idname", None) == "OVTIGRE")
    assert engine_cls.__module__.startswith(module + "."), engine_cls.__module__

    # read_factory_settings() would unregister the extension: clear the startup scene instead.
    for coll in (bpy.data.objects, bpy.data.meshes, bpy.data.lights, bpy.data.cameras, bpy.data.materials):
        for item in list(coll):
            coll.remove(item)
    scene = bpy.context.scene
    from bl_ext.user_default.ovtigre.addon.demo_scene import build_cornell_box
    build_cornell_box(scene, (16, 16))

    scene.render.engine = "OVTIGRE"
    scene.ovtigre.samples = 4
    scene.render.resolution_x = scene.render.resolution_y = 16
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = exr_path
    scene.render.use_file_extension = False
    assert bpy.ops.render.render(write_still=True) == {"FINISHED"}

    # A compiled kernel (core/kernel/raycast.py's batch intersect on Embree's C API) on a unit square
    # in z = 0, triangles (0,1,2) and (0,2,3), rays straight down from z = 1.
    import numpy as np
    from bl_ext.user_default.ovtigre.core.device import embree, rays
    from bl_ext.user_default.ovtigre.core.kernel import jit
    cache_root = bpy.utils.extension_path_user(module, path="numba_cache")
    cache = jit.cache_dir()
    nbi_before = [f for _, _, fs in os.walk(cache or cache_root) for f in fs if f.endswith(".nbi")]
    origins = np.array([[0.75, 0.25, 1.0], [0.25, 0.75, 1.0], [1.5, 0.5, 1.0]], np.float32)
    directions = np.tile(np.float32([0.0, 0.0, -1.0]), (3, 1))
    with embree.Scene([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]]) as mesh:
        prim, t, u, v, ng = rays.intersect(mesh, origins, directions)
    nbi_after = [os.path.join(d, f) for d, _, fs in os.walk(cache or cache_root) for f in fs if f.endswith(".nbi")]

    # The engine and the kernel must run on the wheels bundled in the zip, not the caller's site-packages.
    import embreex, llvmlite, numba, OpenEXR
    result.update({
        "addons": addons, "engines": engines, "local": os.path.join(user_dir, "extensions", ".local"),
        "embreex": embreex.__file__, "OpenEXR": OpenEXR.__file__, "numba": numba.__file__,
        "llvmlite": llvmlite.__file__, "libembree": embree.library().path,
        "numba_version": numba.__version__, "threading_layer": numba.threading_layer(),
        "prim": prim.tolist(), "t": t.tolist(), "u": u.tolist(), "v": v.tolist(), "ng": ng.tolist(),
        "cache_root": cache_root, "cache": cache, "nbi_before": nbi_before, "nbi_after": nbi_after,
        "blender": list(bpy.app.version)})
    with open(result_path, "w") as fh:
        json.dump(result, fh)
    sys.stdout.flush()
    os._exit(0)     # bpy 4.2 as a module can crash while the interpreter shuts down; the work is saved
""")


def blender_platform():
    machine = platform.machine().lower()
    arch = "arm64" if machine in ("arm64", "aarch64") else "x64"
    system = {"linux": "linux", "win32": "windows", "darwin": "macos"}.get(sys.platform, sys.platform)
    return f"{system}-{arch}"


@pytest.fixture(scope="module")
def zips(tmp_path_factory):
    """{python: zip path} of this platform, built by tools/package.py in one run."""
    out_dir = tmp_path_factory.mktemp("dist")
    plat = blender_platform()
    cmd = [sys.executable, str(ROOT / "tools" / "package.py"), "--platforms", plat,
           "--python-versions", *PYTHONS, "--out", str(out_dir)]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    log = r.stdout + r.stderr
    if r.returncode == EXIT_NO_NETWORK:
        pytest.skip("no network to download the bundled wheels and none cached in build/wheels/:\n" + log)
    assert r.returncode == 0, log
    found = {}
    for py in PYTHONS:
        hits = sorted(out_dir.glob(f"ovtigre-*-{plat.replace('-', '_')}-cp{py.replace('.', '')}.zip"))
        assert len(hits) == 1, log
        found[py] = hits[0]
        print(f"{hits[0].name}: {hits[0].stat().st_size / 1e6:.1f} MB")
    assert log.count("Success parsing TOML") == 2 * len(PYTHONS), log  # blender_ext.py validate ran
    for z in found.values():
        assert f"{z.name}  (" in log and " MB)" in log, log                # the size is reported
    return found


@pytest.mark.parametrize("py", PYTHONS)
def test_zip_holds_the_wheels_and_the_blender_range(zips, py):
    cp = "cp" + py.replace(".", "")
    with zipfile.ZipFile(zips[py]) as zf:
        names = zf.namelist()
        manifest = tomllib.loads(zf.read("blender_manifest.toml").decode())
    assert {n.split("/")[0] for n in names} == ZIP_TOP_LEVEL, sorted({n.split("/")[0] for n in names})
    assert manifest["platforms"] == [blender_platform()]
    assert (manifest["blender_version_min"], manifest.get("blender_version_max")) == PYTHONS[py]
    wheels = sorted(Path(w).name for w in manifest["wheels"])
    assert sorted(n.partition("/")[2] for n in names if n.startswith("wheels/")) == wheels
    assert sorted(w.split("-")[0] for w in wheels) == sorted(BUNDLED_WHEELS), wheels
    assert all(w.split("-")[2] == cp for w in wheels), wheels


def _blender_python(py):
    if py == f"{sys.version_info.major}.{sys.version_info.minor}":
        return Path(sys.executable)
    assert py == "3.11", py
    r = subprocess.run(["bash", str(ROOT / "tools" / "bootstrap.sh"), ".venv-bpy42", "3.11",
                        "requirements-bpy42.txt"], capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, f"could not bootstrap bpy 4.2: {r.stderr[-2000:]}"
    return ROOT / ".venv-bpy42" / "bin" / "python"


@pytest.mark.parametrize("py", PYTHONS)
def test_package_installs_renders_and_runs_a_kernel(zips, py, tmp_path):
    python = _blender_python(py)
    user = tmp_path / "blender_user"
    user.mkdir()
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(user))
    for var in ("PYTHONPATH", "NUMBA_CACHE_DIR", "NUMBA_THREADING_LAYER"):
        env.pop(var, None)  # the add-on must come from the installed zip, its cache from register()
    script = tmp_path / "install_and_render.py"
    script.write_text(INSTALL_AND_RENDER)
    exr, result = tmp_path / "render.exr", tmp_path / "result.json"
    refused = [str(zips[other]) for other in PYTHONS if other != py]    # the other Blender range's zip
    # A hang guard, not a speed claim: a fresh user directory compiles every kernel cold (about 7
    # minutes of one core with core/kernel/inliner.py).
    r = subprocess.run([str(python), str(script), str(zips[py]), str(exr), str(result), *refused],
                       cwd=tmp_path, env=env, capture_output=True, text=True, timeout=1500)
    log = r.stdout + r.stderr
    assert r.returncode == 0 and result.is_file(), log

    info = json.loads(result.read_text())
    assert tuple(info["blender"][:2]) >= tuple(map(int, PYTHONS[py][0].split(".")[:2])), info["blender"]
    assert "bl_ext.user_default.ovtigre" in info["addons"]
    assert "OVTIGRE" in info["engines"]
    refusal = log.partition("REFUSED ZIP BEGIN")[2].partition("REFUSED ZIP END")[0]
    assert ("less than the maximum version (5.1.0)" if py == "3.13" else "minimum supported version (5.1.0)") \
        in refusal, refusal
    for mod in ("embreex", "OpenEXR", "numba", "llvmlite", "libembree"):
        assert info[mod].startswith(info["local"]), f"{mod} not from the bundled wheels: {info[mod]}"
    assert info["numba_version"] == "0.68.1"

    # the kernel's hits: (u, v) are the barycentrics of vertices 1 and 2 of each triangle, Ng their cross
    assert info["prim"] == [0, 1, -1], info["prim"]
    np.testing.assert_allclose(info["t"][:2], [1.0, 1.0], rtol=1e-6)
    np.testing.assert_allclose(np.c_[info["u"][:2], info["v"][:2]], [[0.5, 0.25], [0.25, 0.5]], atol=1e-6)
    np.testing.assert_allclose(info["ng"][:2], [[0, 0, 1], [0, 0, 1]], atol=1e-6)

    # the JIT cache: register() put it in the extension's user directory, and the kernel compiled into it
    assert info["cache_root"].startswith(str(user)), info["cache_root"]
    assert info["cache"] and info["cache"].startswith(info["cache_root"]), info
    # the render compiled the shading kernels into it, and the ray kernel added its own
    added = {os.path.basename(p) for p in info["nbi_after"]} - set(info["nbi_before"])
    assert info["nbi_before"] and added, info
    assert all(p.startswith(info["cache"]) for p in info["nbi_after"]), info["nbi_after"]

    assert exr.is_file(), log
    import OpenEXR
    with OpenEXR.File(str(exr)) as f:
        channels = f.channels()
        rgb = channels["RGBA"].pixels[..., :3] if "RGBA" in channels else \
            np.stack([channels[c].pixels for c in "RGB"], axis=-1)
    assert rgb.shape[:2] == (16, 16), rgb.shape
    mean = float(np.mean(rgb))
    assert np.isfinite(rgb).all() and mean > 0, f"mean {mean}\n{log}"
