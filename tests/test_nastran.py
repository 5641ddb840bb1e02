"""NASTRAN deck of the stick model: written with pyNastran, read back with ``read_bdf``,
its mass properties and section rigidities compared with ours and with closed forms.

Tolerances. The deck is written in 16-character (large) fields: a positive value with
an exponent of at most two digits keeps >= 12 significant digits, so every number read
back is within 5e-12 of ours (relative). A rigidity is a product of at most three of
them (``K1 A G``): <= 1.5e-11, checked at ``RTOL_SECTION = 1e-10``. Mass and CG are
weighted sums of such products (``RHO A L``): the same bound, ``RTOL_MASS = 1e-10``.
The pitch inertia about the CG is ``sum m x^2 - M x_cg^2``: the cancellation amplifies
the relative error by ``sum m x^2 / I_cg`` (about 7 for the default vehicle, < 10 for
the beams below), hence ``RTOL_INERTIA = 1e-9``.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from beams import StickModel, element
from beams.assembly import assemble_model
from beams.nastran import (
    JOINT_GRID0,
    LINE_PBAR0,
    SLOSH_GRID0,
    read_back,
    section_map,
    write_bdf,
)
from fem.errors import InputError
from loads.vehicle import default_vehicle

# The whole module needs pyNastran (it writes the deck too): the [nastran] extra, in its
# own environment because pyNastran pins numpy < 2 (.ci/run runs it there)
pytest.importorskip("pyNastran", reason="pyNastran (the [nastran] extra) is not installed: "
                    "it pins numpy < 2, so .ci/run tests it in a second environment")

RTOL_SECTION = 1e-10
RTOL_MASS = 1e-10
RTOL_INERTIA = 1e-9


@pytest.fixture
def bdf():
    """pyNastran's reader (the test is skipped when the [nastran] extra is missing)."""
    pytest.importorskip("pyNastran")
    from pyNastran.bdf.bdf import read_bdf

    return lambda path: read_bdf(str(path), debug=None)


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


def _uniform(n=8, **kw) -> StickModel:
    """10 m uniform beam, 8 equal elements (h = 1.25 m)."""
    return StickModel.uniform(10.0, n, EI=2.0e7, KAG=5.0e7, rhoA=50.0, rhoI=2.0, EA=1.0e9, **kw)


# --- mass properties ----------------------------------------------------------------


def test_uniform_beam_with_point_mass_matches_closed_forms(tmp_path, bdf):
    """Beam of length L, mass per length mu, rotary inertia j per length, with a point
    mass m0 (own inertia J0) at x = a:
    M = mu L + m0, x_cg = (mu L^2/2 + m0 a)/M,
    I_cg = mu L^3/12 + mu L (L/2 - x_cg)^2 + j L + m0 (a - x_cg)^2 + J0."""
    L, mu, j, m0, a, J0 = 10.0, 50.0, 2.0, 200.0, 7.5, 15.0
    model = _uniform().add_mass(a, m0, J0)
    M = mu * L + m0
    cg = (mu * L**2 / 2 + m0 * a) / M
    inertia = mu * L**3 / 12 + mu * L * (L / 2 - cg) ** 2 + j * L + m0 * (a - cg) ** 2 + J0
    ours = model.mass_properties()
    # Ours is exact (consistent mass reproduces rigid motion): double round-off only.
    np.testing.assert_allclose([ours.mass, ours.cg, ours.pitch_inertia], [M, cg, inertia],
                               rtol=1e-13)
    r = read_back(write_bdf(model, tmp_path / "beam.bdf"))
    np.testing.assert_allclose(r.mass, M, rtol=RTOL_MASS)
    np.testing.assert_allclose(r.cg, cg, rtol=RTOL_MASS)
    np.testing.assert_allclose(r.pitch_inertia, inertia, rtol=RTOL_INERTIA)
    assert r.cg_offset == 0.0
    # pyNastran puts each bar's mass at its centre: what it misses is exactly the line
    # inertia of the 8 equal elements, mu L h^2 / 12 with h = L / 8.
    h = L / 8
    np.testing.assert_allclose(r.bar_line_inertia, mu * L * h**2 / 12, rtol=RTOL_MASS)
    np.testing.assert_allclose(r.pynastran_izz, inertia - mu * L * h**2 / 12,
                               rtol=RTOL_INERTIA)
    # rhoI is lumped in CONM2 I33: the lumps add up to j L.
    np.testing.assert_allclose(r.rotary_inertia, j * L, rtol=RTOL_MASS)


