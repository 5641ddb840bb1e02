"""Archives (fem.archive): every result type saves to one .npz and loads back identical.

"Identical" is checked by :func:`identical`, stricter than the results' own ``==`` and
than :func:`fem.compare.same`: the same classes all the way down, every field (those
with ``compare=False`` too, e.g. ``Vehicle.source``), floats bit for bit (NaN
included), arrays of the same dtype, shape, bytes and writeable flag, tuples still
tuples, dict keys in the same order. Beside it each result is also compared with
:func:`~fem.compare.same`, and with its own ``==`` where that compares values: where
``==`` says a deep copy equals the original (classes declared ``eq=False`` compare by
identity, and a generated ``==`` raises on arrays).

The results are computed once per module with small mode counts and short transients
(the file sizes of typical results are printed by ``test_sizes_of_typical_results``
with ``-s``).
"""

from __future__ import annotations

import copy
import doctest
import json
import os
import struct
import sys
import warnings
import zipfile
from dataclasses import dataclass, fields, is_dataclass, replace
from pathlib import Path, PurePosixPath

import numpy as np
import pytest
from scipy import sparse

from beams import StickModel, sensor_table, track_modes
from fem import CoarseStepWarning, archive
from fem.archive import archive_info, load, save
from fem.compare import same
from fem.errors import InputError
from loads import default_vehicle
from loads.options import (
    FlightOptions,
    GroundWindOptions,
    ModesOptions,
    ReleaseOptions,
    ShockOptions,
    ThrustOptions,
)
from loads.response.recovery import integrate, load_case, modal_system, recover, transient_at

# --- the results, computed once ----------------------------------------------------------


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


@pytest.fixture(scope="module")
def results(vehicle, tmp_path_factory):
    """Every result type the package returns, by name (small and quick)."""
    from loads.analyses.flight import flight_analysis
    from loads.analyses.ground_wind import ground_wind_loads
    from loads.analyses.modes import modes_analysis
    from loads.analyses.release import launch_in_wind
    from loads.analyses.shock import shock_analysis
    from loads.analyses.thrust import release_study
    from loads.campaign import Campaign, make_case, run_campaign
    from loads.design.loads import design_loads
    from loads.vehicle.examples import example_vehicle

    launcher = vehicle.configuration("launcher")
    flight = vehicle.configuration("flight", 10.0)
    later = vehicle.configuration("flight", 20.0)
    on_pad, in_flight, after = launcher.modes(5), flight.modes(5), later.modes(5)
    static = launcher.model.static(forces=[(5.0, 1.0e3)])
    release = launch_in_wind(vehicle, ReleaseOptions(n_modes=3, constrained_modes=1,
                                                     duration=0.5))
    with warnings.catch_warnings():
        # a coarse output step (the file stays small); method "peaks" is exact between
        # samples, the warning is about the modal reference's aliasing
        warnings.simplefilter("ignore", CoarseStepWarning)
        thrust = release_study(vehicle, ThrustOptions(post_release=0.05, dt=5e-4))
    campaign = Campaign("archive", (make_case("modes n=3", "modes", n_modes=3),))
    # a flight transient with the follower thrust kept, and its loads between nodes
    beam = StickModel.uniform(10.0, 8, EI=1.0e7, KAG=np.inf, rhoA=10.0)
    engine = dict(forces=[(10.0, 1.0)])
    flying = modal_system(beam, 4, [engine], axial_acceleration=5.0, thrust_station=10.0)
    t = np.arange(200) * 2e-4
    case = load_case(beam, [engine], np.clip(t / 0.01, 0.0, 1.0), t)
    history = integrate(flying, case, 0.02)
    out = {
        "Vehicle": vehicle,
        "Vehicle US-ft": example_vehicle("nike_tomahawk"),
        "Configuration": launcher,
        "Modes launcher": on_pad,
        "Modes flight follower": in_flight,
        "StaticResponse": static,
        "ModeCorrelation mac": in_flight.mac(after),
        "ModeCorrelation cross-orthogonality": in_flight.cross_orthogonality(
            after, flight.model, later.model),
        "ModeTracks": track_modes([in_flight, after], [flight.model, later.model],
                                  [10.0, 20.0]),
        "ModelMatrices": flight.matrices(),
        "StationValues modes": in_flight.at([1.0, 2.0], flight.model),
        "StationValues static": static.at([1.0, 2.5], launcher.model),
        "SensorTable": sensor_table(in_flight, flight.model, [1.0, 3.0], ["gyro", "acc"]),
        "ModalSystem": release.system,
        "TransientLoads": next(iter(release.responses.values())).loads,
        "LaunchStudy": release,
        "ReleaseStudy": thrust,
        "Transient": thrust.cases[0].transient,
        "ModesResult": modes_analysis(vehicle, ModesOptions(n_modes=5)),
        "ShockResult": shock_analysis(vehicle, ShockOptions(n_modes=4)),
        "FlightResult": flight_analysis(vehicle, FlightOptions(n_modes=3)),
        "DesignLoads": design_loads(vehicle),
        "CampaignResult": run_campaign(campaign, tmp_path_factory.mktemp("store"),
                                       progress=False),
        "GroundWindLoads": ground_wind_loads(vehicle, GroundWindOptions(n_modes=4,
                                                                        sweep_points=0)),
        "ModalSystem follower": flying,
        "ModalHistory follower": history,
        "TransientLoads follower": recover(flying, case, history),
        "StationHistories": transient_at(flying, case, history, [2.5, 7.3]),
    }
    return out


