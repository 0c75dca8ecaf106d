"""The 6-DOF ascent over the rotating WGS-84 Earth: its kernel against closed forms and a second method."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from spaceplane.environment.planet import get_planet
from spaceplane.errors import SpaceplaneError
from spaceplane.kernels import closedloop as ck
from spaceplane.kernels import rigidbody as rb
from spaceplane.kernels.rigidcore import geodetic, gravitation
from spaceplane.simulation.sixdof_ascent import LaunchSite, initial_state, prepare_sixdof, simulate_sixdof
from spaceplane.vehicles import load_vehicle

DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("nal-spaceplane")


@pytest.fixture(scope="module")
def spherical(vehicle):
    return prepare_sixdof(vehicle, turbulence="none", earth="spherical")


def _still_wgs84(vehicle, **kw):
    """A WGS-84 set-up on the vehicle's own sphere, not turning, without J2: the spherical Earth."""
    env = vehicle.environment
    planet = dataclasses.replace(
        get_planet("wgs84"),
        radius_m=env.planet_radius_m,
        flattening=0.0,
        j2=0.0,
        omega_rad_s=0.0,
        mu_m3_s2=env.gravity_mps2 * env.planet_radius_m**2,
    )
    return prepare_sixdof(vehicle, turbulence="none", earth="wgs84", planet=planet, **kw)


def _coasting(setup):
    """The set-up's rigid-body parameters without airloads, thrust or mass flow (a point mass in vacuum)."""
    par = setup.model.par.copy()
    par[rb.P_S] = 0.0
    par[rb.P_T0] = par[rb.P_DTDV] = par[rb.P_DTDH] = par[rb.P_MDOT] = 0.0
    return par


def _level(V, h_state, azimuth_frame=True):
    """A level flight along the launch frame's downrange axis at speed V (body axes = L)."""
    x = np.zeros(rb.N_RIGID)
    x[rb.I_H], x[rb.I_U], x[rb.I_Q0], x[rb.I_M] = h_state, V, 1.0, 1.0e5
    return x


def _h_ddot_and_cross(par, x, model):
    """d^2 h / dt^2 and d V_Ly / dt of a state, by the complex step along its own derivative."""
    xdot = np.zeros(rb.N_RIGID)
    rb.rhs(x, np.zeros(4), par, model.aero_mach, model.aero, model.polar_mach, model.polar, model.atm, xdot)
    eps = 1e-20
    xc = x + 1j * eps * xdot
    e0, e1, e2, e3 = xc[rb.I_Q0 : rb.I_Q3 + 1]
    u, v, w = xc[rb.I_U : rb.I_W + 1]
    nq2 = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3
    vz = (2 * (e1 * e3 - e0 * e2) * u + 2 * (e2 * e3 + e0 * e1) * v + (e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3) * w) / nq2
    vy = (2 * (e1 * e2 + e0 * e3) * u + (e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3) * v + 2 * (e2 * e3 - e0 * e1) * w) / nq2
    return -vz.imag / eps, vy.imag / eps


def test_still_wgs84_is_the_spherical_earth(vehicle, spherical):
    """omega = J2 = f = 0 and mu = g0 R^2: the rotating model's run is the spherical one (state tolerance)."""
    still = _still_wgs84(vehicle)
    a = simulate_sixdof(vehicle, setup=spherical, seed=0)
    b = simulate_sixdof(vehicle, setup=still, seed=0)
    assert b.summary_values["final_time_s"] == pytest.approx(a.summary_values["final_time_s"], abs=1e-6)
    for name, tol in (
        ("h_m", 1e-4),
        ("V_mps", 1e-6),
        ("alpha_deg", 1e-8),
        ("theta_deg", 1e-8),
        ("downrange_m", 1e-3),
        ("elevator_deg", 1e-8),
        ("mass_kg", 1e-6),
    ):
        assert np.max(np.abs(b.history[name] - a.history[name])) < tol, name
    # and the launch site's latitude and longitude follow the great circle: due east along the equator
    s = b.summary()
    assert s["final_latitude_deg"] == pytest.approx(0.0, abs=1e-9)
    arc = b.summary_values["final_downrange_m"] / vehicle.environment.planet_radius_m / DEG
    assert s["final_longitude_deg"] == pytest.approx(arc, rel=1e-12)
    assert s["final_inertial_speed_mps"] == pytest.approx(a.history["V_mps"][-1], rel=2e-3)