def test_joint_slosh_and_springs_keep_the_mass_properties(tmp_path, bdf):
    """Slosh mass on its own grid, a joint (two coincident grids) and a spring to ground:
    the slosh mass counts in full, the joint and the spring add none."""
    model = (_uniform().add_joint(4.0, 3.0e6).add_slosh(6.0, 120.0, 4.0e4, "tank")
             .add_spring(10.0, lateral=1e6, rotational=1e7))
    ours = model.mass_properties()
    r = read_back(write_bdf(model, tmp_path / "joint.bdf"))
    np.testing.assert_allclose([r.mass, r.cg], [ours.mass, ours.cg], rtol=RTOL_MASS)
    np.testing.assert_allclose(r.pitch_inertia, ours.pitch_inertia, rtol=RTOL_INERTIA)
    np.testing.assert_allclose(r.mass, 50.0 * 10.0 + 120.0, rtol=RTOL_MASS)


@pytest.mark.parametrize("config, time", [("launcher", 0.0), ("flight", 0.0),
                                          ("flight", 100.0)])
def test_default_vehicle_mass_properties_match_ours(tmp_path, bdf, vehicle, config, time):
    model = vehicle.configuration(config, time).model
    ours = model.mass_properties()
    r = read_back(write_bdf(model, tmp_path / f"{config}.bdf", source=str(vehicle.source)))
    np.testing.assert_allclose(r.mass, ours.mass, rtol=RTOL_MASS)
    np.testing.assert_allclose(r.cg, ours.cg, rtol=RTOL_MASS)
    np.testing.assert_allclose(r.pitch_inertia, ours.pitch_inertia, rtol=RTOL_INERTIA)
    # The line inertia pyNastran leaves out is not round-off: it must be added.
    assert r.bar_line_inertia > 1e3 * RTOL_INERTIA * ours.pitch_inertia
    # rhoI and the line masses' rotary inertia are lumped in CONM2 I33
    lines = sum(m.rotary_per_length * m.length for m in model.line_masses)
    np.testing.assert_allclose(
        r.rotary_inertia, np.sum(model.rhoI * np.diff(model.stations)) + lines,
        rtol=RTOL_MASS)


# --- stiffness round trip ----------------------------------------------------------


def test_section_rigidities_round_trip_per_bay(tmp_path, bdf, vehicle):
    model = vehicle.configuration("launcher").model
    r = read_back(write_bdf(model, tmp_path / "v.bdf"))
    n = len(model.EI)  # the bays' PBARs; the line-mass copies follow (their own test)
    for name in ("EI", "KAG", "EA", "rhoA"):
        np.testing.assert_allclose(getattr(r, name)[:n], getattr(model, name),
                                   rtol=RTOL_SECTION, err_msg=name)


