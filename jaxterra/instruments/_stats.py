"""Statistics shared by the instrument reductions: Student t quantiles and the least-squares
covariance (see :mod:`jaxterra.instruments`)."""


from __future__ import annotations

import math

import numpy as np

__all__ = ["t_quantile_975"]

_Z975 = 1.959963984540054


def t_quantile_975(dof: int) -> float:
    """Two-sided 95 % Student t quantile t_(0.975, dof), Cornish-Fisher series [5]_.

    Relative error below 5e-5 for dof >= 7; tabulated exact values for dof 1-6.
    """
    if dof < 1:
        return math.inf
    exact = {1: 12.706204736174707, 2: 4.302652729749464, 3: 3.182446305284263,
             4: 2.7764451051977987, 5: 2.5705818366147395, 6: 2.4469118487916806}
    if dof in exact:
        return exact[dof]
    z, v = _Z975, float(dof)
    return (z + (z**3 + z) / (4 * v) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * v**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * v**3)
            + (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / (92160 * v**4))


def _covariance(jac, resid, n_par):
    n = resid.shape[0]
    dof = n - n_par
    rss = float(np.sum(np.asarray(resid) ** 2))
    s2 = rss / dof if dof > 0 else math.inf
    jac = np.asarray(jac, dtype=float)
    # column scaling first: the moduli and the exponent differ by many orders of magnitude
    scale = np.linalg.norm(jac, axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    js = jac / scale
    cov = s2 * np.linalg.pinv(js.T @ js) / np.outer(scale, scale)
    return cov, dof, rss


