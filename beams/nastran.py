r"""NASTRAN bulk-data deck of the lateral stick model, written with pyNastran.

pyNastran is an optional dependency (extra ``[nastran]``); it is imported only inside
the functions that need it, and a missing install is reported naming the extra.

Axes and signs
    The deck's basic system is the model's own: basic ``X`` is the station ``x`` (from
    the nose tip, positive aft), ``Y`` the lateral direction ``y`` and ``Z = X x Y``
    (:mod:`beams.conventions`). The lateral deflection is ``u = T2`` and the section
    rotation is ``psi = R3``: ``psi`` is counterclockwise about ``+z`` (from ``+x``
    toward ``+y``), which is NASTRAN's right-hand rotation about ``Z``. A rigid pitch
    rotation ``theta`` gives ``T2 = theta X, R3 = theta`` in NASTRAN and
    ``u = theta x, psi = theta`` here: no sign changes, mode shapes compare one to one.
    A lateral force along ``+y`` is a FORCE along ``+Y``, a couple counterclockwise a
    MOMENT about ``+Z``. NASTRAN's CBAR element forces (plane-1 moments and shear)
    follow its own element convention (Quick Reference Guide, CBAR figures), not
    :data:`beams.conventions.MOMENT_CONVENTION`; this module does not convert them.

What each item becomes (``i`` = beam node, ``k`` = attachment index)
    * beam node: ``GRID i+1`` at ``(x, 0, 0)``; ``PS`` holds the out-of-plane DOFs
      ``3, 4, 5`` (``T3``, torsion ``R1``, out-of-plane bending ``R2``) and the axial
      ``1`` unless ``axial=True``: planar motion in the ``X-Y`` plane.
    * beam element: ``CBAR`` with orientation vector ``v = +Y`` (plane 1 is ``X-Y``),
      one ``PBAR`` and one ``MAT1`` per bay (ids = bay number). For a reference material
      ``E``, ``G`` (default aluminium, as the default vehicle's station table):
      ``A = EA/E`` (or, with no ``EA``, the thin tube ``A = 8 EI/(E d^2)`` of the bay's
      diameter ``d``), ``I1 = I2 = EI/E``, ``J = 2 I1`` (round tube; torsion is held),
      ``K1 = K2 = KAG/(G A)`` (NASTRAN's transverse shear stiffness is ``K1 A G``;
      blank = infinite when ``KAG = inf``), ``RHO = rhoA/A``, ``NSM = 0``. Any positive
      ``E, G`` reproduce ``EI, KAG, EA, rhoA`` exactly; they only set how the products
      are split.
    * line masses: the elements they cover get a copy of their bay's PBAR (ids from
      ``LINE_PBAR0 + 1``, one per bay and line-mass value) with ``NSM`` = the line mass
      per length, so ``RHO A + NSM`` is the element's ``rhoA``.
    * rotary inertia ``rhoI`` (line masses' included): PBAR has no field for the
      section's mass moment of inertia in bending, so it is lumped, ``rhoI L / 2`` per
      element end, in ``CONM2`` ``I33`` at the grids (the rigid-body sum
      ``int rhoI dx`` is exact).
    * point mass: ``CONM2`` (``M``, ``I33`` = pitch inertia about its own centre).
    * slosh mass: its own ``GRID`` at the attachment station (only ``T2`` free, plus
      ``T1`` tied to the beam by an ``RBE2`` when ``axial=True``), a ``CONM2`` and a
      ``CELAS2`` between the two grids' ``T2``.
    * rotational joint: a second, coincident ``GRID`` for the aft section, an ``RBE2``
      making its ``T2`` (and ``T1``) follow the forward grid, a ``CELAS2`` between the
      two ``R3``. Rotational items at the joint station act on the forward grid, as in
      :class:`beams.StickModel`.
    * spring to ground: grounded ``CELAS2`` (one grid, component 2 or 6).
    * clamp / pin: ``SPC1`` set 1 on components ``26`` / ``2`` (and ``6`` of the aft
      grid of a clamped joint).
    * ``PARAM,COUPMASS,1`` (coupled bar mass), ``PARAM,GRDPNT,0`` (weight summary about
      the nose tip), ``PARAM,WTMASS,1.0`` (mass units as given); with ``n_modes``,
      ``SOL 103`` with ``EIGRL`` (mass-normalized, like :class:`beams.Modes`).

What NASTRAN cannot reproduce
    The beam mass. Ours is the consistent mass of the shear-deformable element,
    integrated from the interdependent-interpolation shape functions that depend on
    ``Phi = 12 EI/(KAG L^2)``, with the section rotary inertia ``rhoI`` distributed
    (:mod:`beams.element`). A CBAR's mass comes from ``RHO A + NSM`` only: lumped
    unless ``PARAM,COUPMASS`` > 0, or coupled from NASTRAN's own bar shape functions
    (which, as far as we know, do not depend on ``Phi``), and ``rhoI`` is the lumped
    CONM2 above. The coupled bar mass and the CONM2 lumps reproduce rigid-body motion
    exactly, so the mass properties (mass, CG, pitch inertia) are ours to round-off;
    the elastic frequencies differ by a discretization error that vanishes as elements
    are refined (largest for short, thick elements with large ``Phi``). A lumped bar
    mass (COUPMASS removed) would also move the weight summary's pitch inertia, by up
    to ``sum m_e L_e^2 / 6`` if the lumps carry no rotational term.
    The deck also holds no axial preload: our modes with ``axial_acceleration`` include
    the geometric stiffness of gravity or thrust and the follower-thrust term, a plain
    SOL 103 does not; compare it with ``model.modes(n)`` (no axial acceleration).
    The slosh springs are those of the flight condition the model was built for.

Units: consistent, as the model (SI for the default vehicle); nothing converts. The
reference moduli must be in the model's units.
"""

