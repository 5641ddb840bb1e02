"""Comparing and tracking modes between configurations (:mod:`beams.correlation`).

Closed forms where there are some: a configuration against itself (cross-orthogonality
the identity for a symmetric problem, the right vectors' own ``Phi^T M Phi`` under a
follower thrust), a cubic field that the Hermite interpolation must reproduce exactly,
a model whose slosh masses are listed in another order (the same physics: the
identity). Then the default vehicle: its modes on its own mesh against a solve on the
mesh refined with another time's stations, and the tracking through its flight times.

Cost: about a dozen small eigen-solves of the default vehicle (0.1-0.2 s each) and a
few of 20-element beams; ~5 s in all.
"""

import doctest
from dataclasses import replace

import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure

from beams import ModeTracks, StickModel, track_modes
from beams import correlation as corr
from beams.assembly import assemble_model
from fem.errors import InputError, ModelError
from loads.vehicle import default_vehicle

TANKS = (("fwd", 3.0, 50.0, 2.0e4), ("aft", 7.0, 80.0, 5.0e4))  # name, x, kg, N/m


def beam(tanks=TANKS, length=10.0, clamp=False) -> StickModel:
    """A 10 m free-free (or tail-clamped) Timoshenko beam with slosh masses: slosh near
    3.2 and 4.0 Hz, first bending above 25 Hz; no axial load, a symmetric problem."""
    m = StickModel.uniform(length, 20, EI=2.0e9, KAG=5.0e9, rhoA=100.0, rhoI=1.0)
    for name, x, mass, k in tanks:
        m = m.add_slosh(x, mass, k, name)
    return m.clamp(length) if clamp else m


@pytest.fixture(scope="module")
def vehicle():
    return default_vehicle()


@pytest.fixture(scope="module")
def flight(vehicle):
    """The default vehicle's flight configurations at its flight times, 10 elastic modes
    each (12 with the rigid pair)."""
    configs = [vehicle.configuration("flight", t) for t in vehicle.flight_times]
    return configs, [c.modes(10) for c in configs]


def normalized_gram(V, M):
    G = V.T @ (M @ V)
    d = np.sqrt(np.diag(G))
    return G / np.outer(d, d)


# --- a configuration against itself ----------------------------------------------------

def test_cross_orthogonality_of_a_symmetric_configuration_with_itself_is_the_identity(vehicle):
    """On the launcher (gravity a fixed-direction load: symmetric K, M-orthogonal modes)
    and for a beam with slosh, X(a, a) = I to round-off, and MAC(a, a) has a unit
    diagonal and pairs every mode with itself."""
    c = vehicle.configuration("launcher")
    for modes, model in ((c.modes(10), c.model), (beam().modes(8), beam())):
        x = modes.cross_orthogonality(modes, model)
        np.testing.assert_allclose(x.values, np.eye(modes.n), atol=1e-9)
        mac = modes.mac(modes)
        np.testing.assert_allclose(np.diag(mac.values), 1.0, rtol=1e-12)
        assert np.all((mac.values >= 0) & (mac.values <= 1 + 1e-12))
        assert [(i, j) for i, j, _ in mac.pairs()] == [(i, i) for i in range(1, modes.n + 1)]


def test_follower_thrust_self_cross_orthogonality_is_the_right_vectors_gram(flight):
    """In flight (follower thrust, non-symmetric) the right eigenvectors are not
    M-orthogonal: X(a, a) is their normalized Gram matrix in the assembled mass, exactly,
    with a unit diagonal, and each mode still pairs with itself."""
    configs, modes = flight
    c, a = configs[0], modes[0]
    M = assemble_model(c.model, (c.thrust_station,)).mass
    x = a.cross_orthogonality(a, c.model)
    np.testing.assert_allclose(x.values, normalized_gram(a.vectors, M), atol=1e-10)
    np.testing.assert_allclose(np.diag(x.values), 1.0, atol=1e-12)
    assert [(i, j) for i, j, _ in x.pairs()] == [(i, i) for i in range(1, a.n + 1)]
    # the MAC, from the full vectors' translations (u and slosh DOFs) directly
    kinds = np.array(a.dofs.kind).astype(str)
    t = (kinds == "u") | np.char.startswith(kinds, "slosh:")
    G = a.vectors[t].T @ a.vectors[t]
    np.testing.assert_allclose(a.mac(a).values, G**2 / np.outer(np.diag(G), np.diag(G)),
                               atol=1e-12)