def test_eastward_equatorial_launch_starts_with_the_earths_465_mps(vehicle):
    setup = prepare_sixdof(vehicle, turbulence="none", earth="wgs84", launch_latitude_deg=0.0, azimuth_deg=90.0)
    x0 = initial_state(setup)
    init = setup.base.initial
    omega_r = get_planet("wgs84").omega_rad_s * (get_planet("wgs84").radius_m + init.h_m)
    V, g = init.V_mps, init.gamma_deg * DEG
    expected = math.sqrt(V * V + 2 * V * omega_r * math.cos(g) + omega_r**2)
    assert rb.inertial_speed(x0, setup.model.par) == pytest.approx(expected, rel=1e-12)
    assert 465.0 < omega_r < 467.0 and expected - V > 460.0
    # the air data start at the initial altitude above the ellipsoid
    assert rb.air_altitude(x0, setup.model.par) == pytest.approx(init.h_m, abs=1e-6)
    # westward: the Earth's speed subtracted
    west = prepare_sixdof(vehicle, turbulence="none", earth="wgs84", azimuth_deg=270.0)
    assert rb.inertial_speed(initial_state(west), west.model.par) == pytest.approx(
        math.sqrt(V * V - 2 * V * omega_r * math.cos(g) + omega_r**2), rel=1e-12
    )


@pytest.mark.parametrize("lat, azimuth", [(0.0, 90.0), (0.0, 0.0), (30.4, 90.0), (-45.0, 90.0)])
def test_coriolis_and_centrifugal_accelerations_in_closed_form(vehicle, lat, azimuth):
    """Level flight at 3.5 km/s on a sphere turning at omega (no J2): the vertical acceleration is
    V^2/r - mu/r^2 + 2 omega V cos(lat) sin(az) + omega^2 r cos^2(lat), the one to the right
    2 omega V sin(lat) + omega^2 r sin(lat) cos(lat) (heading east): the Coriolis 2 Omega V is 0.51 m/s^2."""
    wgs = get_planet("wgs84")
    planet = dataclasses.replace(wgs, flattening=0.0, j2=0.0)
    setup = prepare_sixdof(
        vehicle, turbulence="none", earth="wgs84", planet=planet, launch_latitude_deg=lat, azimuth_deg=azimuth
    )
    par = _coasting(setup)
    V = 3500.0
    h = 30000.0
    x = _level(V, h)
    r = wgs.radius_m + h
    om, mu = wgs.omega_rad_s, wgs.mu_m3_s2
    h_dd, right = _h_ddot_and_cross(par, x, setup.model)
    cl, sl, sa = math.cos(lat * DEG), math.sin(lat * DEG), math.sin(azimuth * DEG)
    assert h_dd == pytest.approx(V * V / r - mu / r**2 + 2 * om * V * cl * sa + om * om * r * cl * cl, abs=1e-12)
    if azimuth == 90.0:
        assert right == pytest.approx(2 * om * V * sl + om * om * r * sl * cl, abs=1e-12)
    # without rotation, neither
    par[rb.P_OMEGA] = 0.0
    h0, right0 = _h_ddot_and_cross(par, x, setup.model)
    assert h0 == pytest.approx(V * V / r - mu / r**2, abs=1e-12) and right0 == pytest.approx(0.0, abs=1e-12)
    if lat == 0.0 and azimuth == 90.0:
        assert h_dd - h0 - om * om * r == pytest.approx(2 * om * V, abs=1e-12) and 0.5 < 2 * om * V < 0.52


