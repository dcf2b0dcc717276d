"""Uncertainty of a fit at its optimum: covariance, standard errors, 95 % intervals, R^2.

Two covariances of the unconstrained coordinates u, carried to physical units by the delta
method Cov(x) = D Cov(u) D, D = diag(dx/du) [1]:

* **readings** (every reading independent): Cov(u) = s^2 H^-1, H = J^T J, s^2 = RSS / (m - p),
  intervals u +- 1.96 se(u) (section 2.3 of [1]);
* **trials** (readings of one trial share its deviation): the cluster-robust ("sandwich")
  covariance [2] in its jackknife form (CR3 of [3]): Cov(u) = (G-1)/G H^-1 B H^-1,
  B = sum over trials g of s_g s_g^T, s_g = J_g^T (I - H_gg)^-1 r_g with the trial's leverage
  H_gg = J_g H^-1 J_g^T: the scatter between the G trials' score vectors, each taken as if the
  trial had been left out (the one-step leave-one-trial-out jackknife; the plain sandwich
  underestimates where few trials carry a parameter). Intervals u +- t_(0.975, G-1) se(u).
  It sees a deviation shared by a trial's readings, which the readings' covariance takes for
  as many independent pieces of information as there are readings. With no more trials than
  free parameters (G <= p) it falls back to the readings' covariance.

Gaussian priors (rows w (x_k - mu_k)/sd_k, w the data's noise level) enter H and, with
variance w^2, B. The eigen-decomposition uses the SVD of the column-scaled Jacobian, so its
small eigenvalues are resolved down to (30 eps)^2 of the largest in float32, as in float64.

References
----------
.. [1] Bates, D. M. and Watts, D. G. (1988). Nonlinear Regression Analysis and Its
       Applications. Wiley, section 2.3.
.. [2] Liang, K.-Y. and Zeger, S. L. (1986). Longitudinal data analysis using generalized
       linear models. Biometrika 73(1), 13-22 (the robust variance, their eq. 6);
       Cameron, A. C., Gelbach, J. B. and Miller, D. L. (2008). Bootstrap-based improvements
       for inference with clustered errors. Rev. Econ. Stat. 90(3), 414-427 (t_(G-1)
       quantiles).
.. [3] Bell, R. M. and McCaffrey, D. F. (2002). Bias reduction in standard errors for linear
       regression with multi-stage samples. Survey Methodology 28(2), 169-181 (the
       jackknife-form CR3 estimator).
"""

from __future__ import annotations

import jax.numpy as jnp

from .problem import _parts

__all__: list[str] = []

_Z95 = 1.959963984540054
_T_EXACT = (12.706204736174707, 4.302652729749464, 3.182446305284263, 2.7764451051977987,
            2.5705818366147395, 2.4469118487916806)


def t975(dof):
    """Two-sided 95 % Student t quantile t_(0.975, dof) (traced): exact for dof 1-6, the
    Cornish-Fisher series (Abramowitz & Stegun 26.7.5, relative error < 5e-5) beyond."""
    v = jnp.maximum(jnp.asarray(dof, jnp.result_type(float)), 1.0)
    z = _Z95
    series = (z + (z**3 + z) / (4 * v) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * v**2)
              + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * v**3)
              + (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z)
              / (92160 * v**4))
    exact = jnp.asarray(_T_EXACT, v.dtype)[jnp.clip(jnp.round(v).astype(int) - 1, 0, 5)]
    return jnp.where(v < 6.5, exact, series)


def _flat(out, problem, k):
    return jnp.concatenate([p[k] for q in problem.quantities for p in out[q]])


def _finalize(problem, u, r, J, failures, u_start, tests, base):
    """Everything of a FitResult that is computed in JAX (vmappable), from the residuals r and
    Jacobian J at the optimum u (no model evaluation); data rows first, prior rows last."""
    out, _ = _parts(problem, None, tests, base)
    masks = _flat(out, problem, 2)
    m = masks.shape[0]
    r_d = r[:m]
    cost = 0.5 * jnp.sum(r * r)
    m_eff = jnp.sum(masks)
    trials = _flat(out, problem, 4) if problem.intervals == "trials" else None
    r2 = _r_squared(problem, r_d, out)
    fields = _uncertainty(problem, u, J, r, 0.5 * jnp.sum(r_d * r_d), m_eff, u_start, masks,
                          trials)
    return dict(params=problem.build(u, base), residuals=r_d, cost=cost, r_squared=r2,
                n_points=m_eff, model_failures=failures, **fields)


