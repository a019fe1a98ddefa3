"""Embree's C API from compiled kernels (core/device/embree.py, core/kernel/raycast.py, core/kernel/jit.py).

The reference is embreex's own run() on the same library and triangles: the C-API hits must be the
same hits (prim ids equal except at exact ties, t within a few float32 ULPs), and occlusion the same
answers. The start-up layout check is shown to refuse a struct smaller than the one Embree writes."""
import json
import os
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

from ovtigre.core.device import embree, rays
from ovtigre.core.kernel import jit
from ovtigre.testkit.shapes import uv_sphere

ROOT = Path(__file__).resolve().parents[2]
N_RAYS = 4000


def _soup(rng):
    corners = rng.uniform(-1, 1, (400, 1, 3)) + rng.normal(0, 0.15, (400, 3, 3))
    return corners.reshape(-1, 3), np.arange(1200).reshape(-1, 3)


def _sphere(rng):
    return uv_sphere(radius=0.8, center=(0.1, -0.05, 0.02), rings=16, segments=32)


def _rays(rng, n=N_RAYS, spread=1.5):
    o = rng.uniform(-spread, spread, (n, 3))
    d = rng.normal(size=(n, 3))
    return o.astype(np.float32), (d / np.linalg.norm(d, axis=1, keepdims=True)).astype(np.float32)


@pytest.fixture(scope="module", params=["soup", "closed_sphere"])
def mesh(request):
    rng = np.random.default_rng(7)
    vertices, triangles = {"soup": _soup, "closed_sphere": _sphere}[request.param](rng)
    reference = rtcore_scene.EmbreeScene()
    keep = TriangleMesh(reference, np.ascontiguousarray(vertices, np.float32),
                        np.ascontiguousarray(triangles, np.int32))
    with embree.Scene(vertices, triangles) as scene:
        yield scene, reference, rng, np.asarray(vertices, np.float32)[np.asarray(triangles)]
    del keep


def test_library_is_the_embreex_wheels_and_passes_its_checks():
    lib = embree.library()
    dist_files = {os.path.abspath(str(f.locate())) for f in
                  __import__("importlib.metadata").metadata.distribution("embreex").files}
    assert lib.path in dist_files
    assert lib.version[0] == embree.SUPPORTED_MAJOR
    assert embree.RAYHIT_SIZE == 96 and embree.RAY_SIZE == 48
    assert lib.has_instance_arrays          # the 96-byte layout is the one with instPrimID


def test_layout_check_refuses_a_struct_smaller_than_embree_writes():
    lib = embree.library()
    with embree.Device() as device:
        embree.check_layout(lib, device)                        # the layout in use passes
        with pytest.raises(embree.EmbreeLayoutError, match="80-byte RTCRayHit"):
            embree.check_layout(lib, device, size=80)           # RTCHit without instance arrays


def test_version_check_refuses_another_major():
    fake = embree.Library.__new__(embree.Library)
    fake.path, fake.version = "fake-libembree", None
    for raw, ok in ((40400, True), (50001, False), (30600, False)):
        fake.dll = types.SimpleNamespace(rtcGetDeviceProperty=lambda handle, prop, raw=raw: raw)
        device = types.SimpleNamespace(handle=1)
        if ok:
            embree.check_version(fake, device)
        else:
            with pytest.raises(embree.EmbreeLayoutError, match=rf"Embree {raw // 10000}\."):
                embree.check_version(fake, device)


def test_embree_errors_become_exceptions():
    lib = embree.library()
    with embree.Device() as device:
        assert lib.dll.rtcNewGeometry(device.handle, 12345) is None     # no such geometry type
        with pytest.raises(embree.EmbreeError, match="rtcNewGeometry"):
            device.check("rtcNewGeometry")
        device.check("after the error was raised")                      # raised once, then cleared


def test_hits_equal_embreex(mesh):
    scene, reference, rng, _ = mesh
    o, d = _rays(rng)
    prim, t, u, v, ng = rays.intersect(scene, o, d)
    ref = reference.run(o, d, output=1)
    assert 0.1 < (prim >= 0).mean() < 1.0                   # hits and misses both tested
    assert np.array_equal(prim < 0, ref["primID"] < 0)
    hit = prim >= 0
    same = prim == ref["primID"]
    np.testing.assert_array_max_ulp(t[hit], ref["tfar"][hit], maxulp=4)
    assert (~same[hit]).sum() <= 2                          # only exact ties on shared edges differ
    np.testing.assert_allclose(u[same & hit], ref["u"][same & hit], atol=1e-5)
    np.testing.assert_allclose(v[same & hit], ref["v"][same & hit], atol=1e-5)
    np.testing.assert_allclose(ng[same & hit], ref["Ng"][same & hit], rtol=1e-5, atol=1e-7)


