"""Figures of Monte-Carlo sweeps: go/no-go probability maps, histograms, sensitivity bars."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from .. import status as _status

__all__ = ["go_probability_map", "histograms", "sensitivity_bars"]

_STRENGTH_ORDER = ("k_phi", "c", "k_c", "phi", "n", "K")
_UNITS = {"k_phi": "[N/m^(n+2)]", "c": "[Pa]", "k_c": "[N/m^(n+1)]", "phi": "[rad]",
          "n": "[-]", "K": "[m]"}


def _used(result) -> np.ndarray:
    st = result.columns.get("status")
    n = len(result.columns["index"])
    return np.ones(n, bool) if st is None else np.asarray(st) == _status.CONVERGED


def go_probability_map(result, strength: str | None = None, *, slope: str = "slope",
                       bins: tuple[int, int] = (12, 10), min_count: int = 5) -> Figure:
    """Probability of go (peak DP/W > sin slope) binned over slope x a soil strength.

    Parameters
    ----------
    result : :class:`jaxterra.sweep.SweepResult` with columns ``go``, ``slope`` and the
        strength parameter (sample the slope, e.g. uniformly, to fill the map)
    strength : input column on the vertical axis (default: the first sampled, non-constant
        one of k_phi, c, k_c, phi, n, K)
    slope : slope column [rad] (shown in degrees)
    bins : number of bins (slope, strength)
    min_count : bins with fewer converged samples are left blank
    """
    cols = result.columns
    used = _used(result)
    if strength is None:
        for k in _STRENGTH_ORDER:
            if k in cols and np.ptp(cols[k]) > 0:
                strength = k
                break
        else:
            raise ValueError("go_probability_map: no sampled soil strength parameter; "
                             "pass strength=")
    if "go" not in cols:
        raise ValueError("go_probability_map: the sweep has no 'go' column (add metric 'go')")
    s = np.degrees(np.asarray(cols[slope], float)[used])
    y = np.asarray(cols[strength], float)[used]
    go = np.asarray(cols["go"], float)[used]
    se = np.linspace(s.min(), s.max() + 1e-12, bins[0] + 1)
    ye = np.linspace(y.min(), y.max() + 1e-12 * max(1.0, abs(y.max())), bins[1] + 1)
    n, _, _ = np.histogram2d(s, y, bins=(se, ye))
    k, _, _ = np.histogram2d(s, y, bins=(se, ye), weights=go)
    p = np.where(n >= min_count, k / np.maximum(n, 1), np.nan)
    fig = Figure(figsize=(6, 4.5), layout="constrained")
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(se, ye, p.T, vmin=0.0, vmax=1.0, cmap="RdYlGn", shading="flat")
    fig.colorbar(mesh, ax=ax, label="P(go)")
    ax.set_xlabel("slope [deg]")
    ax.set_ylabel(f"{strength} {_UNITS.get(strength, '')}".strip())
    from ._units import failed_note

    note = failed_note(cols["status"], "samples") if "status" in cols else ""
    ax.set_title("go/no-go probability (peak DP/W > sin slope)"
                 + (f"\n{note}, left out" if note else ""), fontsize=10)
    return fig


def histograms(result, columns: list[str] | None = None, *, bins: int = 40) -> Figure:
    """Histograms of output columns over converged samples (one panel per column and slip).

    Each panel's x axis carries the metric's unit; samples that did not converge are left out
    and counted in the figure's title. Tractive efficiencies are shown only where defined
    (DP > 0, so in [0, 1]); a required slip is shown only for samples that climb.
    """
    from ._units import defined_efficiency, failed_note, label

    cols = result.columns
    used = _used(result)
    if columns is None:
        columns = [k for k in result.outputs if k != "status"]
    slips = result.manifest.get("slips") or []
    panels = []
    for name in columns:
        a = np.asarray(cols[name])[used]
        if name == "tractive_efficiency":
            a = defined_efficiency(a)
        if name == "required_slip" and "go" in cols:
            a = np.where(np.asarray(cols["go"])[used].astype(bool), a.astype(float), np.nan)
        if a.ndim == 1:
            panels.append((name, name, a))
        else:
            flat = a.reshape(a.shape[0], -1)
            for j in range(flat.shape[1]):
                lab = f"i={slips[j]:g}" if len(slips) == flat.shape[1] else str(j)
                panels.append((f"{name} [{lab}]", name, flat[:, j]))
    ncol = min(3, max(1, len(panels)))
    nrow = max(1, math.ceil(len(panels) / ncol))
    fig = Figure(figsize=(4 * ncol, 3 * nrow + 0.4), layout="constrained")
    for j, (title, name, a) in enumerate(panels):
        ax = fig.add_subplot(nrow, ncol, j + 1)
        if a.dtype == bool:
            ax.bar(["no-go", "go"], [np.sum(~a), np.sum(a)], color=["tab:red", "tab:green"])
            ax.set_xlabel(name)
        else:
            a = a.astype(float)
            fin = np.isfinite(a)
            ax.hist(a[fin], bins=bins, color="tab:blue")
            ax.set_xlabel(label(name))
            if (~fin).any():
                title += f" ({int((~fin).sum())} undefined)"
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("samples")
    note = failed_note(cols["status"], "samples") if "status" in cols else ""
    fig.suptitle(f"{int(used.sum())} converged samples" + (f"; {note}" if note else ""),
                 fontsize=10)
    return fig


def sensitivity_bars(sens, metric: str | None = None, *, scaled: bool = True,
                     labels: list[str] | None = None) -> Figure:
    """Horizontal bars of d(mean metric)/d(parameter) for every distribution parameter.

    Parameters
    ----------
    sens : :class:`jaxterra.sweep.Sensitivities`
    metric : which metric (default: the peak DP/W if present, else the first); a per-slip
        metric shows one bar per slip
    scaled : multiply each gradient by :meth:`Sensitivities.scale` (``|value|``; 1 for a
        log-normal's mu): the change of the mean for a 100 % relative change of the
        parameter, comparable across units; infinite parameters (open truncation bounds) are
        left out
    labels : legend labels of the elements of a per-slip metric (e.g. ``["i=0.1", ...]``)
    """
    if metric is None:
        metric = ("peak_drawbar_pull_coefficient" if "peak_drawbar_pull_coefficient"
                  in sens.gradient else next(iter(sens.gradient)))
    rows = []
    for var, per_p in sens.gradient[metric].items():
        for p, g in per_p.items():
            if not math.isfinite(sens.parameters[var][p]):
                continue
            g = np.atleast_1d(np.asarray(g, float)) * (sens.scale(var, p) if scaled else 1.0)
            if np.all(g == 0):
                continue
            rows.append((f"{var}.{p}", g))
    rows.sort(key=lambda r: float(np.max(np.abs(r[1]))))
    fig = Figure(figsize=(6, 0.35 * max(len(rows), 3) + 1.2), layout="constrained")
    ax = fig.add_subplot()
    if rows:
        width = np.stack([g for _, g in rows])  # (rows, elements)
        ne = width.shape[1]
        h = 0.8 / ne
        y = np.arange(len(rows))
        for e in range(ne):
            lab = None if ne == 1 else (labels[e] if labels and e < len(labels)
                                        else f"element {e}")
            ax.barh(y + (e - (ne - 1) / 2) * h, width[:, e], height=h, label=lab)
        ax.set_yticks(y, [r[0] for r in rows])
        if ne > 1:
            ax.legend(fontsize=8)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("d mean / d param" + (" x |param|" if scaled else ""))
    ax.set_title(f"sensitivities of mean {metric}", fontsize=10)
    return fig