def _r_squared(problem, r, out):
    """R^2 per quantity from the residuals r split in the order of ``_residuals``."""
    pos = 0
    for q in problem.quantities:
        new = []
        for p in out[q]:
            new.append((r[pos:pos + p[1].size],) + tuple(p[1:4]))
            pos += p[1].size
        out[q] = new
    r2 = []
    for q in problem.quantities:
        ff = jnp.concatenate([p[3] for p in out[q]])
        rr = jnp.concatenate([p[0] for p in out[q]]) * ff
        yy = jnp.concatenate([p[1] for p in out[q]]) * ff
        mm = jnp.concatenate([p[2] for p in out[q]])
        w = problem.weights[problem.quantities.index(q)]
        nq = jnp.maximum(jnp.sum(mm), 1)
        mean = jnp.sum(jnp.where(mm, yy, 0.0)) / nq
        ss_tot = jnp.sum(jnp.where(mm, (yy - mean) ** 2, 0.0))
        ss_res = jnp.sum(jnp.where(mm, (rr / w) ** 2, 0.0))
        r2.append(1.0 - ss_res / jnp.where(ss_tot > 0, ss_tot, jnp.nan))
    return jnp.stack(r2)


def _sigma_tol(dtype):
    """Relative singular value below which a direction counts as undetermined: the float64
    threshold of the eigenvalues (1e3 eps64, i.e. 4.7e-7 on singular values), or 30 eps of
    the fit's dtype where that is coarser (float32: 3.6e-6)."""
    eps = float(jnp.finfo(dtype).eps)
    return max((1e3 * 2.220446049250313e-16) ** 0.5, 30.0 * eps)


def _scaled_svd(problem, u, J, u_start):
    """Eigen-decomposition of the column-scaled J^T J over the parameters not at a bound, from
    the SVD of the scaled J (parameters at a bound get a unit eigenvalue of their own)."""
    at_bound = jnp.stack([b.at_bound(u[k], u_start[k]) for k, b in enumerate(problem.bounds)])
    active = ~at_bound
    Ja = J * active[None, :]
    cn = jnp.sqrt(jnp.sum(Ja**2, 0))
    cn_safe = jnp.where(cn > 0, cn, 1.0)
    Js = Ja / cn_safe
    aug = jnp.concatenate([Js, jnp.diag(jnp.where(active, 0.0, 1.0).astype(Js.dtype))], 0)
    _, sv, Vt = jnp.linalg.svd(aug, full_matrices=False)
    both = active[:, None] & active[None, :]
    return at_bound, active, both, cn, cn_safe, Js, sv**2, Vt.T


def _cluster_meat(Js, r, masks, trials, m, As_inv):
    """``(B, G)``: sum over trials of s_g s_g^T, s_g = Js_g^T (I - H_gg)^-1 r_g (data rows;
    H = Js H^-1 Js^T, the jackknife's leverage correction) and the number of trials G with a
    measured reading (readings without an id are trials of their own)."""
    k = jnp.arange(m)
    tid = jnp.where(jnp.isnan(trials), -1.0 - k, trials)
    same = (tid[:, None] == tid[None, :]) & masks[:, None] & masks[None, :]
    Jd = Js[:m] * masks[:, None]
    lev = jnp.where(same, Jd @ As_inv @ Jd.T, 0.0)
    eye = jnp.eye(m, dtype=Js.dtype)
    # (I - H_gg)^-1 r_g for every trial at once: I - same * H is block diagonal
    r_adj = jnp.linalg.solve(eye - lev + 1e-10 * eye, jnp.where(masks, r[:m], 0.0))
    S = Jd * r_adj[:, None]
    B = S.T @ (same.astype(S.dtype) @ S)
    earlier = jnp.tril(same, -1)
    G = jnp.sum(masks & ~jnp.any(earlier, axis=1))
    return B, G


