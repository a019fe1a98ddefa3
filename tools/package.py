#!/usr/bin/env python3
"""Build installable Blender extension zips of Ovtigre, one per platform.

    .venv/bin/python tools/package.py [--out dist] [--platforms linux-x64 ...]

Steps:
1. ``pip download`` the wheels of the bundled dependencies (pins taken from
   requirements.txt; numpy ships with Blender and is not bundled) for every
   platform and every Python of the supported Blender releases (3.11 for
   Blender 4.2-5.0, 3.13 for 5.1+), cached under build/wheels/.
   A missing platform/Python combination is reported and skipped; missing
   linux-x64 cp313 wheels are an error.
2. Per platform, copy the extension (honouring the manifest's [build]
   paths_exclude_pattern) and that platform's wheels into a temporary
   staging dir, write a manifest with ``platforms = [<platform>]``
   and its ``wheels``, and run Blender's own builder (``blender_ext.py build``,
   shipped in the bpy wheel) to write ``ovtigre-<version>-<platform>.zip``
   (Blender's --split-platforms naming, e.g. ovtigre-0.1.0-linux_x64.zip).
3. ``blender_ext.py validate`` the staging dir and each zip; any failure
   fails the build.

Exit status: 0 ok, 1 build/validation error, 3 required wheels could not be
downloaded because the network is unreachable (and nothing is cached).
The platforms can also be limited with OVTIGRE_PACKAGE_PLATFORMS=linux-x64,...
and the wheel cache moved with OVTIGRE_WHEEL_CACHE.
"""
import argparse
import glob
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MANIFEST = "blender_manifest.toml"

# Blender platform -> pip --platform tag. pip also accepts wheels for older
# tags of the same family (older glibc / older macOS), so these are maxima:
# glibc 2.28 is Blender's Linux baseline (VFX platform 2024); embreex's macOS
# wheels target macOS 13, openexr's 10.15/11.0.
PLATFORM_TAGS = {
    "linux-x64": "manylinux_2_28_x86_64",
    "windows-x64": "win_amd64",
    "macos-x64": "macosx_13_0_x86_64",
    "macos-arm64": "macosx_13_0_arm64",
}
# Python of the supported Blender releases: 4.2-5.0 -> 3.11, 5.1+ -> 3.13.
PYTHON_VERSIONS = ("3.11", "3.13")
BUNDLED = ("embreex", "openexr")
REQUIRED = ("linux-x64", "3.13")
EXIT_NO_NETWORK = 3

_NET_ERRORS = re.compile(
    r"NewConnectionError|ConnectTimeout|ConnectionError|Max retries exceeded|ProxyError|"
    r"Temporary failure in name resolution|Name or service not known|Network is unreachable|"
    r"No route to host|Connection refused|timed out", re.I)


class PackageError(Exception):
    pass


def log(msg=""):
    print(msg, flush=True)


def bundled_pins():
    """{name: version} of BUNDLED, pinned with == in requirements.txt."""
    pins = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        m = re.match(r"\s*([A-Za-z0-9_.-]+)\s*==\s*([^\s;#]+)", line)
        if m and m.group(1).lower() in BUNDLED:
            pins[m.group(1).lower()] = m.group(2)
    missing = [n for n in BUNDLED if n not in pins]
    if missing:
        raise PackageError(f"requirements.txt must pin {', '.join(missing)} with '=='")
    return pins


def find_blender_ext():
    """Path of blender_ext.py (Blender's extension CLI) inside the bpy wheel."""
    if os.environ.get("OVTIGRE_BLENDER_EXT"):
        return Path(os.environ["OVTIGRE_BLENDER_EXT"])
    spec = importlib.util.find_spec("bpy")
    if spec is None or not spec.submodule_search_locations:
        raise PackageError("bpy is not installed in this Python; run `make venv` "
                           "(or set OVTIGRE_BLENDER_EXT=/path/to/blender_ext.py)")
    for loc in spec.submodule_search_locations:
        hits = sorted(glob.glob(os.path.join(loc, "*", "scripts", "addons_core", "bl_pkg", "cli",
                                             "blender_ext.py")))
        if hits:
            return Path(hits[-1])
    raise PackageError("blender_ext.py not found in the bpy package")


