"""The examples run (shortened), and their numbers are those of the library."""
import sys

import numpy as np
import pytest

from conftest import ROOT, fmu_path

sys.path.insert(0, str(ROOT / "examples"))
import own_loop  # noqa: E402
import paper_figures  # noqa: E402
import realistic_day  # noqa: E402

MODELS = ["Orbit", "GeomagneticField", "AttitudeProfile", "EarthSensor", "Magnetometer",
          "AttitudeDetermination"]


@pytest.fixture(scope="module", autouse=True)
def fmus():
    return [fmu_path(m) for m in MODELS]


def test_paper_figures_cosimulation_equals_library(tmp_path):
    results = paper_figures.run(inclinations=(51.6, 97.5), axes=("x", "y"), points=72, out_dir=tmp_path)
    assert len(results) == 4
    for (axis, inc), r in results.items():
        ok = r["valid"].astype(bool)
        assert ok.sum() > 50
        e_sep, e_triad = paper_figures.library_errors(inc, axis, r["u"][ok])
        np.testing.assert_allclose(r["sep"][ok], e_sep, atol=1e-9)      # degrees
        np.testing.assert_allclose(r["triad"][ok], e_triad, atol=1e-9)
        assert 0.5 < np.abs(r["triad"][ok]).max() < 5.0                 # a 5 % error shows
    assert (tmp_path / "fig2_yaw_error_scale_x.png").stat().st_size > 10_000
    assert (tmp_path / "fig3_yaw_error_scale_y.png").stat().st_size > 10_000
    assert len(paper_figures.summary(results)) == 5


def test_realistic_day_runs_and_onboard_igrf_beats_dipole(tmp_path):
    results = realistic_day.run(hours=1.0, step=30.0, out_dir=tmp_path)
    dipole, igrf = results["onboard dipole"], results["onboard IGRF-14"]
    assert igrf["triad_rms_deg"] < dipole["triad_rms_deg"]
    assert 0.9 < igrf["inside_3sigma"] <= 1.0
    assert (tmp_path / "yaw_error_day.png").exists()


def test_own_loop_example_matches_library():
    rows = np.array(own_loop.run(step=300.0))
    u = np.radians(rows[:, 1])
    # own_loop uses the FMU's default yaw mode (atan2): compare with the library in that mode
    from satfmu import vectorized
    yaw, pitch, roll = (np.full(len(u), np.radians(a)) for a in (5.0, 3.0, 4.0))
    a_O = vectorized.paper_dipole_O(u, np.full(len(u), np.radians(51.6)), 1.0)
    b_B = np.einsum("nij,nj->ni", vectorized.dcm_from_euler321(yaw, pitch, roll), a_O)
    b_B[:, 0] *= 1.05
    out = vectorized.determine(pitch, roll, b_B, a_O, np.ones(len(u)))
    np.testing.assert_allclose(rows[:, 2], np.degrees(out["yaw"] - yaw), atol=1e-9)
    np.testing.assert_allclose(rows[:, 3], np.degrees(out["triad_yaw"] - yaw), atol=1e-9)
