"""Rendering over a real Dask LocalCluster (no mocks): chunks of samples merge into exactly the
single-process film, a worker killed mid-job loses nothing, animations resume, bad workers fail clearly,
and a tls:// cluster with real (throwaway) certificates renders through the CLI and refuses clients
without them."""
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")
pytestmark = pytest.mark.blender
ROOT = Path(__file__).resolve().parents[2]
RES, SAMPLES, BOUNCES = 32, 16, 4


def _save_cornell(bpy, path, frames=None):
    from ovtigre.testkit import blender_scenes as bs
    scene = bs.cornell()
    scene.render.resolution_x = scene.render.resolution_y = RES
    scene.ovtigre.samples, scene.ovtigre.max_bounces = SAMPLES, BOUNCES
    if frames:                                  # the camera moves sideways, so each frame differs
        cam = scene.camera
        for f in range(1, frames + 1):
            cam.location.x = 0.1 * (f - 1)
            cam.keyframe_insert("location", frame=f)
        scene.frame_start, scene.frame_end = 1, frames
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    return path


@pytest.fixture(scope="module")
def blend(bpy_module, tmp_path_factory):
    return _save_cornell(bpy_module, tmp_path_factory.mktemp("farm") / "cornell.blend")


@pytest.fixture(scope="module")
def cluster():
    from ovtigre.farm.client import connect
    with connect("local:2") as conn:
        yield conn


def _single_process_film(bpy, spec, blend, chunk):
    """One process, one Renderer, the same sample rounds: the film the cluster must reproduce."""
    from ovtigre.farm.worker import sync_renderer
    renderer = sync_renderer(bpy, spec, blend)
    try:
        while renderer.next_sample < renderer.settings.samples:
            renderer.add_samples(chunk)
        return renderer.film
    finally:
        renderer.close()


def _assert_same_film(a, b):
    assert np.array_equal(a.count, b.count)
    assert np.array_equal(a.sum, b.sum) and np.array_equal(a.sum_sq, b.sum_sq)
    for k in a.aov_sum:
        assert np.array_equal(a.aov_sum[k], b.aov_sum[k]), k


