"""Measured data as real files come: trial ids, extra columns kept aside, BOM / CRLF / Latin-1,
inf refused naming file, row and column; the lateral force and slip angle fields; the fit
keeping its model."""

from __future__ import annotations

import dataclasses

import jax.numpy as jnp
import numpy as np
import pytest

from jaxterra.fit import MeasuredTest, Prediction, fit_soil, load_csv, stack_tests
from jaxterra.fit.problem import SteadyModel

BODY = "slip,drawbar_pull,load,trial\n0.1,100,1000,A\n0.2,150,1000,A\n0.3,170,1000,B\n"


def test_bom_crlf_and_latin1_are_read(tmp_path):
    p = tmp_path / "bom.csv"
    p.write_bytes(b"\xef\xbb\xbf" + BODY.replace("\n", "\r\n").encode())
    t = load_csv(p)
    np.testing.assert_allclose(np.asarray(t.drawbar_pull), [100, 150, 170])
    np.testing.assert_array_equal(np.asarray(t.trial), [0, 0, 1])  # labels numbered
    assert t.notes == ()
    q = tmp_path / "latin1.csv"
    q.write_bytes(("# Versuch Nr. 3, Boden: Löss\n" + BODY).encode("latin-1"))
    t = load_csv(q)
    assert any("Latin-1" in n and "latin1.csv" in n for n in t.notes)
    r = tmp_path / "utf16.csv"
    r.write_bytes(BODY.encode("utf-16"))
    with pytest.raises(ValueError, match="utf16.csv"):
        load_csv(r)


def test_extra_columns_are_kept_aside_with_a_note(tmp_path):
    p = tmp_path / "extra.csv"
    p.write_text("slip,drawbar_pull,load,temperature_C,operator\n0.1,100,1000,21.5,kb\n"
                 "0.2,150,1000,22.0,kb\n")
    t = load_csv(p)
    np.testing.assert_allclose(t.extra_columns["temperature_c"], [21.5, 22.0])
    assert np.all(np.isnan(t.extra_columns["operator"]))
    assert any("temperature_c" in n and "operator" in n for n in t.notes)
    stacked = stack_tests([t, t])  # labels do not stop stacking
    assert np.shape(stacked.slip) == (2, 2)


def test_inf_is_an_error_naming_file_row_and_column(tmp_path):
    p = tmp_path / "inf.csv"
    p.write_text("slip,drawbar_pull,sinkage,load\n0.1,100,0.01,1000\n0.2,150,inf,1000\n")
    with pytest.raises(ValueError, match=r"inf.csv, line 3, column 'sinkage'"):
        load_csv(p)
    with pytest.raises(ValueError, match=r"MeasuredTest.sinkage\[1\] = inf"):
        MeasuredTest(slip=[0.1, 0.2], drawbar_pull=[1, 2], sinkage=[0.01, np.inf], load=10.0)
    with pytest.raises(ValueError, match="trial ids must be integers"):
        MeasuredTest(slip=[0.1], drawbar_pull=[1.0], load=10.0, trial=-1)


@dataclasses.dataclass(frozen=True)
class Side:
    """DP/W = mu i, F_y/W = nu i."""

    lateral: bool = True

    def __call__(self, p, t):
        lat = t.load * p["nu"] * t.slip if self.lateral else None
        return Prediction(t.load * p["mu"] * t.slip, jnp.nan, jnp.nan, 0, lat)


def test_lateral_force_is_fitted_when_the_model_predicts_it():
    s = np.array([0.1, 0.2, 0.4])
    t = MeasuredTest(slip=s, drawbar_pull=500 * s, lateral_force=200 * s, load=1000.0)
    res = fit_soil(t, ("mu", "nu"), start={"mu": 0.1, "nu": 0.1}, model=Side(),
                   bounds={"mu": (None, None), "nu": (None, None)})
    np.testing.assert_allclose(np.asarray(res.values), [0.5, 0.2], rtol=1e-5)
    assert res.quantities == ("drawbar_pull", "lateral_force")
    with pytest.raises(ValueError, match="predicts no lateral_force"):
        fit_soil(t, ("mu",), start={"mu": 0.1, "nu": 0.1}, model=Side(False),
                 bounds={"mu": (None, None)})
    fit_soil(t, ("mu",), start={"mu": 0.1, "nu": 0.1}, model=Side(False),
             bounds={"mu": (None, None)}, quantities=("drawbar_pull",))
    assert np.isnan(Prediction(1.0, 2.0, 3.0).lateral_force or np.nan)


def test_slip_angle_reaches_steady_state_only_when_given(monkeypatch):
    import jaxterra
    seen = []

    class Op:
        drawbar_pull = sinkage = torque = jnp.zeros(1)
        status = 0

    def fake(soil, gear, load, slip, **kw):
        seen.append(kw)
        return Op()

    monkeypatch.setattr(jaxterra.steady, "steady_state", fake)
    m = SteadyModel()
    m(None, MeasuredTest(slip=[0.1], drawbar_pull=[1.0], load=10.0))
    m(None, MeasuredTest(slip=[0.1], drawbar_pull=[1.0], load=10.0, slip_angle=0.2))
    assert "slip_angle" not in seen[0]
    assert float(seen[1]["slip_angle"][0]) == pytest.approx(0.2)
    with pytest.raises(ValueError, match="slip_angle"):
        MeasuredTest(slip=[0.1], drawbar_pull=[1.0], load=10.0, slip_angle=2.0)


def test_fit_keeps_its_model_and_plot_redraws_with_it():
    from jaxterra.plot.fit import plot_fit
    s = np.array([0.1, 0.2, 0.4])
    t = MeasuredTest(slip=s, drawbar_pull=500 * s, lateral_force=200 * s, load=1000.0)
    model = Side()
    res = fit_soil(t, ("mu", "nu"), start={"mu": 0.1, "nu": 0.1}, model=model,
                   bounds={"mu": (None, None), "nu": (None, None)})
    assert res.model is model
    fig = plot_fit(res, t)  # would fail with the default steady-state model (no gear)
    line = fig.axes[0].lines[0]
    np.testing.assert_allclose(line.get_ydata(), 0.5 * line.get_xdata() / 100, rtol=1e-5)
