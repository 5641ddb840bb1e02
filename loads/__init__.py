"""Loads analyses of a missile or launch vehicle that reuse its modes.

Layout, one way down (a layer imports only those below it):

* :mod:`loads.units`, :mod:`loads.options` - unit systems; the options of every analysis;
* :mod:`loads.vehicle` - the :class:`Vehicle`, read once and strictly from its files;
* :mod:`loads.environment` - winds, shedding and turbulence spectra, discrete gusts,
  ground-shock records, flight conditions, slender-body aerodynamics;
* :mod:`loads.response` - generic modal methods: mode acceleration, random response,
  shock spectra and bounds (never a ``Vehicle``);
* :mod:`loads.analyses`, :mod:`loads.flight` - the seed's analyses, each ``Vehicle`` +
  options -> typed result; the coupled flight-control model;
* :mod:`loads.campaign`, :mod:`loads.report` - case matrices; tables, figures, HTML;
* :mod:`loads.cli` - the command line.

Units: the vehicle's (consistent; :mod:`loads.units`); nothing converts units.
"""

from loads.vehicle import Configuration, Vehicle, default_vehicle, load_vehicle

__all__ = ["Configuration", "Vehicle", "default_vehicle", "load_vehicle"]