def _uncertainty(problem, u, J, r, cost_data, m_eff, u_start, masks, trials):
    """Standard errors, intervals, correlations and conditioning (module docstring)."""
    at_bound, active, both, cn, cn_safe, Js, lam, V = _scaled_svd(problem, u, J, u_start)
    w_act = jnp.sum(V**2 * active[:, None], 0) > 0.5
    lam_max = jnp.max(jnp.where(w_act, lam, 0.0))
    lam_min = jnp.min(jnp.where(w_act, lam, jnp.inf))
    cond = lam_max / jnp.maximum(lam_min, lam_max * jnp.finfo(u.dtype).eps)
    rcond = _sigma_tol(u.dtype) ** 2
    null = w_act & (lam <= rcond * lam_max)
    inv_lam = 1.0 / jnp.maximum(lam, rcond * lam_max + 1e-300)
    As_inv = (V * inv_lam) @ V.T
    p_act = jnp.sum(active)
    dof = jnp.maximum(m_eff - p_act, 1)
    s2 = 2.0 * cost_data / dof
    Cs = s2 * As_inv
    C_corr = As_inv
    quantile = jnp.asarray(_Z95, u.dtype)
    n_trials = jnp.zeros((), jnp.int32)
    m = masks.shape[0]
    if trials is not None:
        B, G = _cluster_meat(Js, r, masks, trials, m, As_inv)
        prior_rows = Js[m:]
        noise2 = jnp.asarray([w for *_, w in problem.priors] or [0.0], u.dtype) ** 2
        B = B + (prior_rows.T * noise2[:prior_rows.shape[0]]) @ prior_rows
        Gf = G.astype(u.dtype)
        robust = (Gf - 1.0) / jnp.maximum(Gf, 1.0) * (As_inv @ B @ As_inv)
        use = G > p_act
        Cs = jnp.where(use, robust, Cs)
        C_corr = Cs
        quantile = jnp.where(use, t975(Gf - 1.0), quantile)
        n_trials = jnp.where(use, G, 0).astype(jnp.int32)
    Cu = Cs / jnp.outer(cn_safe, cn_safe)
    in_null = jnp.any((jnp.abs(V) > 0.1) & null[None, :], axis=1) | (cn <= 0)
    se_u = jnp.sqrt(jnp.maximum(jnp.diag(Cu), 0.0))
    se_u = jnp.where(in_null & active, jnp.inf, se_u)
    dg = jnp.sqrt(jnp.diag(C_corr))
    corr = C_corr / jnp.outer(jnp.where(dg > 0, dg, 1.0), jnp.where(dg > 0, dg, 1.0))
    corr = jnp.where(both, corr, jnp.nan)
    x = problem.to_x(u)
    se_x = jnp.where(active, jnp.abs(problem.dx_du(u)) * se_u, jnp.nan)
    se_x = jnp.where(active & jnp.isinf(se_u), jnp.inf, se_x)
    ci_low, ci_high = _intervals(problem, u, se_u, active, quantile)
    return dict(values=x, std_errors=se_x, ci_low=ci_low, ci_high=ci_high, correlation=corr,
                at_bound=at_bound, condition_number=cond, eigenvalues=lam, eigenvectors=V,
                n_trials=n_trials, quantile=quantile)


def _intervals(problem, u, se_u, active, quantile):
    """95 % intervals u +- q se(u) mapped to x; the admissible range where undetermined."""
    z = jnp.minimum(quantile * se_u, 1e3)
    lo_x = jnp.where(active, problem.to_x(u - z), jnp.nan)
    hi_x = jnp.where(active, problem.to_x(u + z), jnp.nan)
    # a decreasing map would swap them (only (None, hi) bounds)
    ci_low, ci_high = jnp.minimum(lo_x, hi_x), jnp.maximum(lo_x, hi_x)
    # an undetermined parameter: the interval is the whole admissible range
    lo_b = jnp.asarray([-jnp.inf if b.lo is None else b.lo for b in problem.bounds], u.dtype)
    hi_b = jnp.asarray([jnp.inf if b.hi is None else b.hi for b in problem.bounds], u.dtype)
    ci_low = jnp.where(jnp.isinf(se_u), lo_b, ci_low)
    ci_high = jnp.where(jnp.isinf(se_u), hi_b, ci_high)
    return ci_low, ci_high
