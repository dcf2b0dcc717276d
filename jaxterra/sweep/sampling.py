"""Reproducible sampling: a Gaussian copula over named marginal distributions.

Sample ``k`` of a sweep is a pure function of the seed and of ``k`` alone:

1. ``key_k = jax.random.fold_in(prng_key(seed), k)`` (:func:`prng_key`: the full 64-bit seed)
2. ``eps = jax.random.normal(key_k, (d,))``, one standard normal per random variable
   (variables with a :class:`~jaxterra.sweep.Fixed` distribution take none);
3. ``z = L eps`` with ``L`` the Cholesky factor of the correlation matrix R of the latent
   normals (identity when no correlation is given): the Gaussian copula;
4. ``x_j = F_j(z_j)``: each variable's marginal transform (see
   :mod:`jaxterra.sweep.distributions`).

So a sample does not depend on the chunk it falls in, on the chunk size, on the number of
devices or hosts, or on the order in which chunks run. (Up to floating-point rounding: XLA may
fuse the same per-sample arithmetic differently in differently shaped programs, which can
move a float32 result by an ulp; in the sweeps tested, runs with different chunk sizes and
device counts agreed bit for bit, and every step avoids batch-size-dependent reductions.)

R is the correlation of the latent normals; for normal marginals it is the correlation of the
variables themselves, for others (log-normal, uniform, truncated) the rank correlation is the
same monotone function of R as for any Gaussian copula (Spearman's rho = 6/pi arcsin(R/2)).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .distributions import Distribution, Fixed

__all__ = ["SampleSpec"]


@dataclasses.dataclass(frozen=True)
class SampleSpec:
    """Named input variables with marginal distributions and an optional correlation.

    Parameters
    ----------
    variables : mapping name -> :class:`~jaxterra.sweep.Distribution` (or a number, meaning
        :class:`~jaxterra.sweep.Fixed`); the order fixes the latent dimensions
    correlated : names of the variables that ``correlation`` refers to, in its row order
    correlation : correlation matrix [-] of the latent normals of ``correlated``; symmetric,
        unit diagonal, positive definite

    Raises
    ------
    ValueError if a correlated name is unknown or fixed, or the matrix is not a valid
    correlation matrix.
    """

    variables: Mapping[str, Distribution]
    correlated: Sequence[str] = ()
    correlation: Any = None

    def __post_init__(self) -> None:
        vs = {}
        for name, d in dict(self.variables).items():
            if not isinstance(d, Distribution):
                d = Fixed(float(d))
            vs[name] = d
        object.__setattr__(self, "variables", vs)
        object.__setattr__(self, "correlated", tuple(self.correlated))
        if self.correlation is None:
            if self.correlated:
                raise ValueError("correlation.matrix is missing for correlation.names")
            return
        R = np.asarray(self.correlation, dtype=float)
        m = len(self.correlated)
        if R.shape != (m, m):
            raise ValueError(
                f"correlation.matrix has shape {R.shape}; expected ({m}, {m}) for names "
                f"{list(self.correlated)}"
            )
        if len(set(self.correlated)) != m:
            raise ValueError(f"correlation.names = {list(self.correlated)} has duplicates")
        for name in self.correlated:
            if name not in vs:
                raise ValueError(
                    f"correlation.names: {name!r} is not a sampled variable; known: {list(vs)}"
                )
            if not vs[name].random:
                raise ValueError(f"correlation.names: {name!r} is fixed, it cannot be correlated")
        if not np.all(np.isfinite(R)) or not np.allclose(R, R.T, atol=1e-12):
            raise ValueError("correlation.matrix must be finite and symmetric")
        if not np.allclose(np.diag(R), 1.0, atol=1e-12):
            raise ValueError(f"correlation.matrix diagonal = {np.diag(R).tolist()} must be 1")
        if np.any(np.abs(R) > 1.0):
            raise ValueError("correlation.matrix entries must lie in [-1, 1]")
        try:
            np.linalg.cholesky(R)
        except np.linalg.LinAlgError:
            raise ValueError("correlation.matrix is not positive definite") from None
        object.__setattr__(self, "correlation", R)

    # ------------------------------------------------------------------ structure
    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.variables)

    @property
    def random_names(self) -> tuple[str, ...]:
        """The variables that take a latent normal, in latent order."""
        return tuple(n for n, d in self.variables.items() if d.random)

    def cholesky(self) -> np.ndarray:
        """Cholesky factor L (d x d, float64) of the full latent correlation matrix."""
        rn = self.random_names
        d = len(rn)
        R = np.eye(d)
        if self.correlation is not None:
            pos = [rn.index(n) for n in self.correlated]
            R[np.ix_(pos, pos)] = self.correlation
        return np.linalg.cholesky(R)

    def distributions(self) -> dict[str, Distribution]:
        """The distributions (a pytree: the argument differentiated by sensitivities)."""
        return dict(self.variables)

    # ------------------------------------------------------------------ sampling
    def sample_one(self, key, index, distributions=None, cholesky=None) -> dict[str, Any]:
        """Sample number ``index`` (a traced integer) as a dict name -> scalar.

        Parameters
        ----------
        key : ``prng_key(seed)``
        index : global sample index (int32/uint32 scalar, may be traced)
        distributions : the distributions to use (default: this spec's; pass traced ones to
            differentiate)
        cholesky : latent Cholesky factor (default :meth:`cholesky`)
        """
        dists = self.variables if distributions is None else distributions
        dtype = jnp.result_type(float)
        rn = self.random_names
        out: dict[str, Any] = {}
        if rn:
            k = jax.random.fold_in(key, index)
            eps = jax.random.normal(k, (len(rn),), dtype=dtype)
            if self.correlation is not None:
                L = jnp.asarray(self.cholesky() if cholesky is None else cholesky, dtype=dtype)
                # z = L eps written out as scalar multiply-adds in a fixed order: a matrix
                # product under vmap becomes a batched dot whose summation order (and so
                # the last bits in float32) depends on the batch size, i.e. on the chunk size
                d = len(rn)
                rows = []
                for i in range(d):
                    acc = L[i, 0] * eps[0]
                    for j in range(1, i + 1):  # L is lower triangular
                        acc = acc + L[i, j] * eps[j]
                    rows.append(acc)
                z = jnp.stack(rows)
            else:
                z = eps
        for name in self.variables:
            d = dists[name]
            if self.variables[name].random:
                out[name] = jnp.asarray(d.transform(z[rn.index(name)]), dtype=dtype)
            else:
                out[name] = jnp.asarray(d.value, dtype=dtype)
        return out

    def sample(self, seed: int, indices) -> dict[str, np.ndarray]:
        """Samples ``indices`` (concrete) as NumPy columns; for inspection and tests."""
        key = prng_key(seed)
        idx = jnp.asarray(np.asarray(indices), dtype=jnp.uint32)
        out = jax.jit(jax.vmap(lambda i: self.sample_one(key, i)))(idx)
        return {k: np.asarray(v) for k, v in out.items()}


# ---------------------------------------------------------------------------- the seed
SEED_MAX = 2**64 - 1


def check_seed(seed, where: str = "seed") -> int:
    """``seed`` as a Python int; ``ValueError`` naming ``where`` unless it is an integer in
    [0, 2**64 - 1] (a bool, a float or a string is refused, not rounded)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"{where} = {seed!r} is not an integer; valid range [0, 2**64 - 1]")
    if not 0 <= int(seed) <= SEED_MAX:
        raise ValueError(f"{where} = {seed!r} is outside the valid range [0, 2**64 - 1]")
    return int(seed)


def prng_key(seed: int):
    """The threefry key of a 64-bit seed: ``[seed >> 32, seed & 0xFFFFFFFF]`` (uint32).

    It equals ``jax.random.PRNGKey(seed)`` for every seed below 2**32, and for every seed
    with ``jax_enable_x64``; without x64, ``PRNGKey`` keeps only the low 32 bits, so that
    seeds ``s`` and ``s + 2**32`` would give the same samples. With another default PRNG
    implementation, seeds >= 2**32 are refused.
    """
    seed = check_seed(seed)
    if seed < 2**32:
        return jax.random.PRNGKey(seed)
    if jax.config.jax_default_prng_impl != "threefry2x32":
        raise ValueError(f"seed = {seed} >= 2**32 needs the threefry2x32 PRNG; the default is "
                         f"{jax.config.jax_default_prng_impl}")
    return jnp.asarray(np.array([seed >> 32, seed & 0xFFFFFFFF], dtype=np.uint32))
