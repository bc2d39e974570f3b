"""A lightmapped frame against Mitsuba 3 (image space): the baked indirect light closes most
of the gap between direct light alone and the path tracer."""

from __future__ import annotations

import argparse

import numpy as np
from conftest import ROOT

CORNELL = ROOT / "samples" / "scenes" / "cornell.toml"


def test_lightmapped_frame_is_close_to_mitsuba_and_far_closer_than_direct_light(tmp_path):
    from shadergen.bench.lightmap_image import BENCHMARK

    parser = argparse.ArgumentParser()
    BENCHMARK.add_arguments(parser)
    result = BENCHMARK.run(parser.parse_args([
        "--scene", str(CORNELL), "--size", "48x36", "--resolution", "16", "--photons", "40000",
        "--gather", "32", "--spp", "128", "--cache-dir", str(tmp_path)]))
    rows = {(r["gi"], r["reconstruction"]): r for r in result.rows}
    direct = rows["none", None]
    assert direct["rel_bias"] < -0.15      # the walls' bounce light is missing
    for method in ("linear", "geomerics", "zh3"):
        lit = rows["lightmap", method]
        assert lit["rel_rmse"] < 0.6 * direct["rel_rmse"], (method, lit, direct)
        assert abs(lit["rel_bias"]) < 0.08, (method, lit)
    assert result.extra["reference_noise"] < 0.05
    assert len(list(tmp_path.glob("*.npy"))) == 2   # both Mitsuba halves cached
    again = BENCHMARK.run(parser.parse_args([
        "--scene", str(CORNELL), "--size", "48x36", "--resolution", "8", "--photons", "2000",
        "--gather", "4", "--spp", "128", "--cache-dir", str(tmp_path)]))
    assert "cached" in again.notes[1] and np.isfinite(again.rows[1]["rel_rmse"])
