"""Result codes of the whole package, carried as ``int32`` arrays (as diffrax's ``RESULTS``).

Nothing raises inside a traced computation; a result carries a status array and the caller
masks and reports. Every code has one value and one meaning wherever it appears: an operating
point (:func:`jaxterra.steady_state`), a vehicle trajectory, a sweep sample and a fit
(:class:`jaxterra.fit.FitResult`) share this table. Use :func:`describe` to turn codes into
words and :func:`count` to tally them.

==== ===================== ====================================== =================================
code name                  meaning                                set by
==== ===================== ====================================== =================================
0    ``CONVERGED``         the computation converged; the result  every solver; a fit whose
                           is valid                               optimiser met its tolerance
1    ``OUT_OF_CONTACT``    the running gear does not touch the    ``steady_state`` (a traced load
                           soil (zero forces)                     <= 0)
2    ``NOT_CONVERGED``     an iterative solve hit its iteration   ``steady_state`` (sinkage steps
     (also                 limit without meeting its tolerance    ran out, wheel buried); a fit
     ``ITERATION_LIMIT``)                                         that used ``max_iter``
                                                                  iterations without converging
3    ``INVALID``           the inputs were outside the model's    ``steady_state``, tracks, the
                           valid domain (the result is a finite   vehicle; a sweep sample with
                           placeholder)                           an input outside its domain
4    ``DIVERGED``          the objective was not finite at the    a fit (every start's cost NaN
                           best point (the model returned NaN     or inf)
                           or inf)
5    ``INTERRUPTED``       stopped by the user (Ctrl-C) before    a fit (the best point of the
                           converging                             last completed chunk is
                                                                  returned)
6    ``BURIED``            the load cannot be carried with the    ``steady_state`` (rim sunk to
                           gear sunk less than its radius (a      its radius), tracks (sinkage
                           wheel) or half its length (a track)    beyond half the length)
7    ``PRECISION_LIMIT``   the solve bracketed the root to the    ``steady_state`` (typically
                           working precision without meeting its  float32 at extreme loads: rerun
                           tolerance                              in float64)
==== ===================== ====================================== =================================

A fit's iteration limit is the same condition as a solver's: ``ITERATION_LIMIT`` is another name
of ``NOT_CONVERGED`` (code 2, described as "not converged"). ``jaxterra.fit.CONVERGED`` and the
other fit names are these constants.
"""

from __future__ import annotations

import numpy as np

__all__ = ["CONVERGED", "OUT_OF_CONTACT", "NOT_CONVERGED", "INVALID", "ITERATION_LIMIT",
           "DIVERGED", "INTERRUPTED", "BURIED", "PRECISION_LIMIT", "describe", "count",
           "error_if"]

#: the computation converged and the result is valid
CONVERGED = 0
#: the running gear does not touch the soil (e.g. zero sinkage carries the load)
OUT_OF_CONTACT = 1
#: an iterative solve hit its iteration limit without meeting its tolerance
NOT_CONVERGED = 2
#: the inputs were outside the model's valid domain (result set to a finite placeholder)
INVALID = 3
#: a fit ran out of iterations (the same condition as NOT_CONVERGED, the same code)
ITERATION_LIMIT = NOT_CONVERGED
#: a fit's objective was not finite at its best point
DIVERGED = 4
#: a fit was stopped by KeyboardInterrupt before it converged
INTERRUPTED = 5
#: the gear sinks to its limit (a wheel to its radius) without carrying the load
BURIED = 6
#: the root was bracketed to the working precision but the tolerance was not met
PRECISION_LIMIT = 7

_NAMES = {
    CONVERGED: "converged",
    OUT_OF_CONTACT: "out of contact",
    NOT_CONVERGED: "not converged",
    INVALID: "invalid input",
    DIVERGED: "diverged",
    INTERRUPTED: "interrupted",
    BURIED: "buried",
    PRECISION_LIMIT: "precision limit",
}


def describe(code) -> str | list:
    """Words for a status code (or a nested list of words for an array of codes)."""
    arr = np.asarray(code)
    if arr.ndim == 0:
        return _NAMES.get(int(arr), f"unknown status {int(arr)}")
    return [describe(a) for a in arr]


def count(codes) -> dict[str, int]:
    """How many results carry each status: ``{"converged": 97, "not converged": 3, ...}``."""
    arr = np.asarray(codes).ravel()
    return {name: int(np.sum(arr == k)) for k, name in _NAMES.items() if np.any(arr == k)}


class StatusError(RuntimeError):
    """Raised by :func:`error_if` for results whose status is not allowed."""


def _message(codes, allow):
    arr = np.asarray(codes)
    bad = ~np.isin(arr, np.asarray(allow))
    found = {name: n for name, n in count(arr[bad]).items()}
    return f"{int(bad.sum())} of {arr.size} results failed: {found}"


def _host_check(codes, allow):
    if not np.all(np.isin(np.asarray(codes), np.asarray(allow))):
        raise StatusError(_message(codes, allow))


def error_if(status, allow=(CONVERGED, OUT_OF_CONTACT)):
    """Opt-in error for users who want one: raise :class:`StatusError` where a status is not in
    ``allow`` (as equinox's ``error_if``).

    Outside ``jit`` it raises at once. Inside ``jit`` it goes through a host callback
    (``jax.debug.callback``), so the compiled function fails with the message when it runs; it
    costs a device-to-host copy of the status array, so keep it off hot paths. Returns
    ``status`` unchanged.
    """
    import jax

    allow = tuple(int(a) for a in allow)
    if isinstance(status, jax.core.Tracer):
        jax.debug.callback(lambda c: _host_check(c, allow), status, ordered=True)
        return status
    _host_check(status, allow)
    return status