# --- the common DOF set ----------------------------------------------------------------

def test_missing_nodes_are_interpolated_by_the_element_cubic_exactly():
    """A cubic deflection with psi = u' is what the Hermite shape functions reproduce
    exactly at a station the mesh lacks (a straight line between nodes would not)."""
    a = beam().modes(4)
    other = beam((("fwd", 3.37, 50.0, 2.0e4), ("aft", 6.61, 80.0, 5.0e4))).modes(4)
    p = np.polynomial.Polynomial([0.3, -0.2, 0.05, 0.004])
    V = np.zeros_like(a.vectors)
    V[a.dofs.of_kind("u")] = p(a.x)[:, None]
    V[a.dofs.of_kind("psi")] = p.deriv()(a.x)[:, None]
    cubic = replace(a, vectors=V)
    dofs = corr.common_dofs(a, other)
    S = corr.shapes_on(dofs, cubic)
    kind = np.array(dofs.kind)
    missing = ~np.isin(dofs.x, a.x)
    assert np.count_nonzero(missing) == 2
    np.testing.assert_allclose(S[kind == "u"][:, 0], p(dofs.x), atol=1e-13)
    np.testing.assert_allclose(S[kind == "psi"][:, 0], p.deriv()(dofs.x), atol=1e-13)
    linear = np.interp(dofs.x[missing], a.x, p(a.x))
    assert np.abs(linear - p(dofs.x[missing])).max() > 1e-4


def test_a_refined_mesh_gives_the_same_shapes(flight):
    """The default vehicle at 0 s against itself solved on its mesh plus the 60 s
    mesh's stations: the same modes up to the discretization (measured >= 0.998)."""
    configs, modes = flight
    c, a = configs[0], modes[0]
    extra = tuple(x for x in modes[1].x if np.abs(a.x - x).min() > 1e-6)
    assert len(extra) >= 5
    fine = c.model.modes(12, c.axial_acceleration, c.thrust_station, stations=extra)
    x = a.cross_orthogonality(fine, c.model)
    assert np.abs(np.diag(x.values)).min() > 0.995
    assert np.diag(a.mac(fine).values).min() > 0.995


def test_slosh_dofs_are_matched_by_tank_name_not_order():
    """The same beam with its slosh masses added in the other order (other DOF numbers)
    is the same structure: cross-orthogonality the identity, MAC diagonal 1."""
    a_model, b_model = beam(), beam(TANKS[::-1])
    a, b = a_model.modes(6), b_model.modes(6)   # 6 elastic + the rigid pair
    assert a.slosh_names != b.slosh_names and a.n == 8
    x = a.cross_orthogonality(b, a_model, b_model)
    np.testing.assert_allclose(np.abs(x.values), np.eye(8), atol=1e-8)
    np.testing.assert_allclose(np.diag(a.mac(b).values), 1.0, atol=1e-10)


def test_a_drained_tank_has_no_partner():
    """Tank "aft" drained (no slosh mass) and "fwd" moved: fwd's slosh mode keeps its
    partner, aft's has none (lost forward, born backward); its slosh DOF is zero in
    the configuration without it."""
    full = beam()
    drained = beam((("fwd", 3.5, 40.0, 2.0e4),))
    a, b = full.modes(6), drained.modes(5)
    dofs = corr.common_dofs(a, b)
    assert dofs.tanks == ("fwd", "aft")
    assert not corr.shapes_on(dofs, b)[dofs.slosh_index("aft")].any()
    aft_mode = 1 + int(np.argmax(np.abs(a.slosh_displacement[1])))
    fwd_mode = 1 + int(np.argmax(np.abs(a.slosh_displacement[0])))
    assert a.kind[aft_mode - 1] == a.kind[fwd_mode - 1] == "slosh"
    x = a.cross_orthogonality(b, full, drained)
    assert np.abs(x.values[aft_mode - 1]).max() < 0.5
    forward = track_modes([a, b], [full, drained], [0.0, 1.0], parameter_name="fill")
    lost = [g.mode for g in forward.gaps if g.side == "lost"]
    assert aft_mode in lost and fwd_mode not in lost
    backward = track_modes([b, a], [drained, full], [1.0, 0.0], parameter_name="fill")
    assert aft_mode in [g.mode for g in backward.gaps if g.side == "born" and g.step == 1]


