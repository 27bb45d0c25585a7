"""Parameter sets: the packaged YAML files and the types that check them.

- ``*.yaml``: the packaged sets, one file per source: vehicles (``tram35.yaml``,
  ``module-a.yaml``; loader :mod:`tramdyn.vehicle.parameters`) and drives (``drive-*.yaml``;
  loader :mod:`tramdyn.drive.parameters`). Every value has a unit and a source.
- :mod:`tramdyn.params.types`: the leaf types both loaders build their schemas from (``Mass``,
  ``Stiffness``, ``Current``, ...: the SI unit a key must carry and the values it allows), the
  head every set shares (name, description, sources) and the translation of a failed check into
  one :class:`~tramdyn.errors.InputError` line.
- :mod:`tramdyn.params.reading`: finding a packaged set and reading a YAML file.
"""