from __future__ import annotations

import importlib
import textwrap
from dataclasses import dataclass
from importlib.metadata import version
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from beams.assembly import assemble_model, line_mass_per_length
from fem import checks
from fem.compare import dataclass_eq, read_only, summary_repr
from fem.errors import InputError

if TYPE_CHECKING:
    from beams.model import StickModel

EXTRA = "missile-dynamics[nastran]"
# Reference material when none is given: aluminium in SI (Pa). Any positive E, G give the
# same EI, KAG, EA (they only split the products); loads.report.nastran passes the
# vehicle's own material in its units.
DEFAULT_MODULUS = 72.0e9
DEFAULT_SHEAR_MODULUS = 27.5e9
# pyNastran reads a blank PBAR K1/K2 (NASTRAN: infinite shear stiffness) as this value.
PYNASTRAN_BLANK_SHEAR_FACTOR = 1.0e8
# Identification numbers: beam grids 1..n, aft sections of joints and slosh masses in
# their own ranges, so an id tells what a grid is.
JOINT_GRID0 = 100_000  # joint at beam node i: aft-section grid JOINT_GRID0 + i + 1
SLOSH_GRID0 = 200_000  # slosh mass k: grid SLOSH_GRID0 + k + 1
CONM2_EID0, CELAS2_EID0, RBE2_EID0 = 100_000, 200_000, 300_000
MAX_BEAM_NODES = JOINT_GRID0 - 1
LINE_PBAR0 = 100_000  # PBAR of a bay under line masses: LINE_PBAR0 + 1, + 2, ...
SPC_SET, EIGRL_SET = 1, 10
DECK_SUFFIXES = (".bdf", ".dat", ".nas", ".blk")


@dataclass(frozen=True)
class SectionMap:
    """PBAR/MAT1 values of each bay (arrays of shape (n_bays,), model units).

    ``area`` A, ``inertia`` I1 = I2, ``torsion`` J, ``shear_factor`` K1 = K2 (``inf``:
    written blank, infinite shear stiffness), ``density`` RHO; ``modulus`` E and
    ``shear_modulus`` G of every MAT1; ``area_from``: ``"EA"`` or ``"diameter"``.
    """

    area: np.ndarray
    inertia: np.ndarray
    torsion: np.ndarray
    shear_factor: np.ndarray
    density: np.ndarray
    modulus: float
    shear_modulus: float
    area_from: str

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def section_map(model: StickModel, axial: bool = False, modulus: float = DEFAULT_MODULUS,
                shear_modulus: float = DEFAULT_SHEAR_MODULUS) -> SectionMap:
    """Split the model's rigidities into NASTRAN's material and section values.

    ``E I1 = EI``, ``K1 A G = KAG``, ``E A = EA``, ``RHO A = rhoA`` per bay (see the
    module docstring). Raises :class:`InputError` when the area cannot be set: with
    ``axial=True`` the model needs ``EA``; otherwise ``EA`` or ``diameter``.
    """
    E = checks.positive("modulus", modulus)
    G = checks.positive("shear_modulus", shear_modulus)
    if model.EA is not None:
        area, source = model.EA / E, "EA"
    elif axial:
        raise InputError("EA", None, "axial=True needs the axial rigidity EA of every bay "
                                     "(StickModel(EA=...))")
    elif model.diameter is not None:
        # Thin tube of mean diameter d: I = pi d^3 t / 8, A = pi d t, so A = 8 I / d^2.
        area, source = 8.0 * (model.EI / E) / model.diameter**2, "diameter"
    else:
        raise InputError("EA", None, "the PBAR area needs EA (A = EA/E) or the diameter "
                                     "(thin tube A = 8 EI/(E d^2)): give one to the model")
    inertia = model.EI / E
    with np.errstate(over="ignore"):
        k = model.KAG / (G * area)
    return SectionMap(area=area, inertia=inertia, torsion=2.0 * inertia, shear_factor=k,
                      density=model.rhoA / area, modulus=E, shear_modulus=G,
                      area_from=source)


