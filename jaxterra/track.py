"""Compatibility module: the track equations moved to :mod:`jaxterra.contact.track` (the
:class:`Track` gear to :mod:`jaxterra.gear`)."""

from .contact.track import TrackModel as TrackModel
from .contact.track import bulldozing_resistance as bulldozing_resistance
from .contact.track import compaction_resistance as compaction_resistance
from .contact.track import drawbar_pull as drawbar_pull
from .contact.track import sinkage as sinkage
from .contact.track import slip_factor as slip_factor
from .contact.track import thrust as thrust
from .contact.track import track_steady_state as track_steady_state
from .gear import Track as Track

__all__ = ["Track", "slip_factor", "thrust", "sinkage", "compaction_resistance",
           "bulldozing_resistance", "drawbar_pull", "track_steady_state", "TrackModel"]
