"""Makes this checkout importable as the package ``ovtigre`` (a symlink under build/)."""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PKG_DIR = ROOT / "build" / "pkgroot"


def install():
    PKG_DIR.mkdir(parents=True, exist_ok=True)
    link = PKG_DIR / "ovtigre"
    if not link.exists():
        try:
            link.symlink_to(ROOT, target_is_directory=True)
        except FileExistsError:
            pass
    for p in (str(PKG_DIR), str(ROOT / "tests")):
        if p not in sys.path:
            sys.path.insert(0, p)


install()