RESULTS = ["Vehicle", "Vehicle US-ft", "Configuration", "Modes launcher",
           "Modes flight follower", "StaticResponse", "ModeCorrelation mac",
           "ModeCorrelation cross-orthogonality", "ModeTracks", "ModelMatrices",
           "StationValues modes", "StationValues static", "SensorTable", "ModalSystem",
           "TransientLoads", "LaunchStudy", "ReleaseStudy", "Transient", "ModesResult",
           "ShockResult", "FlightResult", "DesignLoads", "CampaignResult",
           "GroundWindLoads", "ModalSystem follower", "ModalHistory follower",
           "TransientLoads follower", "StationHistories"]


# --- exact comparison ----------------------------------------------------------------------


def identical(a, b, where="result"):
    """Assert that ``b`` is an exact rebuild of ``a`` (module docstring)."""
    assert type(a) is type(b), f"{where}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, np.ndarray):
        assert (a.dtype, a.shape) == (b.dtype, b.shape), where
        assert a.flags.writeable == b.flags.writeable, f"{where}: writeable flag"
        if a.dtype == object:
            assert a.tolist() == b.tolist(), where
        else:
            assert a.tobytes() == b.tobytes(), f"{where}: values differ"
    elif sparse.issparse(a):
        assert a.shape == b.shape, where
        for part in ("data", "indices", "indptr"):
            identical(getattr(a, part), getattr(b, part), f"{where}.{part}")
    elif is_dataclass(a):
        names = [f.name for f in fields(a)] + [n for n in vars(a) if n not in
                                               {f.name for f in fields(a)}]
        for n in names:
            if n.startswith("_memo"):
                assert getattr(b, n) == {}, f"{where}.{n}: a cache comes back empty"
            else:
                identical(getattr(a, n), getattr(b, n), f"{where}.{n}")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            identical(x, y, f"{where}[{i}]")
    elif isinstance(a, dict):
        assert list(a) == list(b), f"{where}: keys"
        for k in a:
            identical(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, float):
        assert struct.pack(">d", a) == struct.pack(">d", b), f"{where}: {a!r} != {b!r}"
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def own_eq_compares_values(obj) -> bool:
    """Whether ``obj == copy`` is True for a deep copy (then it must be after a load)."""
    try:
        return bool(obj == copy.deepcopy(obj))
    except ValueError:  # a generated == on arrays
        return False


@pytest.mark.parametrize("name", RESULTS)
def test_every_result_type_round_trips(results, name, tmp_path):
    result = results[name]
    path = save(result, tmp_path / "r.npz")
    back = load(path)
    identical(result, back)
    assert same(result, back) and same(back, result)
    if own_eq_compares_values(result):
        assert back == result


def test_own_equality_holds_where_it_compares_values(results, tmp_path):
    """Every result's == compares values (dataclass_eq, or a generated == over fields
    that do), so it equals a deep copy and what the archive gives back."""
    works = {n for n in RESULTS if own_eq_compares_values(results[n])}
    assert works == set(RESULTS), sorted(set(RESULTS) - works)
    for n in works:
        assert load(save(results[n], tmp_path / "r.npz")) == results[n], n


# --- what is kept -------------------------------------------------------------------------