def test_bar_elements_reproduce_our_element_stiffness(tmp_path, bdf, vehicle):
    """Every CBAR joins the right grids, has its element's length and bay, and the
    Timoshenko stiffness built from the read-back EI = E I1, KAG = K1 A G is ours."""
    model = vehicle.configuration("flight").model
    path = write_bdf(model, tmp_path / "v.bdf")
    deck, r, asm = bdf(path), read_back(path), assemble_model(model)
    bars = sorted((e for e in deck.elements.values() if e.type == "CBAR"), key=lambda e: e.eid)
    assert len(bars) == len(asm.mesh.length)
    ends = np.array([[n.get_position() for n in b.nodes_ref] for b in bars])
    length = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    # an element under a line mass has a copy of its bay's PBAR (LINE_PBAR0 + k) with
    # the bay's section and the line mass as NSM; its bay is the copy's material's
    bay = np.array([b.pid if b.pid <= LINE_PBAR0 else b.pid_ref.mid for b in bars]) - 1
    np.testing.assert_array_equal(bay, asm.mesh.bay)
    # Grid coordinates are printed to >= 12 digits on stations of at most 30 m.
    np.testing.assert_allclose(length, asm.mesh.length, rtol=0, atol=1e-12 * 30)
    np.testing.assert_allclose(ends[:, :, 1:], 0.0, atol=0)
    k = element.stiffness(r.EI[bay], r.KAG[bay], length)
    np.testing.assert_allclose(k, asm.k_element, rtol=RTOL_SECTION,
                               atol=RTOL_SECTION * np.abs(asm.k_element).max())
    # Orientation vector +Y: plane 1 (I1, K1) is the x-y plane of u and psi.
    for b in bars[:3]:
        np.testing.assert_allclose(b.x, [0.0, 1.0, 0.0])


def test_shear_off_writes_blank_shear_factors(tmp_path, bdf):
    """KAG = inf (Euler-Bernoulli) is NASTRAN's blank K1/K2: infinite shear stiffness."""
    model = _uniform().without_shear()
    assert section_map(model).shear_factor[0] == np.inf
    path = write_bdf(model, tmp_path / "eb.bdf")
    assert np.isinf(read_back(path).KAG).all()
    np.testing.assert_allclose(read_back(path).EI, model.EI, rtol=RTOL_SECTION)


def test_thin_tube_shear_factor_of_the_default_vehicle(vehicle):
    """The default station table is a thin aluminium tube with KAG = 0.5 G A, EA = E A
    (E = 72 GPa, G = 27.5 GPa): K1 must come out as the tube's 0.5, to the 5 significant
    digits of the table."""
    s = section_map(vehicle.configuration("launcher").model)
    assert s.area_from == "EA"
    np.testing.assert_allclose(s.shear_factor, 0.5, rtol=2e-4)
    # Without EA the area of the thin tube of the bay's diameter is used.
    m = vehicle.configuration("launcher").model
    from dataclasses import replace

    s2 = section_map(replace(m, EA=None))
    assert s2.area_from == "diameter"
    np.testing.assert_allclose(s2.area, 8 * m.EI / (72e9 * m.diameter**2), rtol=1e-15)


# --- cards of the attachments ------------------------------------------------------