def test_ng_and_barycentrics_follow_embree_conventions(mesh):
    scene, _, rng, corners = mesh
    o, d = _rays(rng)
    prim, t, u, v, ng = rays.intersect(scene, o, d)
    hit = prim >= 0
    c = corners[prim[hit]].astype(np.float64)
    point = (1 - u[hit] - v[hit])[:, None] * c[:, 0] + u[hit, None] * c[:, 1] + v[hit, None] * c[:, 2]
    np.testing.assert_allclose(point, o[hit] + t[hit, None] * d[hit], atol=2e-5)
    np.testing.assert_allclose(ng[hit], np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), rtol=1e-4, atol=1e-6)


def test_occluded_equals_embreex(mesh):
    scene, reference, rng, _ = mesh
    o, d = _rays(rng)
    length = rng.uniform(0.05, 2.0, len(o)).astype(np.float32)
    blocked = rays.occluded(scene, o, d, 0.0, length)
    ref = reference.run(o, d, dists=length.copy(), query="OCCLUDED") >= 0
    assert 0.1 < blocked.mean() < 0.9                       # both answers tested
    assert np.array_equal(blocked, ref)


def test_tnear_and_tfar_are_honoured(mesh):
    scene, _, rng, _ = mesh
    o, d = _rays(rng)
    prim, t, *_ = rays.intersect(scene, o, d)
    hit = prim >= 0
    o, d, first, t1 = o[hit], d[hit], prim[hit], t[hit]
    short = rays.intersect(scene, o, d, 0.0, t1 * 0.999)[0]
    assert (short == -1).all()
    assert not rays.occluded(scene, o, d, 0.0, t1 * 0.999).any()
    assert rays.occluded(scene, o, d, 0.0, t1 * 1.001).all()
    assert (rays.intersect(scene, o, d, 0.0, t1 * 1.001)[0] == first).all()
    beyond_prim, beyond_t, *_ = rays.intersect(scene, o, d, t1 * 1.001, np.inf)
    assert (beyond_prim != first).all()
    assert (beyond_t[beyond_prim >= 0] >= t1[beyond_prim >= 0] * 1.001).all()
    assert (rays.intersect(scene, o, d, t1 * 0.999, np.inf)[0] == first).all()


def test_a_miss_gives_minus_one_and_keeps_tfar(mesh):
    scene, _, rng, corners = mesh
    o = np.full((100, 3), 5.0, np.float32)                 # outside the mesh's bounds, looking away
    d = np.tile(np.float32([1, 0, 0]), (100, 1))
    prim, t, *_ = rays.intersect(scene, o, d, 0.0, 7.5)
    assert (prim == -1).all() and (t == np.float32(7.5)).all()
    assert not rays.occluded(scene, o, d).any()
    with embree.Scene(np.zeros((0, 3)), np.zeros((0, 3), int)) as empty:
        assert (rays.intersect(empty, *_rays(rng, 10))[0] == -1).all()


def test_scene_rejects_bad_indices_and_closed_scenes():
    with pytest.raises(ValueError, match="indices"):
        embree.Scene(np.zeros((3, 3)), [[0, 1, 3]])
    scene = embree.Scene(np.eye(3), [[0, 1, 2]])
    scene.close()
    with pytest.raises(ValueError, match="closed"):
        rays.intersect(scene, np.zeros((1, 3)), np.ones((1, 3)))


_CACHE_PROBE = """
import json, sys
sys.path.insert(0, sys.argv[2])
import checkout
from ovtigre.core.kernel import jit
jit.configure(sys.argv[1])
import numpy as np
from ovtigre.core.device import embree, rays
from ovtigre.core.kernel import raycast
with embree.Scene(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float), [[0, 1, 2]]) as scene:
    prim, t, u, v, ng = rays.intersect(scene, [[0.25, 0.5, 1.0]], [[0, 0, -1]])
stats = raycast.intersect_batch.stats
print(json.dumps(dict(cache_dir=jit.cache_dir(), hits=len(stats.cache_hits), misses=len(stats.cache_misses),
                      hit=[int(prim[0]), float(t[0]), float(u[0]), float(v[0])])))
"""


def test_a_kernel_calling_intersect1_is_cached_and_loads_from_the_cache(tmp_path):
    def run():
        out = subprocess.run([sys.executable, "-c", _CACHE_PROBE, str(tmp_path / "cache"), str(ROOT / "tools")],
                             capture_output=True, text=True, check=True)
        return json.loads(out.stdout.strip().splitlines()[-1])

    cold = run()
    assert cold["cache_dir"].startswith(str(tmp_path)) and cold["misses"] == 1 and cold["hits"] == 0
    assert list(Path(cold["cache_dir"]).rglob("raycast.intersect_batch-*.nbi"))
    warm = run()                                  # a fresh process: loaded, symbols bound, same hit
    assert warm["hits"] == 1 and warm["misses"] == 0
    assert warm["hit"] == cold["hit"]             # the cached kernel is the compiled one
    # (0.25, 0.5) = u v1 + v v2; Embree's float32 result may differ from it by an ulp (AMD vs Intel)
    assert cold["hit"][0] == 0 and cold["hit"][1:] == pytest.approx([1.0, 0.25, 0.5], abs=1e-6)


