"""Results to script against (issue 16, item 7): short reprs and equality by value."""

import pickle
from dataclasses import replace

import numpy as np
import pytest

from loads.response.recovery import modal_system
from loads.vehicle import default_vehicle

VEHICLE = default_vehicle()


@pytest.fixture(scope="module")
def flight():
    cfg = VEHICLE.configuration("flight", 60.0)
    return cfg, cfg.modes(6)


def copy(obj):
    return pickle.loads(pickle.dumps(obj))


def test_reprs_are_summaries_not_arrays(flight):
    cfg, modes = flight
    text = repr(modes)
    # a line a user can read (was 40-51 kB of arrays): counts, mesh, axial state, Hz
    assert len(text) < 400 and "array" not in text
    assert "8 modes: 2 rigid, 4 slosh, 2 bending" in text
    assert f"{modes.x.size} nodes" in text and "follower thrust" in text
    assert f"{modes.frequency[-1]:.4g}" in text
    m = repr(cfg.model)
    assert len(m) < 300 and "array" not in m and "12 bays" in m and "4 slosh" in m
    system = modal_system(cfg.model.free(), 4, [])
    assert repr(system).startswith("ModalSystem(6 modes (2 rigid), 0 load patterns")


def test_equality_is_by_value_and_never_raises(flight):
    cfg, modes = flight
    twin = copy(modes)
    assert twin is not modes and twin == modes          # arrays compared by value
    assert modes != modes.normalized("tip")             # other shapes
    assert (modes == "modes") is False                  # another type: not equal
    model = cfg.model
    assert copy(model) == model
    assert replace(model, EI=model.EI * 1.01) != model
    with pytest.raises(TypeError, match="unhashable"):
        hash(modes)


def test_the_packages_declare_their_annotations():
    # PEP 561: without py.typed, mypy treats an installed package as untyped
    from importlib import resources
    for pkg in ("fem", "beams", "spring_mass", "loads"):
        assert resources.files(pkg).joinpath("py.typed").is_file()


def test_shared_solutions_cannot_be_edited(flight):
    """Modes are memoized per model (a campaign's cases share them): an edit would
    corrupt every later use, so their arrays are read-only."""
    cfg, modes = flight
    assert cfg.modes(6) is modes
    with pytest.raises(ValueError, match="read-only"):
        modes.deflection[0, 0] = 1.0
    from beams.assembly import assemble_model
    asm = assemble_model(cfg.model)
    with pytest.raises(ValueError, match="read-only"):
        asm.node_mass[0] += 1.0


@pytest.mark.parametrize("config, time", [("launcher", 0.0), ("flight", 60.0)])
def test_each_slosh_mode_is_named_by_its_own_tank(config, time):
    """The default vehicle: four slosh modes, one per tank. On the launcher the largest
    slosh displacement names the stage-2 fuel tank for two of them; the energy of each
    tank's spring names every tank once, there and in flight."""
    modes = VEHICLE.configuration(config, time).modes(6)
    slosh = [i for i, k in enumerate(modes.kind) if k == "slosh"]
    named = [modes.tank[i] for i in slosh]
    assert len(slosh) == 4 and sorted(named) == sorted(modes.slosh_names)
    if config == "launcher":  # why the displacement is not used
        by_displacement = np.argmax(np.abs(modes.slosh_displacement[:, slosh]), axis=0)
        assert len(set(by_displacement.tolist())) < 4


# --- every result: a one-line repr and == by value (issue 16, item 7) ----------------

def _dataclasses():
    import dataclasses

    from tests.conftest import public_classes

    return [c for c in public_classes() if dataclasses.is_dataclass(c)]


def _holds_arrays(cls) -> bool:
    import dataclasses
    import typing

    hints = typing.get_type_hints(cls)
    return any("ndarray" in repr(hints[f.name]) for f in dataclasses.fields(cls))


def test_no_dataclass_of_arrays_keeps_the_generated_repr_or_eq():
    """A generated repr prints every array (0.5 MB for a release study) and a generated
    == raises on arrays: each public dataclass holding arrays has its own repr (a
    summary) and == by value, or no == at all (eq=False: identity)."""
    from fem.compare import dataclass_eq

    generated_repr, raising_eq = [], []
    for cls in filter(_holds_arrays, _dataclasses()):
        if hasattr(cls.__dict__.get("__repr__"), "__wrapped__"):  # dataclass's own
            generated_repr.append(cls.__qualname__)
        if cls.__dataclass_params__.eq and cls.__eq__ is not dataclass_eq:
            raising_eq.append(cls.__qualname__)
    assert not generated_repr and not raising_eq, (generated_repr, raising_eq)


def test_analysis_results_print_a_line_and_compare_by_value():
    from loads.analyses.ground_wind import ground_wind_loads
    from loads.analyses.modes import modes_analysis
    from loads.analyses.release import launch_in_wind

    results = (modes_analysis(VEHICLE, config="launcher", n_modes=4),
               ground_wind_loads(VEHICLE, n_modes=4),
               launch_in_wind(VEHICLE, n_modes=4, constrained_modes=1, duration=0.1))
    for r in results:
        text = repr(r)
        # the fields, each an array's shape or a nested result's class: a few hundred
        # characters (was 1 kB to 0.5 MB)
        assert len(text) < 800 and "array(" not in text and "\n" not in text, text
        twin = copy(r)
        assert twin == r and not (twin != r)
    gw = results[1]
    assert replace(gw, zeta=gw.zeta * 2.0) != gw  # a changed field is seen


def _arrays(obj, seen=None):
    """Every numpy array a result holds: its public fields (a private one is a cache of
    the object's own), nested results, tuples, dicts."""
    import dataclasses

    seen = set() if seen is None else seen
    if id(obj) in seen:
        return
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        yield obj
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            if not f.name.startswith("_"):
                yield from _arrays(getattr(obj, f.name), seen)
    elif isinstance(obj, (tuple, list)):
        for v in obj:
            yield from _arrays(v, seen)
    elif isinstance(obj, dict):
        for v in obj.values():
            yield from _arrays(v, seen)


def test_results_hold_read_only_arrays_and_leave_the_callers_alone():
    """No array of a result can be edited in place (it may be shared: modes are memoized
    per model); a result built from the caller's arrays holds read-only views of them
    and leaves the caller's own arrays writeable."""
    from loads.analyses.release import launch_in_wind
    from spring_mass.thrust import ThrustCurve

    study = launch_in_wind(VEHICLE, n_modes=4, constrained_modes=1, duration=0.1)
    held = list(_arrays(study))
    assert len(held) > 50 and not [a.shape for a in held if a.flags.writeable]
    t, f = np.array([0.0, 0.1, 0.3]), np.array([0.0, 5.0e5, 1.0e6])
    curve = ThrustCurve(t, f)
    assert t.flags.writeable and f.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        curve.thrust[0] = 1.0
    from beams import StickModel

    x, ei = np.array([0.0, 1.0, 2.0]), np.array([1.0e6, 2.0e6])
    model = StickModel(stations=x, EI=ei, KAG=[1e6, 1e6], rhoA=[1.0, 1.0], rhoI=[0.0, 0.0])
    assert x.flags.writeable and ei.flags.writeable
    assert not (model.stations.flags.writeable or model.EI.flags.writeable)
