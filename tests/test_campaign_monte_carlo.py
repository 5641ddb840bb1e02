"""Monte-Carlo campaigns: dispersions, vehicle parameters, statistics over the stored
cases, and the same statistics whichever back-end ran them."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from fem.errors import InputError
from loads.campaign import load_campaign, make_case, run_campaign
from loads.campaign.dispersions import Correlation, Dispersion, MonteCarlo
from loads.campaign.envelopes import monte_carlo_statistics
from loads.campaign.spec import Campaign
from loads.campaign.statistics import Level
from loads.campaign.variants import Region, variant
from loads.vehicle import default_vehicle
from loads.vehicle.model import Stage, StationTable, Vehicle

VEHICLE = default_vehicle()
N_DRAWS = 20000
# Kolmogorov-Smirnov critical value at alpha = 1e-3 is 1.95 / sqrt(n): a correct sampler
# fails this one time in a thousand seeds; the seeds here are fixed, so it never flakes.
KS_LIMIT = 1.95 / math.sqrt(N_DRAWS)


def draws(d: Dispersion, seed: int = 7, n: int = N_DRAWS) -> np.ndarray:
    return MonteCarlo("modes", n, seed, (d,)).samples()[:, 0]


@pytest.mark.parametrize("d", [
    Dispersion("speed", "normal", mean=15.0, std=3.0),
    Dispersion("speed", "truncated-normal", mean=5.0, std=4.0, low=0.0),
    Dispersion("zeta", "truncated-normal", mean=0.02, std=0.02, low=0.0, high=0.05),
    Dispersion("exponent", "uniform", low=0.1, high=0.2),
    Dispersion("zeta", "lognormal", mean=0.02, std=0.008),
])
def test_each_distribution_draws_its_law(d):
    x = draws(d)
    ks = stats.kstest(x, d.distribution_object().cdf).statistic
    assert ks < KS_LIMIT
    if d.low is not None:
        assert x.min() >= d.low
    if d.high is not None:
        assert x.max() <= d.high


def test_lognormal_is_given_by_the_value_mean_and_std():
    x = draws(Dispersion("zeta", "lognormal", mean=0.02, std=0.008))
    # standard errors of the sample mean and std: std / sqrt(n), ~std / sqrt(2n) x 1.6
    # for this skew; 4 of them bound a correct sampler
    assert abs(x.mean() - 0.02) < 4 * 0.008 / math.sqrt(N_DRAWS)
    assert abs(x.std(ddof=1) - 0.008) < 4 * 1.6 * 0.008 / math.sqrt(2 * N_DRAWS)


def test_correlated_pairs_have_the_declared_correlation():
    normal = MonteCarlo("release", N_DRAWS, 3, (
        Dispersion("speed", "normal", mean=15.0, std=3.0),
        Dispersion("exponent", "normal", mean=0.14, std=0.03)),
        (Correlation("speed", "exponent", -0.6),)).samples()
    r = np.corrcoef(normal.T)[0, 1]
    # sampling error of r is (1 - r^2) / sqrt(n) = 0.0045; 4 of them
    assert abs(r + 0.6) < 4 * (1 - 0.36) / math.sqrt(N_DRAWS)
    uni = MonteCarlo("release", N_DRAWS, 3, (
        Dispersion("speed", "uniform", low=5.0, high=25.0),
        Dispersion("exponent", "uniform", low=0.1, high=0.2)),
        (Correlation("speed", "exponent", 0.5),)).samples()
    rho_s = stats.spearmanr(uni[:, 0], uni[:, 1]).statistic
    assert abs(rho_s - 6 / np.pi * np.arcsin(0.25)) < 4 / math.sqrt(N_DRAWS)


def test_same_seed_same_cases_and_a_smaller_count_is_a_prefix():
    disp = (Dispersion("speed", "normal", mean=15.0, std=3.0),
            Dispersion("zeta", "uniform", low=0.01, high=0.03))
    a = MonteCarlo("release", 200, 11, disp).case_parameters()
    b = MonteCarlo("release", 200, 11, disp).case_parameters()
    c = MonteCarlo("release", 50, 11, disp).case_parameters()
    d = MonteCarlo("release", 200, 12, disp).case_parameters()
    assert a == b and a[:50] == c and a != d


@pytest.mark.parametrize("kwargs, field", [
    (dict(distribution="gamma", mean=1.0, std=1.0), "distribution"),
    (dict(distribution="normal", mean=1.0), "std"),
    (dict(distribution="normal", mean=1.0, std=0.0), "std"),
    (dict(distribution="normal", mean=1.0, std=1.0, low=0.0), "low"),
    (dict(distribution="uniform", low=2.0, high=1.0), "high"),
    (dict(distribution="lognormal", mean=-1.0, std=1.0), "mean"),
    (dict(distribution="truncated-normal", mean=1.0, std=1.0), "low"),
    (dict(distribution="truncated-normal", mean=0.0, std=1.0, low=50.0), "low"),
    (dict(distribution="normal", mean=float("nan"), std=1.0), "mean"),
])
def test_bad_dispersions_name_the_field(kwargs, field):
    with pytest.raises(InputError) as err:
        Dispersion("speed", **kwargs)
    assert err.value.field == f"dispersion of speed {field}"


def test_bad_correlations_are_refused():
    disp = (Dispersion("a", "normal", mean=0.0, std=1.0),
            Dispersion("b", "normal", mean=0.0, std=1.0),
            Dispersion("c", "normal", mean=0.0, std=1.0))
    with pytest.raises(InputError, match="must lie in"):
        Correlation("a", "b", 1.0)
    with pytest.raises(InputError, match="'d' is not a dispersed parameter"):
        MonteCarlo("x", 10, 1, disp, (Correlation("a", "d", 0.5),))
    with pytest.raises(InputError, match="not positive definite"):
        MonteCarlo("x", 10, 1, disp, (Correlation("a", "b", 0.9), Correlation("b", "c", 0.9),
                                      Correlation("a", "c", -0.9)))


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "mc.toml"
    p.write_text("[campaign]\nname = \"mc\"\n" + text)
    return p


@pytest.mark.parametrize("text, message", [
    ("[[monte_carlo]]\nanalysis = \"modes\"\ncases = 3\n"
     "time = { distribution = \"uniform\", low = 0.0, high = 10.0 }\n",
     "seed: is required"),
    ("[[monte_carlo]]\nanalysis = \"ground-wind\"\ncases = 3\nseed = 1\n"
     "n_modes = { distribution = \"uniform\", low = 4.0, high = 8.0 }\n",
     "n_modes"),
    ("[[monte_carlo]]\nanalysis = \"ground-wind\"\ncases = 3\nseed = 1\n"
     "speeed = { distribution = \"uniform\", low = 4.0, high = 8.0 }\n",
     "did you mean 'speed'"),
    ("[[monte_carlo]]\nanalysis = \"ground-wind\"\ncases = 3\nseed = 1\n"
     "speed = { distribution = \"uniform\", low = 4.0, hi = 8.0 }\n",
     "speed hi = 8.0: unknown"),
    ("[[monte_carlo]]\nanalysis = \"ground-wind\"\ncases = 0\nseed = 1\n"
     "speed = { distribution = \"uniform\", low = 4.0, high = 8.0 }\n",
     "cases = 0"),
    ("[[monte_carlo]]\nanalysis = \"ground-wind\"\ncases = 3\nseed = 1\n"
     "\"stiffness_scale.tail\" = { distribution = \"normal\", mean = 1.0, std = 0.05 }\n",
     "names no region"),
    ("[regions]\ntail = [30.0, 20.0]\n[[monte_carlo]]\nanalysis = \"modes\"\ncases = 3\n"
     "seed = 1\n\"mass_scale.tail\" = { distribution = \"normal\", mean = 1.0, std = 0.05 }\n",
     "x_aft must lie aft"),
    ("[statistics]\nlevels = [\"99/90\"]\n[[monte_carlo]]\nanalysis = \"modes\"\ncases = 3\n"
     "seed = 1\nmass_scale = { distribution = \"normal\", mean = 1.0, std = 0.05 }\n",
     "P<percent>"),
])
def test_bad_monte_carlo_tables_fail_before_running(tmp_path, text, message):
    with pytest.raises(InputError, match=message.replace("(", r"\(")):
        load_campaign(write(tmp_path, text))


def test_a_dispersed_stiffness_is_refused_when_the_draw_is_not_positive(tmp_path):
    text = ("[[monte_carlo]]\nanalysis = \"modes\"\ncases = 200\nseed = 1\n"
            "stiffness_scale = { distribution = \"normal\", mean = 1.0, std = 0.5 }\n")
    with pytest.raises(InputError, match="stiffness_scale = -"):
        load_campaign(write(tmp_path, text))


def test_regional_factors_scale_only_their_bays():
    x = VEHICLE.table.stations
    mid = 0.5 * (x[1:] + x[:-1])
    region = Region("aft", float(mid[len(mid) // 2]), float(x[-1]))
    v = variant(VEHICLE, {"stiffness_scale.aft": 1.1, "mass_scale.aft": 0.9,
                          "mass_scale": 2.0}, (region,))
    inside = mid >= region.start
    assert np.array_equal(v.table.EI[inside], VEHICLE.table.EI[inside] * 1.1)
    assert np.array_equal(v.table.EI[~inside], VEHICLE.table.EI[~inside])
    assert np.array_equal(v.table.EA[inside], VEHICLE.table.EA[inside] * 1.1)
    # overlapping factors multiply
    assert np.allclose(v.table.rhoA[inside], VEHICLE.table.rhoA[inside] * 1.8, rtol=1e-15)
    assert np.array_equal(v.table.rhoA[~inside], VEHICLE.table.rhoA[~inside] * 2.0)
    assert variant(VEHICLE, {"speed": 3.0}) is VEHICLE


def test_scaling_stiffness_and_mass_together_keeps_a_bare_beam_s_frequencies():
    # A bay-only structure: scaling EI, KAG (stiffness) and rhoA, rhoI (mass) by the same
    # factor leaves omega^2 = k / m, i.e. every mode's frequency, unchanged; stiffness
    # alone by s scales them by sqrt(s) (no joints, liquids or masses on this beam).
    # (coasting at 20 s: no thrust, so no axial load, whose geometric stiffness would
    # not scale)
    n = 6
    table = StationTable(np.linspace(0.0, 12.0, n + 1), EI=np.linspace(2e7, 1e7, n),
                         KAG=np.full(n, 5e8), EA=np.full(n, 1e9), rhoA=np.full(n, 150.0),
                         rhoI=np.full(n, 2.0), diameter=np.full(n, 0.8))
    v = Vehicle("bare", table, (Stage(1, 0.0, 10.0, 1e5, 12.0, 12.0),))
    f0 = v.configuration("flight", 20.0).modes(6).frequency[2:]
    both = variant(v, {"stiffness_scale": 1.7, "mass_scale": 1.7}).configuration(
        "flight", 20.0).modes(6).frequency[2:]
    stiff = variant(v, {"stiffness_scale": 1.7}).configuration("flight", 20.0).modes(6)
    assert np.allclose(both, f0, rtol=1e-9)
    assert np.allclose(stiff.frequency[2:], f0 * math.sqrt(1.7), rtol=1e-9)


def test_rise_time_changes_the_thrust_case_and_needs_a_longitudinal_table():
    v = variant(VEHICLE, {"rise_time": 0.25})
    assert v.longitudinal.rise_time == 0.25 and VEHICLE.longitudinal.rise_time != 0.25
    from dataclasses import replace
    with pytest.raises(InputError, match="no \\[longitudinal\\] table"):
        variant(replace(VEHICLE, longitudinal=None), {"rise_time": 0.25})


def test_regions_enter_the_store_key(tmp_path):
    from loads.campaign.store import case_key
    region_a, region_b = Region("aft", 20.0, 30.0), Region("aft", 25.0, 30.0)
    case = make_case("c", "modes", **{"stiffness_scale.aft": 1.1})
    ka = case_key(Campaign("a", (case,), VEHICLE, (region_a,)).cases[0], VEHICLE)
    kb = case_key(Campaign("b", (case,), VEHICLE, (region_b,)).cases[0], VEHICLE)
    assert ka != kb


MC_TEXT = """
[statistics]
levels = ["P99.87/50", "P99/90"]