def build_deck(
    model: StickModel,
    *,
    title: str = "",
    n_modes: int | None = 12,
    axial: bool = False,
    modulus: float = DEFAULT_MODULUS,
    shear_modulus: float = DEFAULT_SHEAR_MODULUS,
    source: str = "",
) -> Any:
    """The deck as a ``pyNastran.bdf.bdf.BDF`` object (not written); see :func:`write_bdf`."""
    n_modes = _check_modes(n_modes)
    sections = section_map(model, axial, modulus, shear_modulus)
    bdf_cls, case_control = _pynastran()
    asm = assemble_model(model)
    mesh = asm.mesh
    n_nodes = len(mesh.x)
    if n_nodes > MAX_BEAM_NODES:
        raise InputError("elements_per_bay", model.elements_per_bay,
                         f"the deck numbers beam grids 1-{MAX_BEAM_NODES}; "
                         f"this mesh has {n_nodes} nodes")
    deck = bdf_cls(debug=None)
    spring = _large_field_spring(deck)
    held = "345" if axial else "1345"
    title = title or model.name or "lateral stick model"
    header = _header(model, title, source, sections, axial)
    if n_modes is not None:
        _case_control(deck, case_control, title, n_modes, bool(model.clamps), header)
        header = ""
    deck.add_param("COUPMASS", [1], comment=_fit(header + "coupled (consistent) bar mass"))
    deck.add_param("GRDPNT", [0], comment=" weight summary about the nose tip (basic origin)")
    deck.add_param("WTMASS", [1.0], comment=" mass in the model's units (no weight units)")

    fwd = np.arange(n_nodes) + 1  # forward-section grid of each node
    aft = fwd.copy()              # aft-section grid (differs at a joint)
    for j in model.joints:
        aft[mesh.node_at(j.x)] = JOINT_GRID0 + mesh.node_at(j.x) + 1
    for i, x in enumerate(mesh.x):
        deck.add_grid(int(fwd[i]), [float(x), 0.0, 0.0], ps=held,
                      comment=f" beam node {i + 1}: station x = {x:.6f}")
    _write_sections(deck, model, sections)
    pid = _write_line_sections(deck, model, sections, asm)
    for e in range(n_nodes - 1):
        deck.add_cbar(e + 1, int(pid[e]), [int(aft[e]), int(fwd[e + 1])],
                      [0.0, 1.0, 0.0], None)
    ids = _Counter()
    _write_joints(deck, spring, model, mesh, fwd, aft, held, ids)
    _write_masses(deck, model, asm, fwd, aft, ids)
    _write_slosh(deck, spring, model, mesh, fwd, axial, ids)
    _write_supports(deck, spring, model, mesh, fwd, aft, ids)
    if n_modes is not None:
        deck.add_eigrl(EIGRL_SET, nd=n_modes, norm="MASS",
                       comment=f" lowest {n_modes} modes, mass-normalized")
    return deck


