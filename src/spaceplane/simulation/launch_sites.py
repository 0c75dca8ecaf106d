"""The 6-DOF ascent flown from launch sites over the rotating WGS-84 Earth, beside the non-rotating Earth.

:func:`fly_sites` flies the same seeds from each site of :data:`LAUNCH_SITES` (heading east)
and over the non-rotating spherical Earth, with one gain schedule; :func:`compare_launch_sites` gives
per site the Mach-12 time, the inertial speed there and the largest surface demands, and
:func:`site_verdicts` decides the paper's §7 question (is the yaw-axis control sufficient at high Mach?) from each site with the
criteria of :func:`spaceplane.simulation.yaw_axis.yaw_verdict`.
"""

from __future__ import annotations

import numpy as np

from spaceplane.kernels import closedloop as ck
from spaceplane.simulation.sixdof_ascent import prepare_sixdof
from spaceplane.simulation.yaw_axis import campaign_statistics, fly_cases, high_mach, yaw_verdict

__all__ = ["LAUNCH_SITES", "VERDICT_CASES", "fly_sites", "compare_launch_sites", "site_verdicts"]

#: name -> (geodetic latitude, longitude, azimuth) [deg]; None: the non-rotating spherical Earth.
LAUNCH_SITES = {
    "non-rotating Earth": None,
    "equator, heading east": (0.0, 0.0, 90.0),
    "Tanegashima (30.4° N, 131.0° E), heading east": (30.4, 131.0, 90.0),
}
#: The case that decides §7 from a launch site: severe turbulence, the one intensity of MIL-F-8785C
#: not zero at the high-Mach altitudes (light: zero above 13.7 km, moderate 19.8 km), with the step-2
#: gains, whose runs get there (with the step-1 gains about 85 % of the severe runs are lost in roll
#: near Mach 1.4, so a few dozen runs per site leave none at high Mach to decide on).
VERDICT_CASES = (("step2", "severe"),)


def _site_options(site) -> dict:
    """prepare_sixdof's planet options of a :data:`LAUNCH_SITES` entry."""
    if site is None:
        return {"earth": "spherical"}
    return {"earth": "wgs84", "launch_latitude_deg": site[0], "launch_longitude_deg": site[1], "azimuth_deg": site[2]}


def fly_sites(
    vehicle,
    *,
    runs: int = 20,
    seed: int = 0,
    cases=VERDICT_CASES,
    turbulence: str = "dryden",
    schedules=None,
    reference="auto",
    sites=None,
    flown=None,
) -> dict:
    """Fly the ``cases`` from each launch site with the same seeds: the flights that
    :func:`compare_launch_sites` and :func:`site_verdicts` reduce.

    Parameters
    ----------
    vehicle : Vehicle
    runs : int
        Runs per case and site: runs ``0 .. runs - 1`` of
        :func:`~spaceplane.simulation.yaw_axis.fly_cases` (the seeds of
        :func:`~spaceplane.simulation.seeds.run_seed`), the same gust draws at every site.
    seed : int
    cases : sequence of (str, str)
        (gains, severity) pairs.
    turbulence : str
        As :func:`~spaceplane.simulation.sixdof_ascent.prepare_sixdof`.
    schedules : dict, optional
        gains -> GainSchedule, reused instead of new designs (one per gains for every site).
    reference : FlightConditions or {"auto", "table", "trajectory"}
    sites : dict, optional
        Instead of :data:`LAUNCH_SITES`.
    flown : dict, optional
        site name -> {case: (setup, summary, demand)} already flown with these seeds and at least
        ``runs`` runs (a campaign over the non-rotating Earth, say): not flown again where ``setup``
        is the site's own (the same options, gains and closed-loop scalars), else flown here.

    Returns
    -------
    dict
        site name -> ``{"setups": {case: setup}, "flown": {case: (summary, demand)}}``, ``runs`` rows each.

    Examples
    --------
    >>> from spaceplane.simulation.sixdof_ascent import prepare_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> nal = load_vehicle()
    >>> schedule = prepare_sixdof(nal, gains="step1", turbulence="none").schedule
    >>> out = fly_sites(nal, runs=1, cases=(("step1", "light"),), turbulence="none",
    ...                 schedules={"step1": schedule}, sites={"equator": (0.0, 0.0, 90.0)})
    >>> summary, demand = out["equator"]["flown"][("step1", "light")]
    >>> summary.shape[0], bool(summary[0, ck.SUM_NAMES.index("completed")] == 1.0)
    (1, True)
    """
    sites = LAUNCH_SITES if sites is None else sites
    schedules = dict(schedules or {})
    flown = flown or {}
    out = {}
    for name, site in sites.items():
        setups = {}
        for gains, severity in cases:
            setups[(gains, severity)] = setup = prepare_sixdof(
                vehicle,
                gains=gains,
                turbulence=turbulence,
                severity=severity,
                schedule=schedules.get(gains),
                reference=reference,
                **_site_options(site),
            )
            schedules[gains] = setup.schedule
        done = {
            case: (summ[:runs], demand[:runs])
            for case, (given, summ, demand) in flown.get(name, {}).items()
            if case in setups and _same_flight(given, setups[case]) and summ.shape[0] >= runs
        }
        done.update(fly_cases({c: su for c, su in setups.items() if c not in done}, runs, seed))
        out[name] = {"setups": setups, "flown": done}
    return out