def test_arrays_read_back_bit_identical_and_read_only_where_they_were(results, tmp_path):
    modes = results["Modes flight follower"]
    path = save(modes, tmp_path / "m.npz")
    with np.load(path, allow_pickle=False) as npz:  # plain numpy reads every member
        assert npz["deflection"].tobytes() == modes.deflection.tobytes()
        assert npz["left_vectors"].dtype == modes.left_vectors.dtype
        assert npz["dofs/node"].dtype == np.int64
    back = load(path)
    assert not back.deflection.flags.writeable  # Modes makes its arrays read-only
    assert back.dofs.node.flags.writeable == modes.dofs.node.flags.writeable  # not its map's
    assert back.follower and back.left_vectors.shape == modes.left_vectors.shape
    with pytest.raises(ValueError, match="read-only"):
        back.deflection[0, 0] = 1.0
    # saved again, the loaded object gives the same document and the same arrays
    arrays_a, doc_a = archive.encoded(modes)
    arrays_b, doc_b = archive.encoded(back)
    assert doc_a == doc_b
    assert all(arrays_a[k].tobytes() == arrays_b[k].tobytes() for k in arrays_a)


def test_version_and_units_are_read_without_rebuilding(results, tmp_path):
    info = archive_info(save(results["ModesResult"], tmp_path / "a.npz"))
    assert info.package_version == archive.package_version() != ""
    assert (info.units, info.unit_systems) == ("SI", ("SI",))
    assert info.root == "loads.analyses.modes:ModesResult"
    assert "modes/deflection" in info.arrays and info.format_version == archive.FORMAT_VERSION
    us = archive_info(save(results["Vehicle US-ft"], tmp_path / "v.npz"))
    assert us.units == "US-ft"
    bare = archive_info(save(results["Modes launcher"], tmp_path / "m.npz"))
    assert bare.units is None  # beams knows no unit system
    # in the file itself: the JSON document, readable with zipfile and json alone
    with zipfile.ZipFile(tmp_path / "v.npz") as z:
        raw = np.lib.format.read_array(z.open(archive.DOCUMENT + ".npy"))
    doc = json.loads(raw.tobytes())
    assert doc["units"] == "US-ft" and doc["package_version"] == info.package_version


def test_shared_objects_and_tuple_keys_come_back_as_saved(results, tmp_path):
    study = results["LaunchStudy"]
    back = load(save(study, tmp_path / "s.npz"))
    assert all(type(k) is tuple and isinstance(k[1], float) for k in back.responses)
    assert list(back.responses) == list(study.responses)
    assert study.system.modes is study.free_modes
    assert back.system.modes is back.free_modes  # written once, one object again
    assert back.system.model._memo == {}


def test_every_object_node_is_numbered_and_each_cache_comes_back_its_own(results,
                                                                        tmp_path):
    """The writer numbers every list, dict, array, sparse and dataclass node it
    describes, caches included (an unnumbered emptied ``_memo`` once made every load of
    a Vehicle or StickModel fail); the reader rebuilds each cache as a dict of its own."""
    pair = (results["Configuration"], results["Vehicle"])
    _, doc = archive.encoded(pair)
    numbers = []

    def walk(node):
        if isinstance(node, dict):
            if node.get("$") in ("list", "dict", "array", "sparse", "dataclass"):
                assert "id" in node, node
                numbers.append(node["id"])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(doc["root"])
    assert len(numbers) == len(set(numbers)) > 0
    config, vehicle = load(save(pair, tmp_path / "p.npz"))
    assert config.model._memo == {} == vehicle._memo
    assert config.model._memo is not vehicle._memo


def test_array_keys_numpy_would_mangle_stay_apart(tmp_path):
    """Keys savez would take as its own argument (allow_pickle), cut at a NUL, or read
    back under another name (a ".npy" suffix) are renamed, not lost or merged."""
    value = {"allow_pickle": np.arange(1), "file": np.arange(2), "x": np.arange(3),
             "x\x00": np.arange(4), "a": np.arange(5), "a.npy": np.arange(6),
             "é": np.arange(7)}
    path = save(value, tmp_path / "k.npz")
    identical(value, load(path))
    with np.load(path, allow_pickle=False) as npz:
        assert len(npz.files) == len(value) + 1  # each array its own member, + document


def test_vehicle_keeps_its_source_texts_and_its_cache_refills(vehicle, tmp_path):
    vehicle.configuration("flight", 0.0)  # fills the vehicle's cache
    assert vehicle._memo
    back = load(save(vehicle, tmp_path / "v.npz"))
    assert back._memo == {} and back == vehicle and back.digest() == vehicle.digest()
    assert back.source.text == vehicle.source.text
    assert back.source.stations_text == vehicle.source.stations_text
    assert isinstance(back.source.path, Path) and back.source.path == vehicle.source.path
    assert same(back.configuration("flight", 0.0).modes(4),
                vehicle.configuration("flight", 0.0).modes(4))  # it still computes