def test_attachment_cards_on_the_launcher(tmp_path, bdf, vehicle):
    model = vehicle.configuration("launcher").model
    deck = bdf(write_bdf(model, tmp_path / "v.bdf"))
    springs = [e for e in deck.elements.values() if e.type == "CELAS2"]
    grounded = [e for e in springs if e.nodes[1] is None]
    assert sorted((e.c1, e.k) for e in grounded) == sorted(
        [(2, model.springs[0].lateral), (6, model.springs[0].rotational)])
    for e in grounded:
        assert deck.nodes[e.nodes[0]].xyz[0] == model.springs[0].x
    # Slosh: spring from the beam grid's T2 to the slosh grid's T2, its CONM2 and only T2
    # free on the slosh grid; stiffness to round-off (written in large fields).
    for k, s in enumerate(model.slosh):
        g = SLOSH_GRID0 + k + 1
        (sp,) = [e for e in springs if g in e.nodes]
        assert (sp.c1, sp.c2) == (2, 2)
        np.testing.assert_allclose(sp.k, s.stiffness, rtol=RTOL_SECTION)
        beam = deck.nodes[sp.nodes[0]]
        np.testing.assert_allclose([beam.xyz[0], deck.nodes[g].xyz[0]], s.x, rtol=1e-14)
        assert deck.nodes[g].ps == "13456"
        (mass,) = [m for m in deck.masses.values() if m.nid == g]
        np.testing.assert_allclose(mass.mass, s.mass, rtol=RTOL_MASS)
    # Joint: coincident aft grid, rotational spring between the two R3, RBE2 on T2.
    (j,) = model.joints
    (js,) = [e for e in springs if e.c1 == 6 and e.nodes[1] is not None]
    fwd, aft = js.nodes
    assert aft > JOINT_GRID0 and deck.nodes[fwd].xyz[0] == deck.nodes[aft].xyz[0] == j.x
    np.testing.assert_allclose(js.k, j.stiffness, rtol=RTOL_SECTION)
    (rbe,) = [r for r in deck.rigid_elements.values() if r.type == "RBE2"]
    assert (rbe.gn, rbe.cm, rbe.Gmi) == (fwd, "2", [aft])
    # The bar aft of the joint starts on the aft grid, the one forward ends on the fwd.
    bars = [e for e in deck.elements.values() if e.type == "CBAR"]
    assert sum(b.nodes[0] == aft for b in bars) == 1
    assert sum(b.nodes[1] == fwd for b in bars) == 1
    assert not any(b.nodes[1] == aft or b.nodes[0] == fwd for b in bars)
    # Point masses: CONM2 with M and I33 at their stations.
    points = sorted((deck.nodes[m.nid].xyz[0], m.mass, m.I[5]) for m in deck.masses.values()
                    if m.mass > 0 and m.nid < JOINT_GRID0)
    expected = sorted((p.x, p.mass, p.inertia) for p in model.masses)
    np.testing.assert_allclose(points, expected, rtol=RTOL_MASS)
    # Planar: every beam grid holds T1, T3, R1, R2.
    assert {n.ps for nid, n in deck.nodes.items() if nid < SLOSH_GRID0} == {"1345"}


def test_clamps_pins_and_axial_option(tmp_path, bdf):
    """A clamp at a joint holds both rotations; a pin only T2; axial=True frees T1."""
    model = _uniform().add_joint(5.0, 1e6).clamp(5.0).pin(10.0).add_slosh(2.5, 10.0, 1e3)
    deck = bdf(write_bdf(model, tmp_path / "c.bdf", axial=True))
    held = sorted((c.components, tuple(c.node_ids)) for c in deck.spcs[1])
    mesh = assemble_model(model).mesh
    fwd, end = mesh.node_at(5.0) + 1, mesh.node_at(10.0) + 1  # beam node i is GRID i + 1
    assert held == sorted([("26", (fwd,)), ("6", (JOINT_GRID0 + fwd,)), ("2", (end,))])
    assert deck.nodes[1].ps == "345"
    cms = sorted(r.cm for r in deck.rigid_elements.values())
    assert cms == ["1", "12"]  # slosh mass axial with the tank; joint T1 and T2 tied
    assert "SPC = 1" in str(deck.case_control_deck)


def test_case_control_and_bulk_only_deck(tmp_path, bdf):
    path = write_bdf(_uniform(), tmp_path / "run.bdf", n_modes=7, title="test beam")
    deck = bdf(path)
    assert deck.sol == 103
    (eig,) = deck.methods.values()
    assert (eig.type, eig.nd, eig.norm) == ("EIGRL", 7, "MASS")
    cc = str(deck.case_control_deck)
    assert "METHOD = 10" in cc and "TITLE = test beam" in cc and "SPC" not in cc
    assert deck.params["COUPMASS"].values == [1]
    bulk = write_bdf(_uniform(), tmp_path / "bulk.bdf", n_modes=None)
    text = bulk.read_text()
    assert "SOL 103" not in text and "EIGRL" not in text and "BEGIN BULK" not in text
    np.testing.assert_allclose(read_back(bulk).mass, 500.0, rtol=RTOL_MASS)