def test_coasting_flight_matches_an_inertial_integration_with_j2(vehicle):
    """Second method: a point mass in vacuum over the rotating WGS-84 Earth with J2 for 60 s, flown by the
    kernel in its launch-frame coordinates, against DOP853 in the inertial frame with the planet's own
    J2 gravitation (spaceplane.kernels.rigidcore), rotated into the Earth-fixed frame at 60 s."""
    wgs = get_planet("wgs84")
    site = {"launch_latitude_deg": 30.4, "launch_longitude_deg": 131.0, "azimuth_deg": 60.0}
    setup = prepare_sixdof(vehicle, turbulence="none", earth="wgs84", **site)
    par = _coasting(setup)
    m = setup.model
    launch = setup.launch
    # climbing at 10 deg, 2 km/s relative to the Earth, body axes along the velocity
    g = 10 * DEG
    x0 = _level(2000.0, launch.h_state_m)
    x0[rb.I_Q0], x0[rb.I_Q2] = math.cos(g / 2), math.sin(g / 2)
    dt, n = 0.01, 6000
    out = rb.rk4(x0, dt, n, n, np.zeros((1, 4)), par, m.aero_mach, m.aero, m.polar_mach, m.polar, m.atm)[-1]

    def ecef(h, xr, yr):
        lam, phi = xr / wgs.radius_m, yr / wgs.radius_m
        r = wgs.radius_m + h
        return launch.axes @ (
            r * np.array([math.cos(phi) * math.cos(lam), math.cos(phi) * math.sin(lam), -math.sin(phi)])
        )

    r0 = ecef(x0[rb.I_H], 0.0, 0.0)
    v_launch = 2000.0 * np.array([math.sin(g), math.cos(g), 0.0])  # radial, downrange, normal
    om = np.array([0.0, 0.0, wgs.omega_rad_s])
    v0 = launch.axes @ v_launch + np.cross(om, r0)
    kp = wgs.kernel_params()

    def f(t, y):
        return np.concatenate([y[3:], gravitation(kp, *y[:3])])

    sol = solve_ivp(f, (0.0, n * dt), np.concatenate([r0, v0]), method="DOP853", rtol=1e-12, atol=1e-9)
    th = wgs.omega_rad_s * n * dt
    rot = np.array([[math.cos(th), math.sin(th), 0.0], [-math.sin(th), math.cos(th), 0.0], [0.0, 0.0, 1.0]])
    expected = rot @ sol.y[:3, -1]
    got = ecef(out[rb.I_H], out[rb.I_X], out[rb.I_Y])
    assert np.linalg.norm(got - expected) < 1e-3  # metres, after about 120 km
    assert np.linalg.norm(expected - r0) > 1e5
    # the inertial speed too
    vi = np.linalg.norm(sol.y[3:, -1])
    assert rb.inertial_speed(out, par) == pytest.approx(vi, rel=1e-9)


@pytest.mark.parametrize("lat", [0.0, 30.4, 60.0, 89.0])
@pytest.mark.parametrize("h", [0.0, 30000.0, 100000.0])
def test_air_altitude_is_the_geodetic_altitude(vehicle, lat, h):
    """The air data's altitude along the radial is within a metre of the geodetic altitude (the
    planet's own Bowring inversion), and a start's kernel position maps back to its latitude and altitude."""
    setup = prepare_sixdof(vehicle, turbulence="none", earth="wgs84", launch_latitude_deg=lat, azimuth_deg=0.0)
    wgs = get_planet("wgs84")
    site = LaunchSite.at(wgs, lat, 0.0, 0.0, h)
    par = setup.model.par.copy()
    par[rb.P_KX : rb.P_KX + 3] = site.earth_axis()
    x = np.zeros(rb.N_RIGID)
    x[rb.I_H] = site.h_state_m
    x[rb.I_Q0] = 1.0
    assert rb.air_altitude(x, par) == pytest.approx(h, abs=1.0)
    assert geodetic(wgs.kernel_params(), *wgs.position(lat * DEG, 0.0, h))[5] == pytest.approx(h, abs=1e-6)
    la, lo, hh = site.geodetic(x[rb.I_H], 0.0, 0.0)
    assert (
        la == pytest.approx(lat, abs=1e-9) and lo == pytest.approx(0.0, abs=1e-9) and hh == pytest.approx(h, abs=1e-6)
    )
    # 100 km downrange (north) and back: the latitude moves by about 0.9 deg
    la2 = site.geodetic(x[rb.I_H], 1.0e5, 0.0)[0]
    assert 0.85 < la2 - lat < 0.95


def test_launch_site_arguments(vehicle):
    with pytest.raises(SpaceplaneError, match="rotating Earth"):
        prepare_sixdof(vehicle, turbulence="none", earth="spherical", launch_latitude_deg=30.0)
    with pytest.raises(SpaceplaneError, match="outside"):
        prepare_sixdof(vehicle, turbulence="none", earth="wgs84", launch_latitude_deg=95.0)
    with pytest.raises(SpaceplaneError, match="outside"):
        prepare_sixdof(vehicle, turbulence="none", earth="wgs84", azimuth_deg=float("nan"))


def test_the_end_state_is_no_campaign_column():
    from spaceplane.simulation.campaign_batch import SIXDOF_COLUMNS

    assert not set(ck.END_STATE_NAMES) & set(SIXDOF_COLUMNS)
    assert LaunchSite is not None