def test_non_finite_floats_and_plain_values_round_trip(results, tmp_path):
    modes = results["Modes launcher"]
    for x in (float("nan"), float("inf"), -float("inf"), -0.0, 5e-324, 1 / 3):
        odd = replace(modes, axial_acceleration=x)
        identical(odd, load(save(odd, tmp_path / "m.npz")))
    negative_nan = struct.unpack(">d", bytes.fromhex("fff8000000000001"))[0]
    plain = {"nan": negative_nan, "int": 2**70, "bool": True, "none": None, "text": "é/x",
             "tuple": (1, 2.5, "a"), "list": [1, [2, (3,)]], "complex": 1 - 2j,
             "bytes": b"\x00\xff", "path": PurePosixPath("a/b"), "set": frozenset({1, 2}),
             ("tuple", 0.5): np.float32(0.1), "int8": np.int8(-3), "": np.str_("s"),
             "labels": np.array(["a", "bc"], dtype=object),
             "csc": sparse.csc_matrix(np.eye(3)), "empty": np.zeros((0, 4))}
    identical(plain, load(save(plain, tmp_path / "p.npz")))
    loop: list = [1.0]
    loop.append(loop)  # a cycle: the list is registered before its items are read
    back = load(save(loop, tmp_path / "c.npz"))
    assert back[1] is back and back[0] == 1.0


def test_a_missing_field_takes_its_default_and_an_unknown_one_is_refused(results,
                                                                          tmp_path):
    """Files of another version: a field added since (with a default) gets the default;
    a field the class no longer has is an error naming it."""
    modes = results["Modes launcher"]
    path = save(modes, tmp_path / "m.npz")
    edited = rewritten(path, lambda d: d["root"]["fields"].pop("normalization"))
    assert load(edited).normalization == "mass"
    edited = rewritten(path, lambda d: d["root"]["fields"].update(gone=1))
    with pytest.raises(InputError, match=r"result\.gone.*no such field"):
        load(edited)


# --- what is refused ------------------------------------------------------------------------


def rewritten(path: Path, edit) -> Path:
    """A copy of the archive ``path`` with its JSON document changed by ``edit``."""
    with np.load(path, allow_pickle=False) as npz:
        members = {k: npz[k] for k in npz.files}
    doc = json.loads(members[archive.DOCUMENT].tobytes())
    edit(doc)
    members[archive.DOCUMENT] = np.frombuffer(json.dumps(doc).encode(), dtype=np.uint8)
    out = path.with_name("edited.npz")
    np.savez_compressed(out, **members)
    return out


@pytest.mark.parametrize("target", ["os:system", "os.system", "subprocess:Popen",
                                    "this:Thing", "fem.archive:save",
                                    "loads.no_such_module:Thing",
                                    "beams.modes:Modes.__init__.__globals__"])
def test_a_class_path_outside_the_package_dataclasses_is_refused(results, tmp_path,
                                                                target, monkeypatch):
    monkeypatch.setattr(os, "system", lambda *a: pytest.fail("os.system was called"))
    if "this" in sys.modules:  # the module that prints on import: never imported here
        monkeypatch.delitem(sys.modules, "this")
    path = save(results["ModesResult"], tmp_path / "r.npz")

    def tamper(doc):
        doc["root"]["fields"]["modes"]["class"] = target

    with pytest.raises(InputError) as err:
        load(rewritten(path, tamper))
    assert str(err.value).startswith("result.modes = ") and target in str(err.value)
    assert "this" not in sys.modules  # refused by its name, before any import


def test_a_sparse_or_path_class_outside_the_allow_list_is_refused(tmp_path):
    path = save({"m": sparse.csr_array(np.eye(2)), "p": Path("x")}, tmp_path / "a.npz")

    def tamper(doc):
        for _, v in doc["root"]["items"]:
            v["class"] = "os.system"

    with pytest.raises(InputError, match="refused"):
        load(rewritten(path, tamper))


def test_a_python_control_system_is_refused_naming_the_field(results, tmp_path):
    """FlightResult holds the plant as its A and B arrays (it round-trips above); a
    python-control StateSpace itself is refused, pointing at its matrices."""
    flight = results["FlightResult"]
    target = tmp_path / "f.npz"
    with pytest.raises(InputError, match=r"^result\[1\]\['plant'\] = "
                       r"'control\.statesp:StateSpace': .*A, B, C, D"):
        save((flight, {"plant": flight.model.plant()}), target)
    assert not target.exists() and not list(tmp_path.iterdir())  # nothing written