@pytest.mark.parametrize("ship", [False, True], ids=["shared-path", "shipped"])
def test_four_chunks_on_two_workers_equal_the_single_process_film(bpy_module, blend, cluster, ship):
    from ovtigre.farm.client import prepare_job, render_still
    job = prepare_job(cluster, blend, ship=ship)
    report = render_still(cluster, job, chunk_samples=SAMPLES // 4)
    assert report.tasks == 4 and not report.retried and not report.duplicates
    assert all(w.startswith("tcp://127.0.0.1:") for w in cluster.client.scheduler_info()["workers"])
    _assert_same_film(report.film, _single_process_film(bpy_module, job.spec, blend, SAMPLES // 4))


def test_chunk_films_are_sample_ranges_not_seeds(bpy_module, blend):
    """Two halves of one render are not two renders with the same seed: they hold different samples."""
    from ovtigre.farm.client import SceneSpec
    from ovtigre.farm.worker import sync_renderer
    r = sync_renderer(bpy_module, SceneSpec(str(blend)), blend)
    try:
        first, _ = r.render_range(0, 8)
        second, _ = r.render_range(8, 16)
        again, _ = r.render_range(0, 8)
    finally:
        r.close()
    assert np.array_equal(first.sum, again.sum) and not np.array_equal(first.sum, second.sum)


class _DieOnSecondChunk:
    """A Dask worker plugin: the first worker process to start its second chunk ends itself (once)."""

    def __init__(self, flag):
        self.flag = flag

    def setup(self, worker):
        self.started = 0

    def transition(self, key, start, finish, **kwargs):
        if finish == "executing" and str(key).startswith("ovtigre-chunk"):
            self.started += 1
            if self.started == 2:
                try:
                    os.close(os.open(self.flag, os.O_CREAT | os.O_EXCL))
                except FileExistsError:
                    return
                os._exit(1)


def test_a_killed_worker_loses_nothing(bpy_module, blend, tmp_path):
    import cloudpickle
    from distributed.diagnostics.plugin import WorkerPlugin

    from ovtigre.farm.client import connect, prepare_job, render_still
    cloudpickle.register_pickle_by_value(sys.modules[__name__])      # the plugin travels with the task
    plugin = type("DieOnSecondChunk", (_DieOnSecondChunk, WorkerPlugin), {})(str(tmp_path / "killed"))
    chunk = SAMPLES // 8
    with connect("local:2") as conn:
        conn.client.register_plugin(plugin, name="die-on-second-chunk")
        job = prepare_job(conn, blend)
        report = render_still(conn, job, chunk_samples=chunk)
    assert (tmp_path / "killed").exists(), "no worker was killed: the test did not test anything"
    assert report.retried and set(report.retried.values()) == {1}, report.summary()   # its queued chunks too
    assert "re-run 1 time(s): its worker died" in report.summary()
    _assert_same_film(report.film, _single_process_film(bpy_module, job.spec, blend, chunk))


def test_frames_resume_skips_existing_outputs(bpy_module, cluster, tmp_path):
    from ovtigre.core import read_exr_rgb
    from ovtigre.farm.client import prepare_job, render_frames
    from ovtigre.farm.frames import frame_path, parse_frames
    blend = _save_cornell(bpy_module, tmp_path / "anim.blend", frames=3)
    pattern = tmp_path / "out" / "anim_####.exr"
    there = frame_path(pattern, 2)
    there.parent.mkdir()
    there.write_bytes(b"rendered before")
    report = render_frames(cluster, prepare_job(cluster, blend, settings={"samples": 4}), parse_frames("1-3"),
                           pattern)
    assert report.tasks == 2 and sorted(report.rendered) == [1, 3] and report.skipped == [2]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["anim_0001.exr", "anim_0002.exr",
                                                                    "anim_0003.exr"]
    assert there.read_bytes() == b"rendered before"
    assert not np.array_equal(read_exr_rgb(frame_path(pattern, 1)), read_exr_rgb(frame_path(pattern, 3)))


def test_a_worker_without_the_blend_names_itself(blend, cluster, tmp_path):
    from ovtigre.farm.client import FarmError, prepare_job, render_still
    missing = tmp_path / "not-on-the-workers" / "cornell.blend"
    job = prepare_job(cluster, blend, blend_on_workers=missing)
    with pytest.raises(FarmError, match=r"worker tcp://127\.0\.0\.1:\d+ .*cannot open '.*not-on-the-workers"):
        render_still(cluster, job, chunk_samples=4)


def _dask(tmp_path, role, *args):
    """``dask scheduler`` or ``dask worker`` as a farm machine runs it: a process of its own, without this
    checkout on its path (so without the add-on)."""
    with open(tmp_path / f"{role}.log", "w") as log:
        return subprocess.Popen([sys.executable, "-m", f"distributed.cli.dask_{role}", *args, "--no-dashboard"],
                                cwd=tmp_path, env={"PATH": os.environ["PATH"]}, stdout=log, stderr=log)


def _scheduler_address(scheduler_file, process):
    for _ in range(600):
        if scheduler_file.is_file():
            return json.loads(scheduler_file.read_text())["address"]
        assert process.poll() is None, "the scheduler did not start"
        time.sleep(0.1)
    raise AssertionError("the scheduler wrote no address")


def test_a_worker_without_the_addon_names_itself(blend, tmp_path):
    """A worker that cannot import the package used to die decoding its first task, and the job waited for
    ever. The scheduler is a plain ``dask scheduler`` without the add-on too, as on a farm's head node."""
    from ovtigre.farm.client import FarmError, connect, prepare_job, render_still
    scheduler_file = tmp_path / "scheduler.json"
    processes = [_dask(tmp_path, "scheduler", "--host", "127.0.0.1", "--port", "0",
                       "--scheduler-file", str(scheduler_file))]
    try:
        address = _scheduler_address(scheduler_file, processes[0])
        processes.append(_dask(tmp_path, "worker", address, "--nthreads", "1"))
        with connect(address, timeout=60) as conn:
            conn.client.wait_for_workers(1, timeout=60)
            with pytest.raises(FarmError, match=r"failed on worker tcp://127\.0\.0\.1:\d+: "
                                                r"the worker lacks the Ovtigre add-on .*No module named 'ovtigre'"):
                render_still(conn, prepare_job(conn, blend, ship=True), chunk_samples=4)
    finally:
        for p in reversed(processes):
            p.terminate()
            p.wait(timeout=60)


def test_a_scheduler_without_workers_fails_after_the_timeout(blend):
    from distributed import LocalCluster

    from ovtigre.farm.client import FarmError, connect, prepare_job, render_still
    with LocalCluster(n_workers=0, host="127.0.0.1", dashboard_address=None) as empty:
        with connect(empty.scheduler_address, timeout=1) as conn:
            with pytest.raises(FarmError, match=r"has had no worker for 1s: none joined"):
                render_still(conn, prepare_job(conn, blend), chunk_samples=4)


def _openssl(*args):
    subprocess.run(["openssl", *args], check=True, capture_output=True)


def _certificate_authority(folder, name):
    """A throwaway CA (folder/name.pem, name-key.pem) and, signed by it, a certificate and key per role:
    name-node for the scheduler and workers, name-client for the client (the README's recipe)."""
    pem = {"ca": folder / f"{name}.pem", "ca_key": folder / f"{name}-key.pem"}
    _openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1", "-subj", f"/CN={name} CA",
             "-addext", "basicConstraints=critical,CA:TRUE", "-addext", "keyUsage=critical,keyCertSign",
             "-keyout", str(pem["ca_key"]), "-out", str(pem["ca"]))
    for role in ("node", "client"):
        cert, key, request = (folder / f"{name}-{role}{suffix}" for suffix in (".pem", "-key.pem", ".csr"))
        _openssl("req", "-newkey", "rsa:2048", "-nodes", "-subj", f"/CN={name} {role}", "-keyout", str(key),
                 "-out", str(request))
        _openssl("x509", "-req", "-in", str(request), "-CA", str(pem["ca"]), "-CAkey", str(pem["ca_key"]),
                 "-CAcreateserial", "-days", "1", "-out", str(cert))
        pem[role], pem[f"{role}_key"] = cert, key
    return pem


@pytest.fixture(scope="module")
def certificates(tmp_path_factory):
    if shutil.which("openssl") is None:
        pytest.skip("the TLS tests make their certificates with the openssl command, which is not installed")
    folder = tmp_path_factory.mktemp("tls")
    return {"cluster": _certificate_authority(folder, "cluster"), "rogue": _certificate_authority(folder, "rogue")}


@pytest.fixture(scope="module")
def tls_cluster(certificates):
    """A scheduler and 2 workers on tls://127.0.0.1 that take only peers whose certificate the cluster's CA
    signed (Dask's Security: mutual TLS, encryption required)."""
    from distributed import LocalCluster, Security
    pem = {k: str(v) for k, v in certificates["cluster"].items()}
    security = Security(tls_ca_file=pem["ca"], tls_scheduler_cert=pem["node"], tls_scheduler_key=pem["node_key"],
                        tls_worker_cert=pem["node"], tls_worker_key=pem["node_key"],
                        tls_client_cert=pem["client"], tls_client_key=pem["client_key"], require_encryption=True)
    with LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", protocol="tls://", security=security,
                      dashboard_address=None) as cluster:
        yield cluster


def _cli(capsys, *args):
    import ovtigre_cli
    code = ovtigre_cli.main([str(a) for a in args])
    return code, capsys.readouterr().err


def _tls_flags(pem):
    return ["--tls-ca-file", pem["ca"], "--tls-cert", pem["client"], "--tls-key", pem["client_key"]]


def _exr_channels(path):
    import OpenEXR
    with OpenEXR.File(str(path)) as f:
        return {name: channel.pixels.copy() for name, channel in f.channels().items()}


def test_a_tls_cluster_renders_the_single_process_image_through_the_cli(bpy_module, blend, certificates,
                                                                        tls_cluster, tmp_path, capsys):
    from ovtigre.farm.worker import SceneSpec
    address = tls_cluster.scheduler_address
    assert address.startswith("tls://127.0.0.1:")
    out = tmp_path / "tls.exr"
    code, err = _cli(capsys, "render", blend, "--cluster", address, *_tls_flags(certificates["cluster"]),
                     "--chunk-samples", 4, "--bounce-passes", 1, "-o", out)
    assert code == 0, err
    final = next(line for line in err.splitlines() if line.startswith("chunks 4/4"))
    assert f"samples {SAMPLES}/{SAMPLES}" in final and re.search(r"127\.0\.0\.1:\d+ \d+\.\d\d Ms/s", final), err
    single = tmp_path / "single.exr"
    _single_process_film(bpy_module, SceneSpec(str(blend), bounce_passes=1), blend, 4).write_exr(single)
    cluster_channels, single_channels = _exr_channels(out), _exr_channels(single)
    assert set(cluster_channels) == set(single_channels) >= {"RGBA", "variance.RGB", "depth.Z", "normal.XYZ",
                                                            "albedo.RGB", "Bounce 0.RGB", "Bounce 1.RGB",
                                                            "Bounce >1.RGB"}
    for name, pixels in single_channels.items():
        assert np.array_equal(cluster_channels[name], pixels), name


def test_a_tls_cluster_refuses_clients_without_its_certificates(blend, certificates, tls_cluster, capsys):
    address = tls_cluster.scheduler_address
    code, err = _cli(capsys, "render", blend, "--cluster", address)
    assert code == 4 and "a tls:// cluster needs --tls-ca-file, --tls-cert, --tls-key" in err
    plain = address.replace("tls://", "tcp://")
    code, err = _cli(capsys, "render", blend, "--cluster", plain, "--connect-timeout", 10)
    assert code == 4, err
    assert f"cannot connect to the scheduler at {plain}" in err and "requires TLS" in err
    code, err = _cli(capsys, "render", blend, "--cluster", address, *_tls_flags(certificates["rogue"]),
                     "--connect-timeout", 10)
    assert code == 4, err
    assert f"cannot connect to the scheduler at {address}" in err and "TLS certificate does not match" in err


def test_cli_renders_over_a_local_cluster(blend, tmp_path):
    from ovtigre.core.imageio import read_exr_rgb
    out = tmp_path / "cli.exr"
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "ovtigre_cli.py"), "render", str(blend),
                          "--cluster", "local:2", "--samples", "8", "--chunk-samples", "2", "-o", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    assert "chunks 4/4" in run.stderr and "samples 8/8" in run.stderr
    import OpenEXR
    with OpenEXR.File(str(out)) as f:
        channels = set(f.channels())
    assert {"RGBA", "variance.RGB", "depth.Z", "normal.XYZ", "albedo.RGB"} <= channels
    assert read_exr_rgb(out).shape == (RES, RES, 3)
