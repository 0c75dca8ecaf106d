"""The 6-DOF ascent flown from launch sites over the rotating WGS-84 Earth, beside the non-rotating Earth.

:func:`compare_launch_sites` flies the same seeds from each site of :data:`LAUNCH_SITES` (heading east)
and over the non-rotating spherical Earth, with one gain schedule, and gives per site the Mach-12
time, the inertial speed there and the largest surface demands.
"""

from __future__ import annotations

import numpy as np

from spaceplane.kernels import closedloop as ck
from spaceplane.simulation.seeds import run_seed
from spaceplane.simulation.sixdof_ascent import prepare_sixdof, run_batch_sixdof

__all__ = ["LAUNCH_SITES", "compare_launch_sites"]

#: name -> (geodetic latitude, longitude, azimuth) [deg]; None: the non-rotating spherical Earth.
LAUNCH_SITES = {
    "non-rotating Earth": None,
    "equator, heading east": (0.0, 0.0, 90.0),
    "Tanegashima (30.4° N, 131.0° E), heading east": (30.4, 131.0, 90.0),
}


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
    sites = LAUNCH_SITES if sites is None else sites
    seeds = run_seed(seed, np.arange(runs))
    out = {}
    for name, site in sites.items():
        kw = (
            {"earth": "spherical"}
            if site is None
            else {
                "earth": "wgs84",
                "launch_latitude_deg": site[0],
                "launch_longitude_deg": site[1],
                "azimuth_deg": site[2],
            }
        )
        setup = prepare_sixdof(
            vehicle, gains=gains, turbulence=turbulence, severity=severity, schedule=schedule, reference=reference, **kw
        )
        schedule = setup.schedule
        summary, _, _, _ = run_batch_sixdof(setup, [np.random.default_rng(int(s)) for s in seeds], record=False)
        col = {k: summary[:, i] for i, k in enumerate(ck.SUM_NAMES)}
        done = col["completed"] > 0.5
        row = {
            "runs": int(runs),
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