@pytest.mark.parametrize(("value", "match"), [
    ({"f": lambda x: x}, r"result\['f'\] = .*code"),
    ({1: "a"}, r"result key = 1: .*dict keys must be str"),
    ({("a", object()): 1}, r"result key"),
    (np.array([1, "a"], dtype=object), r"result = .*only object arrays of str"),
    (np.array(["a\x00"], dtype=object), r"result = .*drops trailing NULs"),
    (sparse.coo_array(np.eye(2)), r"only CSR and CSC"),
    (np.ma.masked_array([1.0]), r"MaskedArray"),
])
def test_values_that_cannot_be_archived_are_refused_before_writing(value, match,
                                                                   tmp_path):
    with pytest.raises(InputError, match=match):
        save(value, tmp_path / "x.npz")
    assert not list(tmp_path.iterdir())


@dataclass(frozen=True)
class _Local:
    x: float


def test_a_dataclass_of_another_package_is_refused_on_save(tmp_path):
    with pytest.raises(InputError, match=r"^result = '[\w.]*:_Local': .*only classes"):
        save(_Local(1.0), tmp_path / "x.npz")


def test_ground_wind_loads_keep_their_spectra_functions(results, tmp_path):
    """GroundWindLoads.lift_psd / drag_psd (loads.environment.spectra.InputPSD) hold
    their PSD as a frozen dataclass (``_SheddingPSD``: the Strouhal spectrum and its
    scale), not a closure: the whole result round-trips, the PSDs compare equal by
    value, and the loaded functions give the original values bit for bit."""
    from loads.environment.spectra import StrouhalSpectrum

    gw = results["GroundWindLoads"]
    back = load(save(gw, tmp_path / "g.npz"))
    identical(gw, back)
    assert same(gw, back) and same(back, gw)
    omega = np.concatenate([[0.0, 1e-3], np.geomspace(0.01, 1e3, 201)])
    for name in ("lift_psd", "drag_psd"):
        psd, loaded = getattr(gw, name), getattr(back, name)
        assert type(loaded.function) is type(psd.function), name
        assert isinstance(loaded.function.spectrum, StrouhalSpectrum), name
        assert loaded == psd, name
        values = psd(omega)
        assert np.any(values > 0), name
        assert loaded(omega).tobytes() == values.tobytes(), name
        assert loaded.function(omega).tobytes() == psd.function(omega).tobytes(), name


def test_every_input_psd_round_trips_with_its_function(tmp_path):
    """Each InputPSD builder's function is data (white noise, Strouhal table, gusts)."""
    from loads.environment.spectra import GustSpectrum, StrouhalSpectrum, white_noise

    gust = GustSpectrum("von_karman", 2.0, 762.0)
    table = StrouhalSpectrum(table_s=(0.1, 0.25, 0.4), table_f=(0.0, 1.0, 0.2))
    omega = np.geomspace(1e-3, 1e3, 101)
    for psd in (white_noise(2.5), table.psd(20.0, 1.5), gust.temporal(250.0),
                gust.angle_of_attack(250.0)):
        back = load(save(psd, tmp_path / "p.npz"))
        identical(psd, back, psd.label)
        assert back == psd, psd.label
        assert back(omega).tobytes() == psd(omega).tobytes(), psd.label


def test_not_an_archive_is_an_input_error(tmp_path):
    np.savez(tmp_path / "plain.npz", a=np.zeros(2))
    with pytest.raises(InputError, match="not an archive"):
        load(tmp_path / "plain.npz")
    (tmp_path / "text.npz").write_text("hello")
    with pytest.raises(InputError, match="cannot be read"):
        archive_info(tmp_path / "text.npz")
    newer = rewritten(save(1.0, tmp_path / "one.npz"),
                      lambda d: d.update(format_version=archive.FORMAT_VERSION + 1))
    with pytest.raises(InputError, match="newer"):
        load(newer)


def test_sizes_of_typical_results(results, tmp_path):
    for name in ("Modes launcher", "ModesResult", "LaunchStudy", "ShockResult",
                 "FlightResult", "DesignLoads", "ReleaseStudy", "Vehicle"):
        size = save(results[name], tmp_path / "r.npz").stat().st_size
        print(f"{name}: {size / 1e3:.0f} kB")
        assert size > 0


def test_the_module_example_runs():
    """pytest here collects no doctests (no --doctest-modules): the example runs here."""
    outcome = doctest.testmod(archive, verbose=False)
    assert outcome.attempted > 0 and outcome.failed == 0