def test_a_shorter_stack_is_zero_where_it_has_no_beam():
    """A stack that ends at 6 m (a dropped stage) has no DOFs aft of it: zero there, and
    the cross-orthogonality stays a cosine."""
    long, short = beam(), beam((TANKS[0],), length=6.0)
    a, b = long.modes(6), short.modes(5)
    dofs = corr.common_dofs(a, b)
    aft = np.isin(dofs.node, np.flatnonzero(dofs.x > 6.0 + 1e-9))
    assert aft.any() and not corr.shapes_on(dofs, b)[aft].any()
    x = a.cross_orthogonality(b, long, short)
    assert np.abs(x.values).max() <= 1 + 1e-12


# --- weighting --------------------------------------------------------------------------

def test_mean_mass_is_symmetric_and_scale_free(flight):
    """X(a, b) = X(b, a)^T with the mean mass; "first" from a is "second" from b; the
    values do not depend on the modes' normalization."""
    configs, modes = flight
    (ca, cb), (a, b) = configs[:2], modes[:2]
    ab = a.cross_orthogonality(b, ca.model, cb.model)
    ba = b.cross_orthogonality(a, cb.model, ca.model)
    np.testing.assert_allclose(ab.values, ba.values.T, atol=1e-12)
    first = a.cross_orthogonality(b, ca.model, cb.model, mass="first")
    second = b.cross_orthogonality(a, cb.model, ca.model, mass="second")
    np.testing.assert_allclose(first.values, second.values.T, atol=1e-12)
    assert not np.allclose(first.values, ab.values, atol=1e-3)  # the weighting matters
    tip = a.normalized("max")
    np.testing.assert_allclose(np.abs(tip.cross_orthogonality(b, ca.model, cb.model).values),
                               np.abs(ab.values), atol=1e-12)
    np.testing.assert_allclose(tip.mac(b).values, a.mac(b).values, atol=1e-12)


# --- tracking --------------------------------------------------------------------------

def test_tracking_through_the_flight_times_matches_shapes(flight):
    """Done criterion: through the default vehicle's flight times every tracked pair has
    |X| >= 0.9 (the cross-orthogonality of that pair, recomputed), and every mode is
    either tracked on or reported lost (born) with a best |X| that no pair took.
    Rigid-body, slosh and first bending (modes 1-7) run through all three times."""
    configs, modes = flight
    models = [c.model for c in configs]
    tracks = track_modes(modes, models, [c.time for c in configs])
    assert tracks.min_link is not None and tracks.min_link >= 0.9
    assert np.array_equal(tracks.number[:7], np.tile(np.arange(1, 8)[:, None], (1, 3)))
    gaps = {(g.step, g.mode, g.side): g for g in tracks.gaps}
    for k in range(1, len(modes)):
        X = np.abs(corr.cross_orthogonality(modes[k - 1], models[k - 1], modes[k],
                                            models[k]).values)
        before, after = tracks.number[:, k - 1], tracks.number[:, k]
        both = (before > 0) & (after > 0)
        np.testing.assert_allclose(tracks.link[both, k], X[before[both] - 1, after[both] - 1])
        assert np.all(tracks.link[both, k] >= 0.9)
        for i in range(1, modes[k - 1].n + 1):
            assert (i in before[both]) != ((k - 1, i, "lost") in gaps)
            if (k - 1, i, "lost") in gaps:  # below the threshold, or its best is taken
                j = int(np.argmax(X[i - 1])) + 1
                assert gaps[k - 1, i, "lost"].best == X[i - 1, j - 1]
                assert X[i - 1, j - 1] < 0.9 or j in after[both]
        for j in range(1, modes[k].n + 1):
            assert (j in after[both]) != ((k, j, "born") in gaps)
    assert "lowest tracked |X|" in repr(tracks)


