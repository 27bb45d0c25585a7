"""tramdyn.track: track layout (tangents, curves, clothoids, cant) and irregularity.

- :mod:`tramdyn.track.layout`: :class:`TrackLayout` of :class:`Tangent`, :class:`Curve`,
  :class:`Transition`; numba kernel :func:`track_state` for one position s.
- :mod:`tramdyn.track.route`: :class:`Route` of a whole line from segments
  (:func:`route_from_items`), a curvature CSV (:func:`route_from_csv`) or a plan polyline
  (:func:`route_from_polyline`).
- :mod:`tramdyn.track.irregularity`: :class:`Irregularity` on an even grid (ERRI B176
  synthesis, CSV contract), numba kernels :func:`interpolate_rails`, :func:`interpolate_column`.
- :mod:`tramdyn.track.erri`: the ERRI B176 spectra and Welch helpers.
- :mod:`tramdyn.track.plotting`: figures (imports matplotlib when called).
"""

from tramdyn.track.erri import (
    COMPONENTS,
    DEFAULT_BAND,
    HALF_CONTACT_DISTANCE,
    LEVELS,
    band_variance,
    erri_psd,
    erri_psd_integral,
    octave_band_ratios,
    octave_bands,
    welch_psd,
)
from tramdyn.track.irregularity import (
    ALIGNMENT,
    COLUMNS,
    CROSS_LEVEL,
    GAUGE,
    LEFT_LATERAL,
    LEFT_VERTICAL,
    RAIL_COLUMNS,
    RIGHT_LATERAL,
    RIGHT_VERTICAL,
    VERTICAL,
    Irregularity,
    IrregularityValues,
    components_from_rails,
    interpolate_column,
    interpolate_rails,
    rails_from_components,
    synthesize_erri,
)
from tramdyn.track.layout import (
    MAX_SUPERELEVATION,
    TRACK_BASE,
    Curve,
    Segment,
    Tangent,
    TrackArrays,
    TrackLayout,
    TrackState,
    Transition,
    segment_from_dict,
    track_state,
    track_state_many,
)
from tramdyn.track.route import (
    Route,
    RouteSegment,
    route_from_csv,
    route_from_items,
    route_from_polyline,
)

__all__ = [
    "ALIGNMENT",
    "COLUMNS",
    "COMPONENTS",
    "CROSS_LEVEL",
    "DEFAULT_BAND",
    "GAUGE",
    "HALF_CONTACT_DISTANCE",
    "LEFT_LATERAL",
    "LEFT_VERTICAL",
    "LEVELS",
    "MAX_SUPERELEVATION",
    "RAIL_COLUMNS",
    "RIGHT_LATERAL",
    "RIGHT_VERTICAL",
    "TRACK_BASE",
    "VERTICAL",
    "Curve",
    "Irregularity",
    "Route",
    "RouteSegment",
    "IrregularityValues",
    "Segment",
    "Tangent",
    "TrackArrays",
    "TrackLayout",
    "TrackState",
    "Transition",
    "band_variance",
    "components_from_rails",
    "erri_psd",
    "erri_psd_integral",
    "interpolate_column",
    "interpolate_rails",
    "octave_band_ratios",
    "octave_bands",
    "rails_from_components",
    "route_from_csv",
    "route_from_items",
    "route_from_polyline",
    "segment_from_dict",
    "synthesize_erri",
    "track_state",
    "track_state_many",
    "welch_psd",
]