def write_bdf(
    model: StickModel,
    path: str | Path,
    *,
    title: str = "",
    n_modes: int | None = 12,
    axial: bool = False,
    modulus: float = DEFAULT_MODULUS,
    shear_modulus: float = DEFAULT_SHEAR_MODULUS,
    source: str = "",
) -> Path:
    """Write ``model`` as a NASTRAN bulk-data deck (large fields) and return the path.

    Parameters
    ----------
    model : StickModel
        The lateral stick model, supports included (clamps, springs to ground).
    path : str or Path
        Output file ending in .bdf, .dat, .nas or .blk; parent folders are created.
    title : str
        Case-control TITLE and header; default the model's name.
    n_modes : int or None
        ``SOL 103`` with ``EIGRL ND = n_modes`` so the deck runs as it is; ``None``
        writes the bulk data only (for an INCLUDE).
    axial : bool
        Leave the axial DOF ``T1`` free (needs ``EA``); default: held, planar bending.
    modulus, shear_modulus : float
        Reference ``E``, ``G`` of every MAT1 (model units; see the module docstring).
    source : str
        Where the model came from (vehicle file), named in the deck's header.

    Examples
    --------
    >>> from beams import StickModel
    >>> m = StickModel.uniform(10.0, 8, EI=1e7, KAG=1e8, rhoA=50.0, EA=1e9)
    >>> p = write_bdf(m.add_mass(10.0, 200.0), "/tmp/beam.bdf")  # doctest: +SKIP
    """
    path = _check_path(path)
    deck = build_deck(model, title=title, n_modes=n_modes, axial=axial, modulus=modulus,
                      shear_modulus=shear_modulus, source=source)
    try:
        deck.write_bdf(str(path), size=16, is_double=False, enddata=True)
    except OSError as err:
        raise InputError("path", str(path), f"cannot be written: {err}") from None
    return path


@dataclass(frozen=True)
class DeckReadBack:
    """A deck read back with pyNastran, in the stick model's terms (model units).

    Attributes
    ----------
    mass : total mass (pyNastran ``mass_properties``).
    cg : CG station (basic ``X``).
    cg_offset : largest ``|Y|, |Z|`` of the CG (zero for a stick model on the axis).
    pitch_inertia : moment of inertia about the CG around ``Z``: pyNastran's ``Izz`` plus
        ``bar_line_inertia``.
    pynastran_izz : pyNastran's ``Izz`` about the CG as it reports it.
    bar_line_inertia : ``sum m_e L_e^2 / 12`` of the CBARs, from their read-back mass and
        length: pyNastran's mass properties put each bar's mass at its centre, while
        the bar's own line inertia is part of the rigid-body inertia (and of NASTRAN's
        weight summary with coupled mass).
    EI, KAG, EA, rhoA : per PBAR in id order (one per bay, then those of elements under
        line masses): ``E I1``, ``K1 A G`` (``inf`` for a blank K1), ``E A``,
        ``RHO A + NSM``.
    rotary_inertia : sum of the CONM2 ``I33`` on beam grids without a point mass
        ``M`` (the lumped ``int rhoI dx``, line masses included).
    n_grids, n_bars, n_conm2, n_celas2 : card counts.
    """

    mass: float
    cg: float
    cg_offset: float
    pitch_inertia: float
    pynastran_izz: float
    bar_line_inertia: float
    EI: np.ndarray
    KAG: np.ndarray
    EA: np.ndarray
    rhoA: np.ndarray
    rotary_inertia: float
    n_grids: int
    n_bars: int
    n_conm2: int
    n_celas2: int

    def __post_init__(self) -> None:
        read_only(self)  # its arrays as read-only views

    __repr__ = summary_repr  # one line, not the arrays
    __eq__ = dataclass_eq  # by value (the generated == raises on arrays)
    __hash__ = None  # type: ignore[assignment]  # holds arrays