def test_tracking_follows_shapes_when_frequencies_cross():
    """Sweeping the aft tank's spring moves its slosh frequency from below the forward
    tank's (3.18 Hz) to above it: the modes swap order, and the track of the forward
    tank's slosh keeps its frequency (its mode number changes)."""
    springs = [1.6e4, 2.2e4, 4.2e4, 5.0e4]  # aft tank: 2.25, 2.6, 3.6, 4.0 Hz
    models = [beam((TANKS[0], ("aft", 7.0, 80.0, k)), clamp=True) for k in springs]
    modes = [m.modes(4) for m in models]
    tracks = track_modes(modes, models, springs, parameter_name="aft spring (N/m)")
    assert not tracks.gaps
    fwd = int(np.flatnonzero(tracks.number[:, 0] == 2)[0])  # fwd slosh is mode 2 first
    _, f = tracks.points(fwd)
    np.testing.assert_allclose(f, np.sqrt(2.0e4 / 50.0) / (2 * np.pi), rtol=0.01)
    assert tracks.number[fwd, 0] == 2 and tracks.number[fwd, -1] == 1


def test_examples_run_and_pin_their_numbers():
    """The module's two scripts (the README's "MAC between two configurations" and
    "modes vs time with tracking") run as written and print what they say."""
    result = doctest.testmod(corr, verbose=False)
    assert result.attempted >= 15 and result.failed == 0


# --- output -------------------------------------------------------------------------

def test_tables_and_plots(flight, tmp_path):
    """Tables list one row per tracked point (per mode of a for a correlation); the
    plots are Figures made without pyplot (no figure registered, backend unchanged)."""
    configs, modes = flight
    tracks = track_modes(modes, [c.model for c in configs], [0.0, 60.0, 100.0])
    assert isinstance(tracks, ModeTracks)
    rows = tracks.table()
    assert len(rows) == np.count_nonzero(tracks.number)
    assert set(rows[0]) == {"track", "parameter", "mode", "frequency_hz", "kind",
                            "cross_orthogonality"}
    assert rows[0]["cross_orthogonality"] is None and rows[1]["cross_orthogonality"] > 0.9
    assert tracks.to_csv(tmp_path / "tracks.csv").read_text().startswith("track,")
    x = modes[0].cross_orthogonality(modes[1], configs[0].model, configs[1].model)
    assert [r["mode_a"] for r in x.table()] == list(range(1, 13))
    assert "cross-orthogonality (mean mass)" in repr(x)
    backend = matplotlib.get_backend()
    import matplotlib.pyplot as plt  # noqa: PLC0415 - only to see that nothing used it

    before = plt.get_fignums()
    for fig in (tracks.plot(), x.plot(("0 s", "60 s")), modes[0].mac(modes[1]).plot()):
        assert isinstance(fig, Figure) and fig.axes
    assert plt.get_fignums() == before and matplotlib.get_backend() == backend
    ax = tracks.plot().axes[0]
    assert ax.get_yscale() == "log" and ax.get_legend() is not None  # gaps are marked


# --- bad input --------------------------------------------------------------------------

def test_bad_input_names_the_field(flight):
    configs, modes = flight
    a, model = modes[0], configs[0].model
    with pytest.raises(InputError, match="model"):  # another time's model: other mesh
        a.cross_orthogonality(a, configs[1].model)
    heavier = replace(beam(), rhoA=np.array([200.0]))
    with pytest.raises(InputError, match="generalized masses"):  # same mesh, other mass
        beam().modes(4).cross_orthogonality(beam().modes(4), heavier)
    with pytest.raises(InputError, match="mass"):
        a.cross_orthogonality(a, model, mass="analysis")  # type: ignore[arg-type]
    for bad in (0.0, 1.5, np.nan):
        with pytest.raises(InputError, match="threshold"):
            track_modes([a, a], [model, model], [0.0, 1.0], threshold=bad)
    with pytest.raises(InputError, match="models"):
        track_modes([a, a], [model], [0.0, 1.0])
    unnamed = beam((("", 3.0, 50.0, 2.0e4), ("", 7.0, 80.0, 5.0e4))).modes(4)
    with pytest.raises(InputError, match="slosh_names"):
        unnamed.mac(unnamed)
    small = beam().modes(4)
    rotations = np.isin(np.array(small.dofs.kind), ["psi", "psi_aft"])[:, None]
    V = np.where(rotations, small.vectors, 0.0)  # nothing for the MAC to compare
    with pytest.raises(ModelError, match="mode 1 of a has no norm"):
        replace(small, vectors=V).mac(small)
    tracks = track_modes([a], [model], [0.0])
    assert tracks.n_tracks == a.n and not tracks.gaps and tracks.min_link is None
    with pytest.raises(InputError, match="track"):
        tracks.points(a.n)
