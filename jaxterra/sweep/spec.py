"""What defines a sweep: :class:`SweepSpec`, and the protocol of its per-sample model.

Imports run one way: :mod:`~jaxterra.sweep.parse` (config validation) <- this module <-
:mod:`~jaxterra.sweep.config`, :mod:`~jaxterra.sweep.run`,
:mod:`~jaxterra.sweep.pathwise`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from typing import Any

import jax.numpy as jnp
import numpy as np

from .. import status as _status
from .mobility import Mobility
from .parse import spec_fields
from .sampling import SEED_MAX, SampleSpec, check_seed, prng_key  # noqa: F401

__all__ = ["SweepSpec", "check_seed", "prng_key"]


@dataclasses.dataclass(frozen=True)
class SweepSpec:
    """Everything that defines a sweep's results.

    Parameters
    ----------
    samples : what to sample (:class:`~jaxterra.sweep.SampleSpec`)
    model : the per-sample model: a :class:`~jaxterra.sweep.Mobility` (default) or any
        function ``model(x: dict[str, scalar]) -> dict[str, array]`` of one sample, traceable
        by JAX; an output named ``status`` (int32, :mod:`jaxterra.status`) marks samples to
        exclude from summaries. A sweep on soils with other laws: ``Mobility(soil=template)``
        (the template's laws; their parameters sampled by dotted name, "pressure_sinkage.m")
    n_samples : number of samples, > 0
    seed : the PRNG seed [-], an integer in [0, 2**64 - 1], used at its full width
        (:meth:`key`)
    chunk_size : samples per compiled batch, > 0; sets the memory bound (a chunk's inputs,
        intermediates and outputs live at once) and the granularity of resumption
    config : the JSON config this spec came from (recorded in the manifest), or None
    """

    samples: SampleSpec
    model: Any = None
    n_samples: int = 1000
    seed: int = 0
    chunk_size: int = 65536
    config: dict | None = None

    def __post_init__(self) -> None:
        if self.model is None:
            object.__setattr__(self, "model", Mobility())
        for name, lo in (("n_samples", 1), ("chunk_size", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
                raise ValueError(f"SweepSpec.{name} = {v!r} must be an integer >= {lo}")
        object.__setattr__(self, "seed", check_seed(self.seed, "SweepSpec.seed"))
        if self.n_samples >= 2**32:
            raise ValueError(f"SweepSpec.n_samples = {self.n_samples} must be < 2**32")
        if isinstance(self.model, Mobility):
            missing = [n for n in self.model.required_inputs if n not in self.samples.variables]
            if missing:
                raise ValueError(f"the sweep samples no value for {missing} (needed by the model)")
            extra = [n for n in self.samples.variables if n not in self.model.input_names]
            if extra:
                raise ValueError(
                    f"sampled variable(s) {extra} are not inputs of the model; known inputs: "
                    f"{list(self.model.input_names)}"
                )
        elif not callable(self.model):
            raise ValueError(f"SweepSpec.model = {self.model!r} is not callable")

    @property
    def n_chunks(self) -> int:
        return -(-self.n_samples // self.chunk_size)

    def replace(self, **changes) -> SweepSpec:
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_config(cls, config: dict, *, soil=None) -> SweepSpec:
        """Build and validate a spec from a config dict (see :mod:`jaxterra.sweep.config`);
        ``soil``: a template :class:`~jaxterra.Soil` whose laws the samples run on (its law
        parameters may then appear in the config's ``soil`` object by dotted name)."""
        return cls(**spec_fields(config, soil=soil))

    @classmethod
    def from_json(cls, path: str, *, soil=None) -> SweepSpec:
        """Read a JSON config file and build the spec (``ValueError`` for malformed JSON)."""
        with open(path) as fh:
            text = fh.read()
        try:
            cfg = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: not valid JSON ({exc})") from None
        return cls.from_config(cfg, soil=soil)

    def key(self):
        """The PRNG key of :attr:`seed` (:func:`prng_key`)."""
        return prng_key(self.seed)

    def fingerprint(self) -> str:
        """Hash of everything that determines the results (compared when resuming)."""
        return hashlib.sha256(json.dumps(self._identity(), sort_keys=True).encode()).hexdigest()

    def _identity(self) -> dict:
        return {
            "variables": {k: d.to_config() for k, d in self.samples.variables.items()},
            "correlated": list(self.samples.correlated),
            "correlation": (None if self.samples.correlation is None
                            else np.asarray(self.samples.correlation).tolist()),
            "model": _model_name(self.model),
            "n_samples": self.n_samples, "seed": self.seed, "chunk_size": self.chunk_size,
            "dtype": str(jnp.dtype(jnp.result_type(float))),
        }


# the seed: check_seed and prng_key live in sampling.py (re-exported here)



# ---------------------------------------------------------------------------- the model
def _model_name(model) -> str:
    if isinstance(model, Mobility):
        return repr(model)
    f = getattr(model, "func", model)
    return f"{getattr(f, '__module__', '?')}.{getattr(f, '__qualname__', repr(f))}"


def _call_model(model, x, smooth: bool):
    if isinstance(model, Mobility):
        y = model(x, smooth=smooth)
    else:
        y = dict(model(x))
    if "status" not in y:
        y["status"] = jnp.int32(_status.CONVERGED)
    return y


#: compiled functions of sweeps and sensitivities, by what they depend on beyond their
#: (traced) arguments
_CACHE: dict = {}


def _structure_key(samples: SampleSpec, model, devices) -> tuple:
    # what the compiled chunk function depends on beyond its (traced) arguments
    return (samples.names, samples.random_names, samples.correlation is None, model,
            tuple(devices))