def test_comments_name_vehicle_source_and_stations(tmp_path, bdf, vehicle):
    model = vehicle.configuration("flight").model
    path = write_bdf(model, tmp_path / "v.bdf", source="my_vehicle.toml")
    text = path.read_text()
    assert model.name in text and "source: my_vehicle.toml" in text
    assert "u = T2, section rotation psi = R3" in text
    mesh = assemble_model(model).mesh
    for i in (0, len(mesh.x) // 2, len(mesh.x) - 1):
        assert f"beam node {i + 1}: station x = {mesh.x[i]:.6f}\n" in text
    assert max(len(ln) for ln in text.splitlines()) <= 80  # NASTRAN reads 80 columns


# --- bad input -------------------------------------------------------------------


def test_bad_input_is_refused_before_writing(tmp_path):
    no_area = StickModel.uniform(10.0, 4, EI=1e7, KAG=1e8, rhoA=50.0)
    with pytest.raises(InputError, match="EA") as err:
        write_bdf(no_area, tmp_path / "a.bdf")
    assert err.value.field == "EA"
    with pytest.raises(InputError, match="axial=True"):
        write_bdf(StickModel.uniform(10.0, 4, EI=1e7, KAG=1e8, rhoA=5.0, diameter=1.0),
                  tmp_path / "b.bdf", axial=True)
    with pytest.raises(InputError, match="must end in"):
        write_bdf(_uniform(), tmp_path / "deck.txt")
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(InputError, match="cannot be created") as err:
        write_bdf(_uniform(), blocker / "deck.bdf")
    assert err.value.field == "path"
    (tmp_path / "d.bdf").mkdir()
    with pytest.raises(InputError, match="directory"):
        write_bdf(_uniform(), tmp_path / "d.bdf")
    for n in (0, 2.5, True):
        with pytest.raises(InputError, match="n_modes"):
            write_bdf(_uniform(), tmp_path / "e.bdf", n_modes=n)
    for name in ("modulus", "shear_modulus"):
        with pytest.raises(InputError, match=name):
            write_bdf(_uniform(), tmp_path / "f.bdf", **{name: -1.0})
    assert not [p for p in tmp_path.rglob("*.bdf") if p.is_file()]  # nothing was written


def test_read_back_of_a_missing_file(tmp_path, bdf):
    with pytest.raises(InputError, match="no such deck"):
        read_back(tmp_path / "missing.bdf")


def test_missing_pynastran_names_the_extra(tmp_path, monkeypatch):
    import importlib

    real = importlib.import_module

    def no_pynastran(name, *args):
        if name.startswith("pyNastran"):
            raise ImportError(f"No module named {name!r}")
        return real(name, *args)

    monkeypatch.setattr(importlib, "import_module", no_pynastran)
    with pytest.raises(ModuleNotFoundError, match=r"missile-dynamics\[nastran\]"):
        write_bdf(_uniform(), tmp_path / "x.bdf")


# --- command line ----------------------------------------------------------------


def test_cli_nastran_writes_deck_and_json_consistent_with_the_api(tmp_path, capsys, bdf,
                                                                   vehicle):
    from loads.cli import main

    assert main(["nastran", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "pitch_inertia_about_cg" in text and "launcher" in text
    assert (tmp_path / "nastran_launcher.bdf").stat().st_size > 0
    assert (tmp_path / "nastran_launcher_mass_properties.csv").stat().st_size > 0
    assert main(["nastran", "--config", "flight", "--time", "60", "--json", "-n", "0",
                 "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    ours = vehicle.configuration("flight", 60.0).model.mass_properties()
    rows = {r["quantity"]: r for r in data["mass_properties"]}
    np.testing.assert_allclose(rows["mass"]["ours"], ours.mass, rtol=1e-15)
    np.testing.assert_allclose(rows["mass"]["deck"], ours.mass, rtol=RTOL_MASS)
    np.testing.assert_allclose(rows["cg_station"]["deck"], ours.cg, rtol=RTOL_MASS)
    np.testing.assert_allclose(rows["pitch_inertia_about_cg"]["deck"], ours.pitch_inertia,
                               rtol=RTOL_INERTIA)
    assert max(data["section_max_relative_difference"].values()) < RTOL_SECTION
    deck = (tmp_path / "nastran_flight_t60.bdf").read_text()
    assert "EIGRL" not in deck  # -n 0: bulk data only
