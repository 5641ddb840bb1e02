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