def _same_flight(a, b) -> bool:
    """Whether two 6-DOF set-ups fly the same runs from the same seeds."""
    return a.options == b.options and np.array_equal(a.K, b.K) and np.array_equal(a.cl, b.cl)


def compare_launch_sites(
    vehicle,
    *,
    runs: int = 20,
    seed: int = 0,
    gains: str = "step1",
    severity="light",
    turbulence: str = "dryden",
    schedule=None,
    reference="auto",
    sites=None,
    flights=None,
) -> dict:
    """Fly ``runs`` seeded ascents from each launch site and over the non-rotating Earth.

    Parameters
    ----------
    vehicle : Vehicle
    runs : int
        Runs per site; run ``i`` has the seed :func:`spaceplane.simulation.seeds.run_seed` ``(seed, i)`` at
        every site, so the sites fly the same gust draws.
    seed : int
    gains, severity, turbulence : str
        As :func:`spaceplane.simulation.sixdof_ascent.prepare_sixdof`.
    schedule : GainSchedule, optional
        Reused instead of a new design (one schedule for every site).
    reference : FlightConditions or {"auto", "table", "trajectory"}
    sites : dict, optional
        Instead of :data:`LAUNCH_SITES`.
    flights : dict, optional
        :func:`fly_sites`' result with the case ``(gains, severity)`` among its cases: reduced, not
        flown again (the other arguments but ``gains`` and ``severity`` are then not used).

    Returns
    -------
    dict
        name -> ``{"runs", "completed", "median_time_s", "median_inertial_speed_mps", "max_elevator_deg",
        "max_aileron_deg", "max_rudder_deg", "median_latitude_deg", "median_longitude_deg"}``, the time and
        speed over the completed runs (NaN if none), the demands over all runs; the last two NaN over the
        non-rotating Earth.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> sites = {"still": None, "east": (0.0, 0.0, 90.0), "west": (0.0, 0.0, 270.0)}   # from the equator
    >>> r = compare_launch_sites(load_vehicle(), runs=1, turbulence="none", sites=sites)
    >>> gain = (r["east"]["median_inertial_speed_mps"] - r["west"]["median_inertial_speed_mps"]) / 2
    >>> bool(abs(gain / (7.292115e-5 * 6378137.0) - 1) < 0.01)   # the Earth's rotation: omega R, 465 m/s, each way
    True
    >>> abs(r["east"]["median_latitude_deg"]) < 1e-9, r["still"]["median_latitude_deg"]   # no gusts: along the equator
    (True, nan)
    """
    case = (gains, severity)
    if flights is None:
        flights = fly_sites(
            vehicle,
            runs=runs,
            seed=seed,
            cases=(case,),
            turbulence=turbulence,
            schedules={gains: schedule} if schedule is not None else None,
            reference=reference,
            sites=sites,
        )
    out = {}
    for name, flight in flights.items():
        setup = flight["setups"][case]
        summary, _ = flight["flown"][case]
        col = {k: summary[:, i] for i, k in enumerate(ck.SUM_NAMES)}
        done = col["completed"] > 0.5
        row = {
            "runs": int(summary.shape[0]),
            "completed": int(done.sum()),
            "median_time_s": float(np.median(col["final_time_s"][done])) if done.any() else float("nan"),
            "median_inertial_speed_mps": float(np.median(col["final_inertial_speed_mps"][done]))
            if done.any()
            else float("nan"),
            **{f"max_{s}_deg": float(np.max(col[f"max_abs_{s}_deg"])) for s in ("elevator", "aileron", "rudder")},
        }
        lat = lon = float("nan")
        if setup.launch is not None and done.any():
            pts = [
                setup.launch.geodetic(
                    col["final_h_state_m"][i], col["final_downrange_m"][i], col["final_crossrange_m"][i]
                )
                for i in np.flatnonzero(done)
            ]
            lat, lon = float(np.median([p[0] for p in pts])), float(np.median([p[1] for p in pts]))
        row["median_latitude_deg"], row["median_longitude_deg"] = lat, lon
        out[name] = row
    return out