def test_cache_configuration_falls_back_and_never_raises(tmp_path, monkeypatch):
    blocked = tmp_path / "a_file"
    blocked.write_text("not a directory")
    try:
        monkeypatch.setattr(jit, "_user_cache_env", None)
        monkeypatch.setattr(jit, "user_cache_dir", lambda: str(tmp_path / "user"))
        chosen = jit.configure(str(blocked))
        assert chosen.startswith(str(tmp_path / "user")) and os.environ["NUMBA_CACHE_DIR"] == chosen
        monkeypatch.setattr(jit, "user_cache_dir", lambda: str(blocked / "user"))
        monkeypatch.setattr(jit.tempfile, "gettempdir", lambda: str(blocked))
        assert jit.configure(str(blocked)) is None and "NUMBA_CACHE_DIR" not in os.environ
        monkeypatch.setattr(jit, "cache_tag", lambda: 1 / 0)
        assert jit.configure() is None
    finally:
        monkeypatch.undo()
        jit.configure()


def test_configuring_the_cache_does_not_import_numba(tmp_path):
    """register() calls jit.configure; numba (0.35 s to import) waits for the first render."""
    probe = ("import sys; sys.path.insert(0, sys.argv[1]); import checkout; from ovtigre.core.kernel import jit; "
             "print(jit.configure(sys.argv[2])); print(sorted(m for m in ('numba', 'llvmlite') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe, str(ROOT / "tools"), str(tmp_path)],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    assert out[0].startswith(str(tmp_path)) and out[1] == "[]"


def test_a_child_process_shares_its_parents_kernel_cache(tmp_path):
    """A farm worker inherits NUMBA_CACHE_DIR as its parent set it, <base>/<tag>: it must reuse that
    directory, not nest another tag under it (each worker compiled every kernel cold). A base the user
    set still gets the tag."""
    probe = "import sys; sys.path.insert(0, sys.argv[1]); import checkout; from ovtigre.core.kernel import jit; " \
            "print(jit.configure())"
    tagged = str(tmp_path / jit.cache_tag())
    for given, expected in ((tagged, tagged), (str(tmp_path), tagged)):
        out = subprocess.run([sys.executable, "-c", probe, str(ROOT / "tools")], capture_output=True, text=True,
                             check=True, env={**os.environ, "NUMBA_CACHE_DIR": given}).stdout.split()
        assert out == [expected], (given, out)


def test_set_threads_counts_as_scene_threads_does():
    numba = jit.numba_module()
    cores = numba.config.NUMBA_NUM_THREADS
    assert jit.set_threads(0) == cores and numba.get_num_threads() == cores
    assert jit.set_threads(1) == 1 and numba.get_num_threads() == 1
    assert jit.set_threads(cores + 5) == cores
    jit.set_threads(0)


_CONCURRENT_LAUNCHES = """
import sys, threading
sys.path.insert(0, sys.argv[2])
import checkout
import numpy as np
from ovtigre.core.device import embree, rays
from ovtigre.core.kernel import jit, raycast
jit.numba_module().config.THREADING_LAYER = "workqueue"     # the layer that aborts on concurrent launches
rng = np.random.default_rng(1)
n = 50_000
o, d = rng.random((n, 3)).astype(np.float32), rng.normal(size=(n, 3)).astype(np.float32)
near, far = np.zeros(n, np.float32), np.full(n, np.inf, np.float32)
with embree.Scene(rng.random((500, 3, 3))) as scene:
    def launch():
        if sys.argv[1] == "locked":
            rays.intersect(scene, o, d)
        else:
            out = [np.empty(n, np.int32)] + [np.empty(n, np.float32) for _ in range(3)] + [np.empty((n, 3), np.float32)]
            raycast.intersect_batch(np.uint64(scene.handle), o, d, near, far, *out)
    launch()
    threads = [threading.Thread(target=lambda: [launch() for _ in range(10)]) for _ in range(2)]
    [t.start() for t in threads]
    [t.join() for t in threads]
print("survived")
"""


def test_the_launch_lock_keeps_concurrent_launches_alive():
    def run(mode):
        return subprocess.run([sys.executable, "-c", _CONCURRENT_LAUNCHES, mode, str(ROOT / "tools")],
                              capture_output=True, text=True)
    locked = run("locked")
    assert locked.returncode == 0 and "survived" in locked.stdout, locked.stderr[-2000:]
    unlocked = run("unlocked")                    # the control: the same launches, not serialised
    assert unlocked.returncode != 0 and "survived" not in unlocked.stdout