[[monte_carlo]]
analysis = "ground-wind"
cases = {n}
seed = 20261216
sweep_points = 2
speed = {{ distribution = "truncated-normal", mean = 12.0, std = 4.0, low = 2.0 }}
zeta = {{ distribution = "lognormal", mean = 0.015, std = 0.005 }}
correlation = [{{ pair = ["speed", "zeta"], coefficient = 0.3 }}]
"""


def stored_outputs(store: Path, output: str) -> dict[str, np.ndarray]:
    """Each case's values of ``output``, read from the store's JSON files directly."""
    out = {}
    for f in store.glob("*.json"):
        body = json.loads(f.read_text())
        for o in body["output"]["stations_outputs"]:
            if o["name"] == output:
                out[body["name"]] = np.asarray(o["values"], float)
    return out


def test_thousand_case_monte_carlo_same_statistics_on_every_back_end(tmp_path):
    """The Done-when case: 1,000 dispersed ground-wind cases of the default vehicle run
    serially, in 2 processes and on a 2-worker LocalCluster give the same statistics
    (to the last bit: each case is a pure function of its draw), and the tolerance
    limits equal a direct scipy computation on the stored outputs."""
    distributed = pytest.importorskip("dask.distributed")
    camp = load_campaign(write(tmp_path, MC_TEXT.format(n=1000)))
    assert len(camp.cases) == 1000
    serial = run_campaign(camp, tmp_path / "serial", progress=False)
    procs = run_campaign(camp, tmp_path / "procs", workers=2, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        dask = run_campaign(camp, tmp_path / "dask", scheduler=client, progress=False)
    for r in (serial, procs, dask):
        assert r.failed == () and len(r.computed) == 1000
    s = [monte_carlo_statistics(r) for r in (serial, procs, dask)]
    (group,) = s[0]
    name = "ground_wind_resultant_moment"
    ref = s[0][group][name]
    for other in s[1:]:
        o = other[group][name]
        assert np.array_equal(o.mean, ref.mean) and np.array_equal(o.std, ref.std)
        assert [lim.normal.tolist() for lim in o.limits] == \
            [lim.normal.tolist() for lim in ref.limits]
        assert o.max_case == ref.max_case
    # independent: straight from the JSON records, scipy's noncentral t
    values = stored_outputs(tmp_path / "dask", name)
    v = np.stack([values[c.name] for c in camp.cases])
    n = v.shape[0]
    for lim, (p, c) in zip(ref.limits, ((0.9987, 0.5), (0.99, 0.9))):
        k = stats.nct.ppf(c, n - 1, stats.norm.ppf(p) * np.sqrt(n)) / np.sqrt(n)
        expect = v.mean(axis=0) + k * v.std(axis=0, ddof=1)
        assert np.allclose(lim.normal, expect, rtol=1e-12, atol=0)
        # distribution-free: the r-th largest with P(Binomial(n, p) <= n - r) >= c
        r = max(r for r in range(1, n + 1) if stats.binom.cdf(n - r, n, p) >= c)
        assert np.array_equal(lim.order_bound, np.sort(v, axis=0)[n - r])
    assert ref.limits[1].cases_needed == 230   # ln(0.1) / ln(0.99) = 229.1
    assert ref.limits[0].level == Level(0.9987, 0.5)
    j = int(np.argmax(v.max(axis=0)))
    assert ref.max_case[j] == camp.cases[int(np.argmax(v[:, j]))].name


def test_growing_a_monte_carlo_campaign_reuses_the_stored_cases(tmp_path):
    small = load_campaign(write(tmp_path, MC_TEXT.format(n=20)))
    run_campaign(small, tmp_path / "s", progress=False)
    big = load_campaign(write(tmp_path, MC_TEXT.format(n=30)))
    again = run_campaign(big, tmp_path / "s", progress=False)
    assert len(again.reused) == 20 and len(again.computed) == 10


def test_the_readme_monte_carlo_example_reads_and_runs(tmp_path):
    readme = (Path(__file__).parents[1] / "README.md").read_text()
    start = readme.index("### Monte-Carlo campaigns")
    block = readme[readme.index("```toml", start) + 7:readme.index("```", readme.index(
        "```toml", start) + 7)]
    camp = load_campaign(write(tmp_path, block.replace("cases = 1000", "cases = 2")))
    (mc,) = camp.monte_carlo
    assert mc.parameters == ("speed", "zeta", "exponent", "stiffness_scale.aft_skirt")
    assert [r.name for r in camp.cases[0].regions] == ["aft_skirt"]
    res = run_campaign(camp, tmp_path / "s", progress=False)
    assert res.failed == ()
    # each case flew its own vehicle: the aft skirt's stiffness factor differs per case
    factors = [c.parameters["stiffness_scale.aft_skirt"] for c in camp.cases]
    assert factors[0] != factors[1]
    assert all(c.vehicle(VEHICLE).table.EI[-1] == VEHICLE.table.EI[-1] * f
               for c, f in zip(camp.cases, factors))


def test_statistics_command_writes_tables_and_the_convergence_plot(tmp_path, capsys):
    from loads.cli import main
    path = write(tmp_path, MC_TEXT.format(n=12))
    assert main(["statistics", "--campaign", str(path), "--out", str(tmp_path / "o")]) == 0
    text = capsys.readouterr().out
    assert "statistical loads: ground_wind_resultant_moment over monte_carlo #1" in text
    assert "order bound: needs 230 cases, 12 run" in text
    folder = tmp_path / "o" / "statistics"
    assert (folder / "statistics_1_convergence.png").is_file()
    rows = (folder / "statistics_1_ground_wind_resultant_moment.csv").read_text().splitlines()
    assert rows[0].startswith("station_m,n,mean_N_m,std_N_m,maximum_N_m,max_case,")
    assert len(rows) == 1 + VEHICLE.table.n_bays + 1
    # rerun: every case read back from the store, the same table
    assert main(["statistics", "--campaign", str(path), "--out", str(tmp_path / "o")]) == 0
    assert capsys.readouterr().out == text.replace("12 computed now, 0 read", "0 computed "
                                                   "now, 12 read")


def test_statistics_applies_only_with_a_monte_carlo_campaign():
    from loads.options import StatisticsOptions
    from loads.report.sections import ANALYSES as SECTIONS
    from loads.vehicle import default_vehicle_path
    a = SECTIONS["statistics"]
    assert a.applies(VEHICLE, StatisticsOptions()) is None       # the file declares one
    own = load_campaign(default_vehicle_path(), VEHICLE)
    assert len(own.cases) == 300 and len(own.groups()) == 1
    from dataclasses import replace
    assert "not read from a file" in a.applies(replace(VEHICLE, source=None),
                                               StatisticsOptions())


def test_support_travel_sets_the_release_time_of_a_sequential_release():
    from loads.analyses.release import liftoff_acceleration, release_schedule
    from loads.vehicle.examples import example_vehicle
    v = example_vehicle("nike_tomahawk")
    shoe = v.launcher.supports[-1]   # the aft shoe, the last to leave the rail
    moved = variant(v, {f"travel.{shoe.name}": 2.0 * shoe.travel})
    cfg = v.configuration("launcher")
    a = liftoff_acceleration(v.phase(0.0).thrust, cfg.mass, v.g)

    def when(launcher):
        return next(ev.time for ev in release_schedule(launcher, a) if shoe.name in ev.names)

    t0, t1 = when(v.launcher), when(moved.launcher)
    # t = sqrt(2 d / a): twice the travel, sqrt(2) times later
    assert t1 == pytest.approx(math.sqrt(2.0) * t0, rel=1e-12)
    with pytest.raises(InputError, match="names no launcher support"):
        Campaign("t", (make_case("c", "release", **{"travel.aft shoe": 1.0}),), v)
    with pytest.raises(InputError, match="no \\[launcher\\]"):
        from dataclasses import replace
        variant(replace(v, launcher=None), {f"travel.{shoe.name}": 1.0})


def test_normal_loads_are_not_flagged_and_skewed_ones_are():
    """The normality flag tests the order statistic against its Beta law under the
    fitted normal (1 % significance per station): 13 stations of 1,000 exactly normal
    cases flag at most a few stations in a few seeds; lognormal loads flag all."""
    from loads.campaign.statistics import output_statistics
    names = tuple(str(i) for i in range(1000))
    flagged = 0
    for seed in range(10):
        v = np.random.default_rng(seed).normal(10.0, 2.0, (1000, 13))
        st = output_statistics("m", "moment", np.arange(13.0), v, names)
        flagged += sum(int(lim.not_normal.sum()) for lim in st.limits)
    # 10 seeds x 13 stations x 2 levels x 1 % = 2.6 expected (correlated levels): < 10
    assert flagged < 10
    v = np.random.default_rng(0).lognormal(0.0, 0.6, (1000, 13))
    st = output_statistics("m", "moment", np.arange(13.0), v, names)
    assert all(lim.not_normal.all() for lim in st.limits)


def test_vehicle_parameters_that_cannot_apply_fail_when_the_file_is_read(tmp_path):
    from loads.vehicle.examples import example_path
    mc = ("[[monte_carlo]]\nanalysis = \"modes\"\ncases = 3\nseed = 1\n"
          "{key} = {{ distribution = \"normal\", mean = 1.0, std = 0.01 }}\n")
    with pytest.raises(InputError, match="holds no bay midpoint"):
        load_campaign(write(tmp_path, "[regions]\nsliver = [0.1, 0.2]\n"
                            + mc.format(key="\"stiffness_scale.sliver\"")))
    with pytest.raises(InputError, match="only on a sequential launcher"):
        load_campaign(write(tmp_path, mc.format(key="\"travel.support\"").replace(
            "mean = 1.0", "mean = 0.5")))
    from loads.vehicle import load_vehicle
    v = load_vehicle(example_path("nike_tomahawk"))
    with pytest.raises(InputError, match="no \\[longitudinal\\] table"):
        load_campaign(write(tmp_path, mc.format(key="rise_time")), v)
    with pytest.raises(InputError, match="unquoted dotted key"):
        load_campaign(write(tmp_path, mc.format(key="stiffness_scale.aft")))


def test_two_unnamed_sets_get_distinct_names(tmp_path):
    one = ("[[monte_carlo]]\nanalysis = \"modes\"\ncases = 2\nseed = {s}\n"
           "time = {{ distribution = \"uniform\", low = 0.0, high = 10.0 }}\n")
    camp = load_campaign(write(tmp_path, one.format(s=1) + one.format(s=2)))
    assert [c.name for c in camp.cases] == ["modes MC1 1", "modes MC1 2", "modes MC2 1",
                                            "modes MC2 2"]
    assert len(camp.groups()) == 2


def test_a_rail_releases_its_forward_shoe_first():
    from loads.vehicle.examples import example_vehicle
    v = example_vehicle("nike_tomahawk")
    fwd, aft = v.launcher.supports[0], v.launcher.supports[-1]
    with pytest.raises(InputError, match="would let go before"):
        variant(v, {f"travel.{aft.name}": 0.5 * fwd.travel})
