"""The paper's §7 question, asked of the 6-DOF ascent: is the yaw-axis control
sufficient at high Mach numbers with the stated actuator limits?

:func:`fly_cases` flies a Monte Carlo of each prepared case (gains x turbulence severity) with the
closed-loop kernel; :func:`campaign_statistics` reduces it to saturation and loss fractions, where (Mach) and why
(which threshold, :func:`loss_statistics`) runs are lost, and demand envelopes in Mach;
:func:`yaw_verdict` answers from those numbers alone, for any vehicle. The report renders them.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from spaceplane.kernels.closedloop import LOST_CAUSES, SUM_NAMES
from spaceplane.simulation.seeds import run_seed
from spaceplane.simulation.sixdof_ascent import run_batch_sixdof

__all__ = [
    "HIGH_MACH_FRACTION",
    "SURFACES",
    "CAUSE_LABELS",
    "loss_statistics",
    "fly_cases",
    "campaign_statistics",
    "high_mach",
    "yaw_verdict",
]

#: "High Mach numbers" of §7: the upper half of the vehicle's flown Mach range (the NAL Spaceplane,
#: 1.33 to 12: Mach 6.7 on, where its dutch roll and spiral are unstable, §4.2).
HIGH_MACH_FRACTION = 0.5
SURFACES = ("elevator", "aileron", "rudder")
#: How the report and the verdict name each cause of :data:`~spaceplane.kernels.closedloop.LOST_CAUSES`.
CAUSE_LABELS = {
    "alpha": "|α − α_c|",
    "q": "|q|",
    "beta": "|β|",
    "phi": "|Φ|",
    "altitude": "the altitude",
    "non-finite": "a non-finite state",
    "time": "the time limit",
}


def loss_statistics(final_mach, lost_cause) -> dict:
    """Where and why the runs of a campaign are lost.

    Parameters
    ----------
    final_mach : array (R,)
        The runs' final Mach number: where a lost run was lost (the kernel's summary).
    lost_cause : array of int (R,)
        Index into :data:`~spaceplane.kernels.closedloop.LOST_CAUSES` (0: not lost).

    Returns
    -------
    dict
        ``runs`` lost ``of`` the campaign's and their ``fraction``; ``by``: the count of each cause (every cause of
        ``LOST_CAUSES``, zeros included); ``mach``: ``min``, ``p5``, ``median``, ``p95`` of the
        Mach numbers where they were lost (None when no run is lost).

    Examples
    --------
    >>> import numpy as np
    >>> s = loss_statistics(np.array([12.0, 7.0, 12.0, 9.0]), np.array([0, 1, 0, 1]))   # two runs lost on alpha
    >>> s["runs"], s["of"], s["fraction"], s["by"]["alpha"], s["mach"]["median"]
    (2, 4, 0.5, 2, 8.0)
    """
    cause = np.asarray(lost_cause).astype(np.int64)
    mach = np.asarray(final_mach, dtype=float)
    if cause.shape != mach.shape or np.any((cause < 0) | (cause >= len(LOST_CAUSES))):
        raise ValueError("lost_cause: one index of LOST_CAUSES per run expected")
    lost = cause > 0
    where = mach[lost]
    stats: dict[str, float | None] = {"min": None, "p5": None, "median": None, "p95": None}
    if where.size:
        p5, med, p95 = np.percentile(where, [5, 50, 95])
        stats = {"min": float(np.min(where)), "p5": float(p5), "median": float(med), "p95": float(p95)}
    return {
        "runs": int(np.sum(lost)),
        "of": int(cause.size),
        "fraction": float(np.mean(lost)) if cause.size else 0.0,
        "by": {name: int(np.sum(cause == k)) for k, name in enumerate(LOST_CAUSES) if k > 0},
        "mach": stats,
    }


def fly_cases(setups, runs: int, seed: int) -> dict:
    """Fly ``runs`` seeded ascents of each prepared case, without recording histories.

    Run ``i`` of every case draws its gusts from
    ``numpy.random.default_rng(run_seed(seed, i))`` (:func:`spaceplane.simulation.seeds.run_seed`),
    as ``spaceplane simulate --dof 6 --seed SEED --run i`` does: the cases fly the same draws, and
    any run can be flown again alone. The first ``k`` rows of a case are the campaign of ``k`` runs.

    Parameters
    ----------
    setups : Mapping[tuple, SixDofSetup]
        (gains, severity) -> setup.
    runs : int
        Runs per case.
    seed : int
        The campaign seed (non-negative).

    Returns
    -------
    dict
        (gains, severity) -> ``(summary, demand)`` of
        :func:`~spaceplane.simulation.sixdof_ascent.run_batch_sixdof`, one row per run.

    Examples
    --------
    >>> import numpy as np
    >>> from spaceplane.simulation.seeds import run_seed
    >>> from spaceplane.simulation.sixdof_ascent import prepare_sixdof, simulate_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> setup = prepare_sixdof(v, turbulence="dryden", severity="light")
    >>> summary, demand = fly_cases({("step1", "light"): setup}, 2, 3)[("step1", "light")]
    >>> alone = simulate_sixdof(v, seed=int(run_seed(3, 1)[0]), setup=setup).summary()   # run 1, flown alone
    >>> bool(summary[1, SUM_NAMES.index("max_abs_rudder_deg")] == alone["max_abs_rudder_deg"])
    True
    """
    seeds = run_seed(seed, np.arange(runs))
    out = {}
    for key, setup in setups.items():
        summ, _, _, demand = run_batch_sixdof(setup, [np.random.default_rng(int(s)) for s in seeds], record=False)
        out[key] = (summ, demand)
    return out


def campaign_statistics(setups, runs: int, seed: int, flown=None) -> dict:
    """Monte Carlo of each prepared case: saturation, stability and loss fractions, where and why runs
    are lost (``lost``: :func:`loss_statistics`; ``lost_mach``: the lost runs' final Mach numbers)
    and demand envelopes.

    Parameters
    ----------
    setups : Mapping[tuple, SixDofSetup]
        (gains, severity) -> setup.
    runs : int
        Runs per case (runs ``0 .. runs - 1`` of :func:`fly_cases`).
    seed : int
        The campaign seed.
    flown : Mapping[tuple, tuple], optional
        Cases already flown by :func:`fly_cases` with this seed and at least ``runs`` runs (their
        first ``runs`` rows are used); the other cases are flown here.

    Examples
    --------
    >>> from spaceplane.simulation.seeds import run_seed
    >>> from spaceplane.simulation.sixdof_ascent import prepare_sixdof, simulate_sixdof
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle()
    >>> setup = prepare_sixdof(v, turbulence="dryden", severity="light")
    >>> case = campaign_statistics({("step1", "light"): setup}, 2, 3)["cases"][("step1", "light")]   # runs 0 and 1
    >>> case["lost"]["of"], case["p_unstable"] == case["lost"]["fraction"], case["mach_range"]
    (2, True, (1.33, 12.0))
    >>> runs = [simulate_sixdof(v, seed=int(s), setup=setup).summary() for s in run_seed(3, [0, 1])]   # one by one
    >>> case["max_rudder_deg"] == max(r["max_abs_rudder_deg"] for r in runs)
    True
    """
    # one vehicle, one flown Mach range: every case has the same bins
    out = {"mach": next(iter(setups.values())).demand_mach, "cases": {}}
    col = {k: SUM_NAMES.index(k) for k in SUM_NAMES}
    results = dict(flown or {})
    results.update(fly_cases({key: setup for key, setup in setups.items() if key not in results}, runs, seed))
    for key, setup in setups.items():
        summ, demand = results[key]
        if summ.shape[0] < runs:
            raise ValueError(f"flown[{key!r}]: {summ.shape[0]} runs, {runs} asked for")
        summ, demand = summ[:runs], demand[:runs]
        saturated_bins = demand[:, :, 3:6] > 0.5  # (runs, bins, surface): at a limit in that bin
        # a bin a run flew through (its Mach from the start to where it stopped) holds its largest
        # command, zero included; the bins beyond are NaN (not a command of zero)
        lo, width, n_bins = setup.demand_bins
        edges = lo + width * np.arange(n_bins)
        start, stop = float(setup.base.initial.mach), summ[:, col["final_mach"]]
        flown = (edges[None, :] <= stop[:, None]) & (edges[None, :] + width > start)
        demand = np.where(flown[:, :, None], demand[:, :, :3], np.nan)
        sat = {s: summ[:, col[f"saturated_{s}"]] for s in SURFACES}
        completed = summ[:, col["completed"]] > 0.5
        lost = loss_statistics(summ[:, col["final_mach"]], summ[:, col["lost_cause"]])
        with warnings.catch_warnings():  # bins no run reached are NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            env = {
                s: (
                    np.nanmedian(demand[:, :, j], 0),
                    np.nanpercentile(demand[:, :, j], 95, 0),
                    np.nanmax(demand[:, :, j], 0),
                )
                for j, s in enumerate(("elevator", "aileron", "rudder"))
            }
        out["cases"][key] = {
            "p_saturated": {s: float(np.mean(f > 0)) for s, f in sat.items()},
            "mean_time_saturated": {s: float(np.mean(f)) for s, f in sat.items()},
            "p_unstable": float(np.mean(~completed)),
            "lost": lost,
            "lost_mach": summ[~completed, col["final_mach"]],
            "lost_cause": summ[~completed, col["lost_cause"]].astype(np.int64),
            "max_rudder_deg": float(np.max(summ[:, col["max_abs_rudder_deg"]])),
            "max_aileron_deg": float(np.max(summ[:, col["max_abs_aileron_deg"]])),
            "max_beta_deg": float(np.max(summ[:, col["max_abs_beta_deg"]])),
            "max_phi_deg": float(np.max(summ[:, col["max_abs_phi_deg"]])),
            "envelope": env,
            "saturated_bins": saturated_bins,
            "limits_deg": setup.limits_deg,
            "mach_range": (float(setup.base.initial.mach), float(setup.base.mach_final)),
        }
    return out


def high_mach(stats) -> float:
    """Lower edge of the "high Mach numbers" of §7 for the campaign's vehicle.

    Parameters
    ----------
    stats : dict
        From :func:`campaign_statistics`.

    Examples
    --------
    >>> stats = {"cases": {("step1", "light"): {"mach_range": (1.33, 12.0)}}}
    >>> high_mach(stats) == 1.33 + HIGH_MACH_FRACTION * (12.0 - 1.33)   # the upper part of the flown range
    True
    """
    lo = min(c["mach_range"][0] for c in stats["cases"].values())
    hi = max(c["mach_range"][1] for c in stats["cases"].values())
    return lo + HIGH_MACH_FRACTION * (hi - lo)


def _loss_reason(key, lost_mach, lost_cause, of) -> str:
    """'x % of the runs of the g/s case are lost (y % on ..., ...), from Mach ... (median, 5th to 95th)'."""
    lost = loss_statistics(lost_mach, lost_cause)
    m = lost["mach"]
    return (
        f"{100 * lost['runs'] / of:.1f} % of the runs of the {key[0]}/{key[1]} case are lost ("
        + ", ".join(f"{100 * c / of:.1f} % on {CAUSE_LABELS[name]}" for name, c in lost["by"].items() if c)
        + f"), from Mach {m['min']:.3g} (median {m['median']:.3g}, 5th to 95th percentile {m['p5']:.3g} to "
        f"{m['p95']:.3g})"
    )


def yaw_verdict(stats, mach_high: float) -> dict:
    """The plain answer to §7 from the campaign numbers: is the yaw-axis control sufficient at high Mach?

    Sufficient only if, in every case (gains x severity): some run reaches ``mach_high``; no run is
    lost at Mach >= ``mach_high``; and there no run's rudder command reaches the rudder's position
    limit and no run has the rudder at a position or rate limit. Runs lost before ``mach_high`` do not
    decide the high-Mach answer but qualify it (``caveats``): the high-Mach figures are those of the
    runs that get there. Nothing here depends on the vehicle beyond the numbers.

    Parameters
    ----------
    stats : dict
        From :func:`campaign_statistics` (or the same keys: ``mach`` bin centres; per case
        ``envelope[surface]`` = (median, p95, max) per bin, ``saturated_bins`` (runs, bins, 3),
        ``limits_deg``, ``p_unstable``, ``lost`` as :func:`loss_statistics`, ``lost_mach`` and
        ``lost_cause``: each lost run's Mach number and cause index).
    mach_high : float
        Lower edge of "high Mach numbers".

    Returns
    -------
    dict
        ``sufficient``; ``reasons`` (why not, one string each); ``caveats`` (runs lost before high
        Mach); per surface (aileron, rudder) at high
        Mach the largest command as a fraction of its position limit (``peak_ratio``) with its case
        (``peak_case``) and the largest fraction of runs of a case at a limit (``p_saturated``);
        ``p_lost`` (largest over the cases, anywhere), ``p_lost_high`` (lost at high Mach) and
        ``unreached`` (cases with no run at high Mach).

    Examples
    --------
    >>> import numpy as np
    >>> bins = np.array([2.0, 8.0])                             # Mach bins; high Mach from 6.7
    >>> def case(rudder_peak_deg):
    ...     peak = np.array([1.0, rudder_peak_deg])
    ...     return {"envelope": {"aileron": (peak, peak, 0.2 * peak), "rudder": (peak, peak, peak)},
    ...             "saturated_bins": np.zeros((5, 2, 3), bool), "limits_deg": {"aileron": (20.0,), "rudder": (27.0,)},
    ...             "p_unstable": 0.0, "lost": loss_statistics(np.full(5, 12.0), np.zeros(5, int)),
    ...             "lost_mach": [], "lost_cause": []}
    >>> vd = yaw_verdict({"mach": bins, "cases": {("step1", "light"): case(13.5)}}, 6.7)
    >>> vd["sufficient"], vd["rudder"]["peak_ratio"], vd["rudder"]["peak_case"]   # 13.5 of 27 deg
    (True, 0.5, ('step1', 'light'))
    >>> vd = yaw_verdict({"mach": bins, "cases": {("step1", "light"): case(27.0)}}, 6.7)
    >>> vd["sufficient"], vd["reasons"]                         # the command reaches the rudder's limit
    (False, ['the rudder command reaches 100 % of its position limit (step1/light)'])
    """
    hi = np.asarray(stats["mach"]) >= mach_high
    out: dict[str, Any] = {
        "sufficient": True,
        "reasons": [],
        "caveats": [],
        "mach_high": float(mach_high),
        "unreached": [],
        "p_lost": 0.0,
        "p_lost_high": 0.0,
    }
    for surface in ("aileron", "rudder"):
        out[surface] = {"peak_ratio": 0.0, "peak_case": None, "p_saturated": 0.0, "p_saturated_case": None}
    for key, c in stats["cases"].items():
        peaks = np.asarray(c["envelope"]["rudder"][2])[hi]
        if not np.any(np.isfinite(peaks)):
            out["unreached"].append(key)
            continue
        for j, surface in ((1, "aileron"), (2, "rudder")):
            o = out[surface]
            m = np.asarray(c["envelope"][surface][2])[hi]
            ratio = float(np.nanmax(m)) / c["limits_deg"][surface][0] if np.any(np.isfinite(m)) else 0.0
            if o["peak_case"] is None or ratio > o["peak_ratio"]:
                o["peak_ratio"], o["peak_case"] = ratio, key
            bins = np.asarray(c["saturated_bins"])[:, hi, j]
            p = float(np.mean(np.any(bins, axis=1))) if bins.size else 0.0
            if o["p_saturated_case"] is None or p > o["p_saturated"]:
                o["p_saturated"], o["p_saturated_case"] = p, key
    cases = list(stats["cases"].values())
    worst = max(cases, key=lambda c: c["p_unstable"]) if cases else None
    out["p_lost"] = float(worst["p_unstable"]) if worst else 0.0
    r = out["rudder"]
    if not cases:
        out["reasons"].append("no case was flown")
    if out["unreached"]:
        out["reasons"].append(
            "no run of the "
            + ", ".join(f"{g}/{s}" for g, s in out["unreached"])
            + f" case(s) reaches Mach {mach_high:.3g}"
        )
    for high, into in ((True, out["reasons"]), (False, out["caveats"])):
        worst_part = None  # (fraction of the case's runs, key, Mach numbers, causes) lost at / before high Mach
        for key, c in stats["cases"].items():
            lm, lc = np.asarray(c["lost_mach"], float), np.asarray(c["lost_cause"], np.int64)
            part = (lm >= mach_high) == high
            frac = float(np.sum(part)) / max(c["lost"]["of"], 1)
            if frac > 0.0 and (worst_part is None or frac > worst_part[0]):
                worst_part = (frac, key, lm[part], lc[part], c["lost"]["of"])
        if worst_part is not None:
            frac, key, lm, lc, of = worst_part
            if high:
                out["p_lost_high"] = frac
            into.append(
                _loss_reason(key, lm, lc, of)
                + (
                    ""
                    if high
                    else f", before Mach {mach_high:.3g}: the high-Mach figures are those of the runs that get there"
                )
            )
    if r["peak_ratio"] >= 1.0:
        out["reasons"].append(
            f"the rudder command reaches {100 * r['peak_ratio']:.0f} % of its position limit "
            f"({r['peak_case'][0]}/{r['peak_case'][1]})"
        )
    if r["p_saturated"] > 0.0:
        out["reasons"].append(
            f"{100 * r['p_saturated']:.1f} % of the runs of the {r['p_saturated_case'][0]}/"
            f"{r['p_saturated_case'][1]} case have the rudder at a position or rate limit there"
        )
    out["sufficient"] = not out["reasons"]
    return out