def read_back(path: str | Path) -> DeckReadBack:
    """Read a deck with pyNastran's ``read_bdf`` and compute its mass properties."""
    _pynastran()
    from pyNastran.bdf.bdf import read_bdf  # noqa: PLC0415 - optional [nastran] extra
    from pyNastran.bdf.mesh_utils.mass_properties import mass_properties  # noqa: PLC0415 - optional [nastran] extra

    path = Path(path)
    if not path.is_file():
        raise InputError("path", str(path), "no such deck file")
    deck = read_bdf(str(path), debug=None)
    mass, cg, inertia = mass_properties(deck)
    bars = [e for e in deck.elements.values() if e.type == "CBAR"]
    line = 0.0
    for b in bars:
        p = b.pid_ref
        length = float(np.linalg.norm(b.nodes_ref[1].get_position()
                                      - b.nodes_ref[0].get_position()))
        line += (p.mid_ref.rho * p.A + p.nsm) * length**3 / 12.0
    props = [deck.properties[k] for k in sorted(deck.properties)
             if deck.properties[k].type == "PBAR"]
    E = np.array([p.mid_ref.e for p in props])
    G = np.array([p.mid_ref.g for p in props])
    A = np.array([p.A for p in props])
    k1 = np.array([np.inf if p.k1 in (None, PYNASTRAN_BLANK_SHEAR_FACTOR) else p.k1
                   for p in props])
    conm2 = [m for m in deck.masses.values() if m.type == "CONM2"]
    rot = sum(m.I[5] for m in conm2 if m.mass == 0.0)  # I = [I11, I21, I22, I31, I32, I33]
    return DeckReadBack(
        mass=float(mass), cg=float(cg[0]), cg_offset=float(np.abs(cg[1:]).max()),
        pitch_inertia=float(inertia[2]) + line, pynastran_izz=float(inertia[2]),
        bar_line_inertia=line,
        EI=E * np.array([p.i1 for p in props]), KAG=k1 * A * G, EA=E * A,
        rhoA=np.array([p.mid_ref.rho * p.A + p.nsm for p in props]),
        rotary_inertia=float(rot), n_grids=len(deck.nodes), n_bars=len(bars),
        n_conm2=len(conm2),
        n_celas2=sum(1 for e in deck.elements.values() if e.type == "CELAS2"),
    )


# --- helpers -------------------------------------------------------------------------


class _Counter:
    """Next free id of each card family (CONM2, CELAS2, RBE2)."""

    def __init__(self) -> None:
        self._next = {"CONM2": CONM2_EID0, "CELAS2": CELAS2_EID0, "RBE2": RBE2_EID0}

    def __call__(self, card: str) -> int:
        self._next[card] += 1
        return self._next[card]


def _pynastran() -> tuple[Any, Any]:
    try:
        bdf = importlib.import_module("pyNastran.bdf.bdf")
        ccd = importlib.import_module("pyNastran.bdf.case_control_deck")
    except ImportError as err:
        raise ModuleNotFoundError(
            f"NASTRAN decks need pyNastran: pip install '{EXTRA}' ({err})") from None
    return bdf.BDF, ccd.CaseControlDeck


def _large_field_spring(deck: Any) -> Any:
    """``add_celas2`` of ``deck``, but the card is written in large fields.

    pyNastran writes every spring card in 8-character fields (7 significant digits:
    ``35529.794807`` becomes ``35529.79``); a slosh or joint stiffness must round-trip
    like the other cards, to 12 digits. The subclass changes only the writer.
    """
    from pyNastran.bdf.cards.elements.springs import CELAS2  # noqa: PLC0415 - optional [nastran] extra
    from pyNastran.bdf.field_writer_16 import print_card_16  # noqa: PLC0415 - optional [nastran] extra

    class LargeFieldCELAS2(CELAS2):
        def write_card(self, size: int = 16, is_double: bool = False) -> str:
            return self.comment + print_card_16(self.repr_fields())

    def add(eid: int, k: float, nids: list[int], c1: int, c2: int = 0,
            comment: str = "") -> Any:
        card = deck.add_celas2(eid, k, nids, c1=c1, c2=c2, comment=comment)
        card.__class__ = LargeFieldCELAS2  # same data, only write_card differs
        return card

    return add


def _check_modes(n_modes: int | None) -> int | None:
    if n_modes is None:
        return None
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise InputError("n_modes", n_modes, "must be an integer >= 1, or None (bulk data only)")
    return int(n_modes)


def _check_path(path: str | Path) -> Path:
    p = Path(path)
    if p.suffix.lower() not in DECK_SUFFIXES:
        raise InputError("path", str(p), f"must end in one of {DECK_SUFFIXES}")
    if p.is_dir():
        raise InputError("path", str(p), "is a directory")
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError("path", str(p), f"its folder cannot be created: {err}") from None
    return p


def _fit(text: str, width: int = 78) -> str:
    """Comment text in lines that fit 80 columns with the ``$`` (NASTRAN reads 80)."""
    lines: list[str] = []
    for line in text.split("\n"):
        lines += textwrap.wrap(line.strip(), width, initial_indent=" ",
                               subsequent_indent="   ") or [""]
    return "\n".join(lines)


def _version() -> str:
    try:

        return version("missile-dynamics")
    except Exception:  # not installed (source tree on the path)
        return "unknown"