def site_verdicts(
    vehicle,
    *,
    runs: int = 20,
    seed: int = 0,
    cases=VERDICT_CASES,
    turbulence: str = "dryden",
    schedules=None,
    reference="auto",
    sites=None,
    flights=None,
) -> dict:
    """§7's answer from each launch site: :func:`~spaceplane.simulation.yaw_axis.yaw_verdict` of the
    ``cases`` flown there.

    Each site flies every case with runs ``0 .. runs - 1`` of
    :func:`~spaceplane.simulation.yaw_axis.fly_cases` (the same gust draws at every site);
    "high Mach" is the upper part of each site's own flown Mach range
    (:func:`~spaceplane.simulation.yaw_axis.high_mach`).

    Parameters
    ----------
    vehicle : Vehicle
    runs : int
        Runs per case and site.
    seed : int
        The campaign seed.
    cases : sequence of (str, str)
        (gains, severity) pairs; by default :data:`VERDICT_CASES`.
    turbulence : str
        As :func:`~spaceplane.simulation.sixdof_ascent.prepare_sixdof`.
    schedules : dict, optional
        gains -> GainSchedule, reused instead of new designs (one per gains for every site).
    reference : FlightConditions or {"auto", "table", "trajectory"}
    sites : dict, optional
        Instead of :data:`LAUNCH_SITES`.
    flights : dict, optional
        :func:`fly_sites`' result for these ``cases``: reduced, not flown again.

    Returns
    -------
    dict
        name -> the site's :func:`~spaceplane.simulation.yaw_axis.yaw_verdict` (``sufficient``,
        ``reasons``, ``caveats``, the high-Mach peaks per surface, ``p_lost``...), with ``runs`` and
        ``cases`` added.

    Examples
    --------
    Without gusts no run is lost and every run reaches high Mach, over either Earth:

    >>> from spaceplane.simulation.sixdof_ascent import prepare_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> nal = load_vehicle()
    >>> schedule = prepare_sixdof(nal, gains="step1", turbulence="none").schedule
    >>> out = site_verdicts(nal, runs=1, cases=(("step1", "light"),), turbulence="none",
    ...                     schedules={"step1": schedule}, sites={"still": None, "equator": (0.0, 0.0, 90.0)})
    >>> [(name, v["sufficient"], v["p_lost"]) for name, v in out.items()]
    [('still', True, 0.0), ('equator', True, 0.0)]
    """
    if flights is None:
        flights = fly_sites(
            vehicle,
            runs=runs,
            seed=seed,
            cases=cases,
            turbulence=turbulence,
            schedules=schedules,
            reference=reference,
            sites=sites,
        )
    out = {}
    for name, flight in flights.items():
        n = min(summ.shape[0] for summ, _ in flight["flown"].values())
        stats = campaign_statistics(flight["setups"], n, seed, flown=flight["flown"])
        out[name] = {**yaw_verdict(stats, high_mach(stats)), "runs": int(n), "cases": [list(c) for c in cases]}
    return out
