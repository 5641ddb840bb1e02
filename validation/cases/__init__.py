"""Validation cases, in report order. Each module has
``run(fast: bool = False, figures: Path | None = None) -> Section``; ``fast=True`` is the
cheap version that the test suite runs. A case writes its figures into the folder
``figures`` (``python -m validation`` passes validation/figures) and none when it is
None, so that running the cases writes no file."""

from validation.cases import (
    axial_loads,
    design_loads,
    distributed_liquid,
    flight_dynamics,
    ground_winds,
    launch_in_wind,
    longitudinal,
    lumped_closed_forms,
    mode_acceleration,
    nike_tomahawk,
    seed_fig3_flight_modes,
    seed_fig4_effects,
    shock_spectra,
    static_solutions,
    timoshenko_uniform,
)

CASES = [
    timoshenko_uniform,
    static_solutions,
    axial_loads,
    lumped_closed_forms,
    nike_tomahawk,
    seed_fig4_effects,
    seed_fig3_flight_modes,
    distributed_liquid,
    longitudinal,
    mode_acceleration,
    launch_in_wind,
    ground_winds,
    shock_spectra,
    flight_dynamics,
    design_loads,
]