def _header(model: StickModel, title: str, source: str, s: SectionMap, axial: bool) -> str:
    lines = [
        f" {title}",
        f" lateral stick model of {model.name or 'an unnamed vehicle'}, written by "
        f"missile-dynamics {_version()} (beams.nastran)",
        f" source: {source or 'beams.StickModel built in Python'}",
        " units: consistent, as the model (SI for the default vehicle: N, m, kg, s)",
        " axes: basic X = station from the nose tip (aft +), Y = lateral, Z = X x Y;",
        "   our deflection u = T2, section rotation psi = R3 (no sign change)",
        " planar: GRID PS holds " + ("T3, R1, R2" if axial else "T1, T3, R1, R2")
        + ("; T1 axial free" if axial else ""),
        " grids: 1.. beam nodes; 100001.. aft section at a joint; 200001.. slosh masses",
        f" sections: MAT1 E = {s.modulus:.6g}, G = {s.shear_modulus:.6g} for every bay;",
        f"   PBAR A = {'EA/E' if s.area_from == 'EA' else '8 EI/(E d^2) (thin tube)'}, "
        "I1 = I2 = EI/E, J = 2 I1, K1 = K2 = KAG/(G A), RHO = rhoA/A",
        "   rhoI (section rotary inertia) lumped as CONM2 I33 at the grids",
    ] + ([f"   line masses: NSM of PBARs {LINE_PBAR0 + 1}.. (copies of their bay's PBAR);"
          " their rotary inertia lumped as rhoI"] if model.line_masses else []) + [
        " bar mass differs from the Timoshenko consistent mass in elastic modes only;",
        " no axial preload (geometric stiffness) is in this deck",
    ]
    return "\n".join(lines) + "\n"


def _case_control(deck: Any, case_control: Any, title: str, n_modes: int,
                  has_spc: bool, header: str) -> None:
    deck.executive_control_lines = ["$" + ln for ln in _fit(header.rstrip("\n")).split("\n")]
    deck.executive_control_lines += ["SOL 103", "CEND"]
    deck.sol, deck.sol_iline = 103, len(deck.executive_control_lines) - 2
    lines = [f"TITLE = {title[:64]}", "SUBTITLE = lateral bending modes (missile-dynamics)",
             "ECHO = NONE", f"METHOD = {EIGRL_SET}", "DISPLACEMENT = ALL"]
    if has_spc:
        lines.append(f"SPC = {SPC_SET}")
    deck.case_control_deck = case_control(lines, log=deck.log)


def _write_sections(deck: Any, model: StickModel, s: SectionMap) -> None:
    x = model.stations
    for b in range(len(model.EI)):
        k = None if np.isinf(s.shear_factor[b]) else float(s.shear_factor[b])
        note = (f" bay {b + 1}: x = {x[b]:g} to {x[b + 1]:g}: EI = {model.EI[b]:.6e}, "
                f"KAG = {model.KAG[b]:.6e}, "
                + (f"EA = {model.EA[b]:.6e}, " if model.EA is not None else "")
                + f"rhoA = {model.rhoA[b]:.6e}, rhoI = {model.rhoI[b]:.6e}")
        deck.add_mat1(b + 1, s.modulus, s.shear_modulus, None, rho=float(s.density[b]),
                      comment=_fit(note))
        deck.add_pbar(b + 1, b + 1, A=float(s.area[b]), i1=float(s.inertia[b]),
                      i2=float(s.inertia[b]), j=float(s.torsion[b]), k1=k, k2=k)


def _write_line_sections(deck: Any, model: StickModel, s: SectionMap, asm: Any
                         ) -> np.ndarray:
    """PBARs with ``NSM`` for the elements under line masses; the PBAR id of every
    element (its bay's where no line mass covers it)."""
    mesh = asm.mesh
    nsm = line_mass_per_length(model, mesh)[0]
    pid = mesh.bay + 1
    under = np.flatnonzero(nsm > 0)
    keys = sorted({(int(mesh.bay[e]), float(nsm[e])) for e in under})
    for k, (b, value) in enumerate(keys):
        k1 = None if np.isinf(s.shear_factor[b]) else float(s.shear_factor[b])
        deck.add_pbar(LINE_PBAR0 + k + 1, b + 1, A=float(s.area[b]), i1=float(s.inertia[b]),
                      i2=float(s.inertia[b]), j=float(s.torsion[b]), k1=k1, k2=k1,
                      nsm=value,
                      comment=_fit(f"bay {b + 1} under line masses: NSM = {value:.6e} "
                                   "(line mass per length)"))
    index = {key: LINE_PBAR0 + k + 1 for k, key in enumerate(keys)}
    for e in under:
        pid[e] = index[(int(mesh.bay[e]), float(nsm[e]))]
    return pid