def load_module(path):
    spec = importlib.util.spec_from_file_location("ovtigre_blender_ext", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def wheel_glob(cache_dir, name, version, py):
    cp = "cp" + py.replace(".", "")
    return sorted(cache_dir.glob(f"{name}-{version}-{cp}-*.whl"))


def fetch_wheel(cache_root, platform, py, name, version):
    """(wheel path or None, reason, network_error)."""
    cache_dir = cache_root / platform / py
    hits = wheel_glob(cache_dir, name, version, py)
    if hits:
        return hits[-1], "cached", False
    cache_dir.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "pip", "download", "--only-binary=:all:", "--no-deps",
           "--disable-pip-version-check", "--retries", "1", "--timeout", "20",
           "--platform", PLATFORM_TAGS[platform], "--python-version", py,
           "--implementation", "cp", "-d", str(cache_dir), f"{name}=={version}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    hits = wheel_glob(cache_dir, name, version, py)
    if r.returncode == 0 and hits:
        return hits[-1], "downloaded", False
    out = (r.stdout + r.stderr).strip()
    network = bool(_NET_ERRORS.search(out))
    errors = [ln for ln in out.splitlines() if ln.startswith("ERROR")]
    reason = "network unreachable" if network else (errors[0] if errors else out[-300:] or "no wheel")
    return None, reason, network


def collect_wheels(platforms, pythons, cache_root):
    """{platform: [wheel paths]}; reports and skips incomplete combinations."""
    pins = bundled_pins()
    log("Bundled wheels: " + ", ".join(f"{n}=={v}" for n, v in pins.items()) + " (numpy comes with Blender)")
    result, skipped, net_failed = {}, [], False
    for platform in platforms:
        wheels = []
        for py in pythons:
            got, missing = [], []
            for name, version in pins.items():
                path, reason, network = fetch_wheel(cache_root, platform, py, name, version)
                net_failed |= network
                if path is None:
                    missing.append(f"{name}=={version}: {reason}")
                else:
                    got.append(path)
            if missing:
                skipped.append((platform, py, missing))
                log(f"  SKIP {platform} cp{py.replace('.', '')}: no wheel for " + "; ".join(missing))
                if (platform, py) == REQUIRED:
                    raise PackageError(
                        f"required {platform} cp{py.replace('.', '')} wheels are missing",
                        EXIT_NO_NETWORK if net_failed else 1)
            else:
                log(f"  ok   {platform} cp{py.replace('.', '')}: " + ", ".join(p.name for p in got))
                wheels.extend(got)
        if wheels:
            result[platform] = wheels
        else:
            log(f"  SKIP platform {platform}: no complete set of wheels for any Python")
    return result, skipped


def stage_sources(stage, exclude):
    """Copy the extension files not matched by paths_exclude_pattern into stage."""
    count = 0
    for dirpath, dirnames, filenames in os.walk(ROOT):
        rel_dir = os.path.relpath(dirpath, ROOT)
        rel_dir = "" if rel_dir == "." else rel_dir.replace(os.sep, "/") + "/"
        keep = []
        for d in sorted(dirnames):
            full = os.path.join(dirpath, d)
            if exclude.test_path(rel_dir + d + "/") or os.path.islink(full):
                continue
            keep.append(d)
        dirnames[:] = keep
        for f in sorted(filenames):
            rel = rel_dir + f
            if rel == MANIFEST or exclude.test_path(rel) or os.path.islink(os.path.join(dirpath, f)):
                continue
            dst = stage / rel
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(os.path.join(dirpath, f), dst)
            count += 1
    return count


def toml_list(items):
    return "[" + ", ".join('"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"' for s in items) + "]"


def write_manifest(src_text, dst, platforms, wheel_rel):
    """The source manifest with its `wheels = []` line replaced by wheels + platforms."""
    data = tomllib.loads(src_text)
    if "platforms" in data:
        raise PackageError(f"{MANIFEST} must not declare 'platforms'; tools/package.py sets it")
    pattern = re.compile(r"^wheels\s*=\s*\[[^\]]*\]\s*$", re.M)
    if len(pattern.findall(src_text)) != 1:
        raise PackageError(f"{MANIFEST} needs exactly one top-level 'wheels = [...]' line")
    text = pattern.sub(lambda _: f"platforms = {toml_list(platforms)}\nwheels = [\n"
                       + "".join(f'  "{w}",\n' for w in wheel_rel) + "]", src_text)
    check = tomllib.loads(text)
    assert check["platforms"] == list(platforms) and check["wheels"] == list(wheel_rel), "manifest rewrite failed"
    dst.write_text(text)


def run_blender_ext(blender_ext, *args):
    cmd = [sys.executable, str(blender_ext), *args]
    r = subprocess.run(cmd, capture_output=True, text=True)
    return r.returncode, (r.stdout + r.stderr).strip()


def build_one(blender_ext, exclude, manifest_text, platform, wheels, out_dir):
    """Stage, validate, build and check the zip of one platform; returns its path.

    Each platform gets its own staging dir whose manifest lists only that
    platform and its wheels (rather than `build --split-platforms`, whose zips
    list every platform's wheels plus a [build.generated] override that older
    Blender releases may not know about).
    """
    manifest = tomllib.loads(manifest_text)
    tmp = Path(tempfile.mkdtemp(prefix=f"ovtigre-package-{platform}-"))
    try:
        stage = tmp / manifest["id"]
        stage.mkdir()
        n = stage_sources(stage, exclude)
        (stage / "wheels").mkdir()
        for p in wheels:
            shutil.copy2(p, stage / "wheels" / p.name)
        wheel_rel = [f"./wheels/{p.name}" for p in wheels]
        write_manifest(manifest_text, stage / MANIFEST, [platform], wheel_rel)
        log(f"[{platform}] staged {n} extension files and {len(wheel_rel)} wheels")

        rc, out = run_blender_ext(blender_ext, "validate", str(stage))
        log(f"[{platform}] validate staging dir: {out}")
        if rc != 0:
            raise PackageError(f"blender_ext validate failed on the {platform} staging dir (rc {rc})")

        z = out_dir / f"{manifest['id']}-{manifest['version']}-{platform.replace('-', '_')}.zip"
        rc, out = run_blender_ext(blender_ext, "build", "--source-dir", str(stage), "--output-filepath", str(z))
        log(f"[{platform}] " + out.replace("\n", f"\n[{platform}] "))
        if rc != 0 or not z.is_file():
            raise PackageError(f"blender_ext build failed for {platform} (rc {rc})")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    rc, out = run_blender_ext(blender_ext, "validate", str(z))
    log(f"[{platform}] validate {z.name}: {out}")
    if rc != 0:
        raise PackageError(f"blender_ext validate failed on {z} (rc {rc})")
    with zipfile.ZipFile(z) as zf:
        names = zf.namelist()
        zmanifest = tomllib.loads(zf.read(MANIFEST).decode())
    in_zip = sorted(n for n in names if n.startswith("wheels/"))
    expect = sorted(f"wheels/{p.name}" for p in wheels)
    if in_zip != expect or "__init__.py" not in names or zmanifest.get("platforms") != [platform]:
        raise PackageError(f"{z.name}: unexpected contents (wheels {in_zip}, expected {expect})")
    leaked = [n for n in names if exclude.test_path(n)]
    if leaked:
        raise PackageError(f"{z.name}: excluded paths were packaged: {leaked[:5]}")
    return z


def build(out_dir, platforms, pythons, cache_root):
    blender_ext = find_blender_ext()
    bext = load_module(blender_ext)
    manifest_text = (ROOT / MANIFEST).read_text()
    manifest = tomllib.loads(manifest_text)
    exclude = bext.PathPatternMatch(manifest.get("build", {}).get("paths_exclude_pattern", []))

    log(f"Ovtigre {manifest['version']}: platforms {', '.join(platforms)}; Python {', '.join(pythons)}")
    log(f"Blender extension tool: {blender_ext}")
    wheels, skipped = collect_wheels(platforms, pythons, cache_root)
    if not wheels:
        raise PackageError("no platform has a complete set of wheels")

    built_platforms = [p for p in platforms if p in wheels]
    out_dir.mkdir(parents=True, exist_ok=True)
    zips = [build_one(blender_ext, exclude, manifest_text, p, wheels[p], out_dir) for p in built_platforms]

    log("")
    if skipped:
        log("Skipped (no wheel available for this platform/Python):")
        for platform, py, missing in skipped:
            log(f"  {platform} cp{py.replace('.', '')}: " + "; ".join(missing))
    if any(p.startswith("macos") for p in built_platforms):
        log("Note: embreex's macOS wheels need macOS 13 or newer.")
    log("Built:")
    for z in zips:
        log(f"  {z}  ({z.stat().st_size / 1e6:.1f} MB)")
    return zips


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="dist", help="output directory (default: dist)")
    env_platforms = os.environ.get("OVTIGRE_PACKAGE_PLATFORMS", "")
    ap.add_argument("--platforms", nargs="+", metavar="PLATFORM",
                    default=[p for p in re.split(r"[,\s]+", env_platforms) if p] or list(PLATFORM_TAGS),
                    help="Blender platforms to build: " + ", ".join(PLATFORM_TAGS)
                    + " (default: all, or $OVTIGRE_PACKAGE_PLATFORMS)")
    ap.add_argument("--python-versions", nargs="+", default=list(PYTHON_VERSIONS), metavar="X.Y",
                    help="Python versions to bundle wheels for (default: %(default)s)")
    ap.add_argument("--cache", default=os.environ.get("OVTIGRE_WHEEL_CACHE", str(ROOT / "build" / "wheels")),
                    help="wheel download cache (default: build/wheels, or $OVTIGRE_WHEEL_CACHE)")
    args = ap.parse_args(argv)

    platforms = []
    for p in args.platforms:
        for q in p.split(","):
            if q and q not in PLATFORM_TAGS:
                ap.error(f"unknown platform {q!r}; choose from {', '.join(PLATFORM_TAGS)}")
            if q and q not in platforms:
                platforms.append(q)
    out_dir = Path(args.out)
    if not out_dir.is_absolute():
        out_dir = Path.cwd() / out_dir
    try:
        build(out_dir.resolve(), platforms, args.python_versions, Path(args.cache).resolve())
    except PackageError as ex:
        code = ex.args[1] if len(ex.args) > 1 else 1
        print(f"package: ERROR: {ex.args[0]}", file=sys.stderr, flush=True)
        return code
    return 0


if __name__ == "__main__":
    sys.exit(main())
