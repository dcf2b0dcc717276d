"""Plate tests of real data: trials, cleaning that reports what it removed, intervals by a
bootstrap over trials, the k_c verdict from that interval, negative moduli and unit checks."""

from __future__ import annotations

import numpy as np
import pytest

from jaxterra.instruments import (
    PlateTrial,
    bevameter,
    check_moduli_units,
    clean_trial,
    plate_reduction,
    plate_trials,
    remove_glitches,
    remove_repeated_readouts,
    remove_zero_offset,
)

TRUE = dict(k_c=2.0e4, k_phi=8.0e5, n=0.9)  # N/m^(n+1), N/m^(n+2), -


def _trials(widths, per_width=8, between=0.25, within=0.02, seed=0, points=25):
    """Trials with a shared deviation exp(between g) of the modulus each (sd of log p between
    trials ``between``, as measured in real plate tests) and reading noise ``within``."""
    rng = np.random.default_rng(seed)
    out = []
    for b in widths:
        for _ in range(per_width):
            z = np.linspace(0.004, 0.06, points)
            k = (TRUE["k_c"] / b + TRUE["k_phi"]) * np.exp(between * rng.standard_normal())
            p = k * z ** TRUE["n"] * np.exp(within * rng.standard_normal(points))
            out.append(PlateTrial(b, z, p, len(out)))
    return out


def test_close_plates_do_not_determine_k_c():
    trials = _trials([0.10, 0.11])
    red = plate_reduction(trials, clean=False, n_boot=300)
    assert not red.k_c_determined and red.k_c is None
    assert "interval over trials contains 0" in red.reason
    # the readings taken as independent claim far more than the trials support
    b = np.concatenate([np.full(t.sinkage.size, t.width) for t in trials])
    z = np.concatenate([t.sinkage for t in trials])
    p = np.concatenate([t.pressure for t in trials])
    naive = bevameter(b, z, p)
    boot_w = red.ci95[1][1] - red.ci95[1][0]
    assert boot_w > 3.0 * (naive.ci95[1][1] - naive.ci95[1][0])
    assert "k_c not determined" in str(red)


def _inject(trials):
    """Real-data defects: a 3 mm zero offset, a 150 mm glitch, a frozen readout, an unloading
    branch."""
    out = list(trials)
    t = out[0]
    out[0] = PlateTrial(t.width, t.sinkage + 0.003, t.pressure, t.trial)
    t = out[1]
    z = t.sinkage.copy()
    z[10] += 0.15
    out[1] = PlateTrial(t.width, z, t.pressure, t.trial)
    t = out[9]
    z, p = t.sinkage.copy(), t.pressure.copy()
    z[12:15] = z[11]
    out[9] = PlateTrial(t.width, z, p, t.trial)
    t = out[10]
    out[10] = PlateTrial(t.width, np.concatenate([t.sinkage, t.sinkage[-1] - [0.002, 0.004]]),
                         np.concatenate([t.pressure, t.pressure[-1] * np.array([0.5, 0.1])]),
                         t.trial)
    return out


def test_cleaned_reduction_recovers_the_truth_and_says_what_it_removed():
    trials = _inject(_trials([0.05, 0.20], between=0.1))
    red = plate_reduction(trials, n_boot=300)
    text = "\n".join(red.removed)
    import re
    offset = float(re.search(r"trial 0: zero offset of ([0-9.]+) mm", text).group(1))
    assert offset == pytest.approx(3.0, abs=0.3)  # reading noise 2 %
    glitch = float(re.search(r"trial 1: 1 glitches removed .* up to ([0-9.]+) mm", text).group(1))
    assert glitch == pytest.approx(150.0, abs=5.0)
    assert "trial 9: 3 repeated readouts removed" in text
    assert "trial 10: 2 readings off the loading branch removed" in text
    assert red.k_c_determined
    for k, name in enumerate(("k_c", "k_phi", "n")):
        lo, hi = red.ci95[k]
        assert lo <= TRUE[name] <= hi, (name, red.ci95[k])
    # uncleaned, the glitch and the offset move the estimate
    raw = plate_reduction(trials, clean=False, n_boot=50)
    assert abs(raw.n - TRUE["n"]) > abs(red.n - TRUE["n"])


def test_each_cleaning_step_alone():
    z = np.linspace(0.005, 0.05, 20)
    p = 1e6 * z**0.9
    t = PlateTrial(0.1, z + 0.004, p, "a")
    fixed, notes = remove_zero_offset(t)
    np.testing.assert_allclose(fixed.sinkage, z, atol=2e-5)
    assert notes and "4.00 mm" in notes[0]
    assert remove_zero_offset(PlateTrial(0.1, z, p, "b"))[1] == []
    zz = z.copy()
    zz[7] = 0.3
    assert remove_glitches(PlateTrial(0.1, zz, p, "c"))[0].sinkage.size == 19
    zz = z.copy()
    zz[4:6] = zz[3]
    assert remove_repeated_readouts(PlateTrial(0.1, zz, p, "d"))[0].sinkage.size == 18
    assert clean_trial(PlateTrial(0.1, z, p, "e"))[1] == []


def test_negative_k_c_is_flagged():
    trials = _trials([0.10, 0.12], between=0.3, seed=4)
    red = plate_reduction(trials, clean=False, n_boot=100)
    flagged = [f for f in red.flags if "negative" in f]
    assert (red.estimate[0] < 0) == bool(flagged)
    # force it: widths swapped make k_c negative
    swapped = [PlateTrial(0.30 if t.width == 0.05 else 0.05, t.sinkage, t.pressure, t.trial)
               for t in _trials([0.05, 0.30], between=0.01)]
    red = plate_reduction(swapped, clean=False, n_boot=50)
    assert red.estimate[0] < 0 and any("k_c" in f and "negative" in f for f in red.flags)
    assert not red.k_c_determined


def test_units_are_checked():
    z = np.linspace(0.005, 0.05, 10)
    p = 1e6 * z**0.9
    with pytest.raises(ValueError, match="in mm"):
        plate_trials(0.1, z * 1e3, p, 0)
    with pytest.raises(ValueError, match="in kPa"):
        plate_trials(0.1, z, p / 1e3, 0)
    with pytest.raises(ValueError, match="kN"):
        check_moduli_units(0.99, 1528.43, 1.1, 0.1)
    check_moduli_units(0.99e3, 1528.43e3, 1.1, 0.1)
    got = plate_trials([0.1] * 4 + [0.2] * 4, np.tile(z[:4], 2), np.tile(p[:4], 2),
                       ["a"] * 4 + ["b"] * 4)
    assert [t.trial for t in got] == ["a", "b"] and got[1].width == 0.2