def _write_joints(deck: Any, spring: Any, model: StickModel, mesh: Any, fwd: np.ndarray,
                  aft: np.ndarray, held: str, ids: _Counter) -> None:
    tied = "2" if "1" in held else "12"
    for j in model.joints:
        i = mesh.node_at(j.x)
        deck.add_grid(int(aft[i]), [float(mesh.x[i]), 0.0, 0.0], ps=held,
                      comment=f" joint at station x = {j.x:.6f}: aft section "
                              f"(forward section is grid {fwd[i]})")
        deck.add_rbe2(ids("RBE2"), int(fwd[i]), tied, [int(aft[i])],
                      comment=" joint: aft section follows the forward one laterally")
        spring(ids("CELAS2"), float(j.stiffness), [int(fwd[i]), int(aft[i])],
               c1=6, c2=6, comment=f" joint rotational stiffness at x = {j.x:g}")


def _write_masses(deck: Any, model: StickModel, asm: Any, fwd: np.ndarray,
                  aft: np.ndarray, ids: _Counter) -> None:
    mesh = asm.mesh
    for p in model.masses:
        deck.add_conm2(ids("CONM2"), int(fwd[mesh.node_at(p.x)]), float(p.mass),
                       I=[0.0, 0.0, 0.0, 0.0, 0.0, float(p.inertia)],
                       comment=_fit(f"point mass {p.name or ''} at x = {p.x:g} "
                                    "(I33 = pitch inertia about its centre)"))
    # rhoI L / 2 to each end of every element: the element start is the aft section at
    # a joint, its end the forward section of the next node.
    half = 0.5 * asm.rhoI * mesh.length
    grids = np.concatenate([aft[:-1], fwd[1:]])
    order, lumps = np.unique(grids, return_inverse=True)
    inertia = np.bincount(lumps, weights=np.concatenate([half, half]))
    first = True
    for g, i33 in zip(order, inertia):
        if i33 > 0:
            deck.add_conm2(ids("CONM2"), int(g), 0.0, I=[0.0, 0.0, 0.0, 0.0, 0.0, float(i33)],
                           comment=" section rotary inertia rhoI lumped at the grids"
                           if first else "")
            first = False


def _write_slosh(deck: Any, spring: Any, model: StickModel, mesh: Any, fwd: np.ndarray, axial: bool,
                 ids: _Counter) -> None:
    for k, s in enumerate(model.slosh):
        g, beam = SLOSH_GRID0 + k + 1, int(fwd[mesh.node_at(s.x)])
        deck.add_grid(g, [float(s.x), 0.0, 0.0], ps="3456" if axial else "13456",
                      comment=_fit(f"slosh mass {s.name or k + 1} at station x = {s.x:.6f} "
                                   f"({s.frequency:.4f} Hz uncoupled)"))
        deck.add_conm2(ids("CONM2"), g, float(s.mass))
        spring(ids("CELAS2"), float(s.stiffness), [beam, g], c1=2, c2=2,
               comment=" slosh spring (lateral)")
        if axial:
            deck.add_rbe2(ids("RBE2"), beam, "1", [g],
                          comment=" slosh mass moves axially with the tank")


def _write_supports(deck: Any, spring: Any, model: StickModel, mesh: Any, fwd: np.ndarray,
                    aft: np.ndarray, ids: _Counter) -> None:
    for s in model.springs:
        g = int(fwd[mesh.node_at(s.x)])
        for dof, k in ((2, s.lateral), (6, s.rotational)):
            if k > 0:
                spring(ids("CELAS2"), float(k), [g, 0], c1=dof,
                       comment=f" {'lateral' if dof == 2 else 'rotational'} "
                               f"spring to ground at x = {s.x:g}")
    for c in model.clamps:
        i = mesh.node_at(c.x)
        deck.add_spc1(SPC_SET, "26" if c.rotation else "2", [int(fwd[i])],
                      comment=f" {'clamp' if c.rotation else 'pin'} at x = {c.x:g}")
        if c.rotation and aft[i] != fwd[i]:
            deck.add_spc1(SPC_SET, "6", [int(aft[i])])
