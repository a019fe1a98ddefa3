"""The settings table: a setting declared once gives the core field, its checks and the command-line flag."""
import importlib.util
from dataclasses import fields, replace
from pathlib import Path

import pytest

from ovtigre.core import settings as st

ROOT = Path(__file__).resolve().parents[2]
DUMMY = st.Setting("dummy_strength", 0.5, "Dummy Strength", "A setting added for the test", min=0.0, max=2.0,
                   panel=st.SAMPLING, cli=True)


def _cli():
    spec = importlib.util.spec_from_file_location("ovtigre_cli", ROOT / "tools" / "ovtigre_cli.py")
    cli = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cli)
    return cli


def test_render_settings_are_the_table():
    assert [f.name for f in fields(st.RenderSettings)] == [s.name for s in st.core_fields()]
    defaults = st.RenderSettings()
    assert all(getattr(defaults, s.name) == s.default for s in st.core_fields())


def test_every_name_is_declared_once_per_side():
    for side in (st.blender_settings(), st.core_fields()):
        names = [s.name for s in side]
        assert len(names) == len(set(names))


def test_a_setting_added_to_the_table_reaches_the_core_and_the_command_line():
    table = st.SETTINGS + (DUMMY,)
    settings_class = st.make_render_settings(table)
    assert settings_class().dummy_strength == 0.5 and settings_class(dummy_strength=1.5).dummy_strength == 1.5
    for bad in (-0.1, 2.5):
        with pytest.raises(ValueError, match="dummy_strength"):
            settings_class(dummy_strength=bad)
    cli = _cli()
    parser = cli.argparse.ArgumentParser()
    cli.add_setting_flags(parser, [s for s in table if s.cli])
    assert parser.parse_args(["--dummy-strength", "1.25"]).dummy_strength == 1.25
    assert parser.parse_args([]).dummy_strength is None          # unset: the scene's value stays


@pytest.mark.parametrize("name,bad", [("method", "PHOTON_MAPPING"), ("samples", 0), ("max_bounces", -1),
                                      ("bounce_passes", st.MAX_BOUNCE_PASSES + 1), ("radiosity_rays", 0),
                                      ("filter_width", 10.5), ("radiosity_display", "FLAT")])
def test_the_core_refuses_what_the_table_refuses(name, bad):
    with pytest.raises(ValueError, match=name):
        replace(st.RenderSettings(), **{name: bad})


def test_a_bound_read_back_from_blender_as_float32_is_in_range():
    """Blender stores float properties as float32: its minimum filter width 0.01 reads back as
    0.0099999998, which is the bound itself, not below it."""
    import numpy as np

    from ovtigre.core.settings import SETTINGS
    width = next(s for s in SETTINGS if s.name == "filter_width")
    width.check(float(np.float32(width.min)))
    width.check(float(np.float32(width.max)))
    with pytest.raises(ValueError):
        width.check(0.5 * width.min)
