"""Monte-Carlo mobility sweeps: millions of samples, chunked, sharded, resumable.

A sweep draws samples of soil parameters, running-gear dimensions, load and slope from named
distributions (:mod:`~jaxterra.sweep.distributions`, with correlations through a Gaussian
copula, :mod:`~jaxterra.sweep.sampling`), evaluates mobility metrics of each sample with the
physics of :func:`jaxterra.steady_state` (:class:`Mobility`), and writes the results chunk by
chunk to a columnar results directory (:mod:`~jaxterra.sweep.store`) from which a killed sweep
resumes. :func:`sensitivities` differentiates each metric's sample mean with respect to every
distribution parameter (pathwise gradients), and :func:`summarize` gives means and
probabilities with confidence intervals (:mod:`~jaxterra.sweep.stats`).

Quick start::

    import jaxterra as jt
    spec = jt.sweep.SweepSpec.from_json("sweep.json")        # or from_config(dict)
    result = jt.sweep.run_sweep(spec, "results/")            # resumes if interrupted
    result.summary()["metrics"]["go"]                        # probability + Wilson interval
    jt.sweep.sensitivities(spec, n_samples=4096).gradient

or on the command line: ``jaxterra sweep sweep.json --out results/``.

Reproducibility
---------------
Sample k is drawn from ``jax.random.fold_in(prng_key(seed), k)`` (the full 64-bit seed): the
same whatever the chunk size, the number of devices or hosts, and whether the sweep was
interrupted.

Devices and hosts
-----------------
Each chunk is one jit-compiled ``vmap`` over its samples, split evenly over all local devices
with ``jax.shard_map`` on a one-axis ``jax.sharding.Mesh`` (axis ``"samples"``); nothing else
changes between one CPU, several GPUs or forced host devices
(``XLA_FLAGS=--xla_force_host_platform_device_count=4``). Memory is bounded by ``chunk_size``.
On a multi-core CPU, exposing one XLA host device per core
(``XLA_FLAGS=--xla_force_host_platform_device_count=<cores>``, set before JAX is imported)
lets the sharding use every core: XLA:CPU runs one device's elementwise loops on one thread
(about 1.5x on a loaded 2-core machine; ``benchmarks/sweep.py`` does this).

Several hosts: start the same script on every host, call ``jax.distributed.initialize()``
(with ``coordinator_address``, ``num_processes`` and ``process_id``, or from the cluster's
environment on SLURM and the like) before anything else, and pass an ``out_dir`` on a
filesystem shared by all hosts::

    import jax
    jax.distributed.initialize()
    import jaxterra as jt
    result = jt.sweep.run_sweep(jt.sweep.SweepSpec.from_json("sweep.json"), "/shared/out")

Process p runs chunks p, p + P, p + 2P, ... (P = ``jax.process_count()``) on its own devices
and writes them; no collective communication is needed, chunks are independent, so a host that
fails can be restarted alone (it resumes its chunks). Every process returns the whole table
once all chunks are on disk. Results are identical to a single-host run.

Soil laws
---------
``Mobility(soil=template)`` (or ``spec_from_config(config, soil=template)``) runs every sample
on the template soil's laws, e.g. a user's own pressure-sinkage law; the laws' parameters are
sampled or fixed by dotted name like any soil field (``"pressure_sinkage.m"``), see
:mod:`~jaxterra.sweep.mobility`.

Modules
-------
:mod:`~jaxterra.sweep.spec` (:class:`SweepSpec`), :mod:`~jaxterra.sweep.config` (the JSON
format; checks in :mod:`~jaxterra.sweep.parse`), :mod:`~jaxterra.sweep.mobility` (the physics
model), :mod:`~jaxterra.sweep.run` (execution), :mod:`~jaxterra.sweep.pathwise`
(sensitivities), :mod:`~jaxterra.sweep.store` (the results directory).
"""

from . import distributions as distributions
from . import sampling as sampling
from . import stats as stats
from . import store as store
from .config import example_config as example_config
from .config import read_config as read_config
from .config import spec_from_config as spec_from_config
from .distributions import Distribution as Distribution
from .distributions import Fixed as Fixed
from .distributions import LogNormal as LogNormal
from .distributions import Normal as Normal
from .distributions import TruncatedNormal as TruncatedNormal
from .distributions import Uniform as Uniform
from .mobility import METRICS as METRICS
from .mobility import Mobility as Mobility
from .pathwise import Sensitivities as Sensitivities
from .pathwise import sensitivities as sensitivities
from .run import SweepResult as SweepResult
from .run import load_results as load_results
from .run import run_sweep as run_sweep
from .sampling import SampleSpec as SampleSpec
from .spec import SweepSpec as SweepSpec
from .stats import mean_interval as mean_interval
from .stats import summarize as summarize
from .stats import wilson_interval as wilson_interval
from .store import CorruptChunkWarning as CorruptChunkWarning
from .store import SweepLockedError as SweepLockedError

__all__ = [
    "CorruptChunkWarning", "SweepLockedError",
    "Distribution", "Fixed", "Normal", "LogNormal", "Uniform", "TruncatedNormal",
    "SampleSpec", "Mobility", "METRICS", "SweepSpec", "SweepResult", "Sensitivities",
    "run_sweep", "sensitivities", "load_results", "summarize", "mean_interval",
    "wilson_interval", "spec_from_config", "read_config", "example_config",
]