def test_launch_site_comparison(vehicle, spherical):
    """The eastward start from the equator reaches the final Mach number sooner and some 465 m/s faster
    (inertially) than over the non-rotating Earth; from Tanegashima the Earth gives cos(30.4 deg) of that."""
    from spaceplane.simulation.launch_sites import compare_launch_sites

    rows = compare_launch_sites(vehicle, runs=2, turbulence="none", schedule=spherical.schedule)
    still, eq, tane = rows.values()
    assert all(r["completed"] == 2 for r in rows.values())
    assert eq["median_time_s"] < still["median_time_s"]
    assert 380.0 < eq["median_inertial_speed_mps"] - still["median_inertial_speed_mps"] < 520.0
    assert eq["median_inertial_speed_mps"] > tane["median_inertial_speed_mps"] > still["median_inertial_speed_mps"]
    assert math.isnan(still["median_latitude_deg"]) and abs(eq["median_latitude_deg"]) < 1e-6
    assert 29.0 < tane["median_latitude_deg"] < 30.4


def test_site_verdicts_decide_section_7_from_each_site_with_the_campaign_criteria(vehicle, spherical):
    """From the non-rotating Earth the site's answer is the campaign's own (same seeds, same criteria);
    every site flies its cases with the seeds and run count asked for."""
    from spaceplane.simulation.launch_sites import site_verdicts
    from spaceplane.simulation.yaw_axis import campaign_statistics, high_mach, yaw_verdict

    cases = (("step1", "severe"),)
    out = site_verdicts(
        vehicle,
        runs=3,
        seed=5,
        cases=cases,
        schedules={"step1": spherical.schedule},
        sites={"still": None, "equator": (0.0, 0.0, 90.0)},
    )
    setup = prepare_sixdof(vehicle, gains="step1", turbulence="dryden", severity="severe", schedule=spherical.schedule)
    stats = campaign_statistics({cases[0]: setup}, 3, 5)
    direct = yaw_verdict(stats, high_mach(stats))
    for key in ("sufficient", "reasons", "caveats", "rudder", "aileron", "p_lost", "mach_high"):
        assert out["still"][key] == direct[key], key
    assert [v["runs"] for v in out.values()] == [3, 3]
    assert out["equator"]["cases"] == [["step1", "severe"]]
    assert 0.0 <= out["equator"]["p_lost"] <= 1.0
    # the rotating Earth's flown Mach range is the same ascent's: the same high-Mach edge within 5 %
    assert out["equator"]["mach_high"] == pytest.approx(out["still"]["mach_high"], rel=0.05)


def test_fly_sites_reuses_runs_already_flown_only_with_the_same_setup(vehicle, spherical):
    """A site's flights given by the caller (the report's campaign over the non-rotating Earth) are
    reduced, not flown again, when their set-up is the site's own; any other set-up is flown again,
    and the first k runs of a campaign are the campaign of k runs."""
    from spaceplane.simulation.launch_sites import fly_sites
    from spaceplane.simulation.yaw_axis import fly_cases

    case = ("step1", "light")
    setup = prepare_sixdof(vehicle, gains="step1", turbulence="dryden", severity="light", schedule=spherical.schedule)
    summary, demand = fly_cases({case: setup}, 3, 2)[case]
    marked = np.full_like(summary, 7.0)  # not a flight: shows whether it was used
    kw = {"runs": 2, "seed": 2, "cases": (case,), "schedules": {"step1": spherical.schedule}, "sites": {"still": None}}
    used = fly_sites(vehicle, **kw, flown={"still": {case: (setup, marked, demand)}})["still"]["flown"][case][0]
    assert used.shape[0] == 2 and np.all(used == 7.0)
    other = dataclasses.replace(setup, K=setup.K * 1.1)
    again = fly_sites(vehicle, **kw, flown={"still": {case: (other, marked, demand)}})["still"]["flown"][case][0]
    assert np.array_equal(again, summary[:2])


def test_campaign_file_launch_site(tmp_path):
    from spaceplane.simulation.campaign import load_campaign

    text = '[simulation]\ndof = 6\nearth = "wgs84"\nlaunch_latitude_deg = 30.4\nazimuth_deg = 45.0\n'
    (tmp_path / "c.toml").write_text(text)
    c = load_campaign(tmp_path / "c.toml")
    assert (c.launch_latitude_deg, c.launch_longitude_deg, c.azimuth_deg) == (30.4, None, 45.0)
    assert c.spec()["launch_latitude_deg"] == 30.4
    (tmp_path / "d.toml").write_text(text.replace('"wgs84"', '"spherical"'))
    with pytest.raises(SpaceplaneError, match="launch_latitude_deg"):
        load_campaign(tmp_path / "d.toml")
    (tmp_path / "e.toml").write_text(text.replace("30.4", "95.0"))
    with pytest.raises(SpaceplaneError, match="launch_latitude_deg"):
        load_campaign(tmp_path / "e.toml")
