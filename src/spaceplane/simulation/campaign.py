"""Monte Carlo campaign files: what to fly, and the named dispersions to sample (TOML).

A campaign file, every key optional (the defaults are shown)::

    schema_version = 1

    [campaign]
    name = "light turbulence"        # free text, for the report and provenance
    description = ""
    vehicle = "nal-spaceplane"       # embedded name, or a path relative to this file
    runs = 100                       # --runs overrides
    seed = 0                         # --seed overrides; a non-negative integer

    [simulation]
    turbulence = "paper"             # paper | dryden | von-karman | none
    severity = "light"               # light | moderate | severe | a probability of exceedance
    feedforward = "reference"        # reference | initial (see simulate_ascent)
    dt_s = 0.04
    record_dt_s = 0.1

    [dispersions.mass]               # one table per dispersed quantity (see TARGETS)
    distribution = "normal"          # normal | uniform | lognormal | triangular | constant
    mean = 1.0
    std = 0.01
    min = 0.95                       # optional clip of the sampled factor
    max = 1.05

Every dispersion is a multiplicative factor on a nominal quantity (nominal 1). The distributions
and their parameters (in factor units):

========== =========================== ===================================================
normal     ``mean`` (1), ``std``       Gaussian
uniform    ``low``, ``high``           uniform on [low, high)
lognormal  ``median`` (1), ``sigma``   exp(N(log median, sigma^2)); always positive
triangular ``low``, ``mode``, ``high`` triangular
constant   ``value``                   a fixed change, no randomness
========== =========================== ===================================================

The file is read with the strict TOML reader of the vehicle files: a bad file fails with one line
``FILE: key.path: problem`` (:class:`~spaceplane.errors.CampaignFileError`), unknown keys are
rejected with a did-you-mean hint. Nothing in the file is executed.

Sampling is reproducible and independent of batching: run ``i`` of a campaign with seed ``S`` has
the seed ``run_seed(S, i)``; its gusts come from ``numpy.random.default_rng(run_seed)`` (exactly as
``spaceplane simulate --seed run_seed``), and each dispersion ``name`` from its own stream
``default_rng(SeedSequence(run_seed, spawn_key=(crc32(name),)))``, so adding a dispersion changes
neither the gusts nor the other dispersions of a run (common random numbers).
"""

from __future__ import annotations

import hashlib
import math
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from spaceplane.errors import CampaignFileError, InputFileError
from spaceplane.simulation.ascent import DEFAULT_DT_S
from spaceplane.simulation.seeds import run_seed  # noqa: F401  (part of this module's API)
from spaceplane.io.toml import Table, parse_toml, read_utf8

SCHEMA_VERSION = 1
STATES = ("alpha", "q", "u", "theta")

#: Dispersion targets -> what the factor multiplies.
TARGETS = {
    "derivatives": "the whole linear plant: A, the elevator column b and the turbulence column c of eq (35)",
    **{f"A_{r}_{c}": f"the entry d({r})/d({c}) of A in eq (35)" for r in STATES for c in STATES},
    **{f"b_{r}": f"the {r} entry of the elevator column b of eq (35)" for r in STATES},
    "mass": "the initial mass (and the initial thrust, which holds the initial condition)",
    "thrust": "the maximum thrust T(h, M)",
    "drag": "the drag coefficient C_D of the polar",
    "gains": "both step-1 feedback gains K1, K2 of eq (22)",
    "q_gains": "the dynamic-pressure controller gains K(M) of eq (33)",
}

#: distribution -> (required parameters, optional parameters with defaults)
DISTRIBUTIONS = {
    "normal": (("std",), {"mean": 1.0}),
    "uniform": (("low", "high"), {}),
    "lognormal": (("sigma",), {"median": 1.0}),
    "triangular": (("low", "mode", "high"), {}),
    "constant": (("value",), {}),
}
TURBULENCE_MODELS = ("paper", "dryden", "von-karman", "none")
SEVERITIES = ("light", "moderate", "severe")
FEEDFORWARDS = ("reference", "initial")


@dataclass(frozen=True)
class Dispersion:
    """One named dispersion: a distribution of a multiplicative factor.

    Attributes
    ----------
    name : str
        The target (a key of :data:`TARGETS`).
    distribution : str
        A key of :data:`DISTRIBUTIONS`.
    params : tuple of (str, float)
        The distribution's parameters.
    clip : tuple (float or None, float or None)
        Optional bounds of the sampled factor.
    """

    name: str
    distribution: str
    params: tuple
    clip: tuple = (None, None)

    def sample(self, rng: np.random.Generator) -> float:
        """One factor drawn from ``rng`` (one draw for every distribution but ``constant``).

        Parameters
        ----------
        rng : numpy.random.Generator
            The dispersion's own stream of the run.
        """
        p = dict(self.params)
        d = self.distribution
        if d == "normal":
            x = rng.normal(p["mean"], p["std"])
        elif d == "uniform":
            x = rng.uniform(p["low"], p["high"])
        elif d == "lognormal":
            x = p["median"] * math.exp(p["sigma"] * rng.standard_normal())
        elif d == "triangular":
            x = rng.triangular(p["low"], p["mode"], p["high"]) if p["high"] > p["low"] else p["mode"]
        else:
            x = p["value"]
        lo, hi = self.clip
        if lo is not None:
            x = max(x, lo)
        if hi is not None:
            x = min(x, hi)
        return float(x)

    def to_dict(self) -> dict:
        out = {"distribution": self.distribution, **dict(self.params)}
        if self.clip[0] is not None:
            out["min"] = self.clip[0]
        if self.clip[1] is not None:
            out["max"] = self.clip[1]
        return out


@dataclass(frozen=True)
class Campaign:
    """What a Monte Carlo campaign flies (see the module docstring for the file format).

    Attributes
    ----------
    name, description : str
    vehicle : str
        Embedded vehicle name or a path (resolved against the campaign file's folder).
    runs : int
    seed : int
    turbulence : str
    severity : str or float
    feedforward : str
    dt_s, record_dt_s : float
    dispersions : tuple of Dispersion
        In the canonical order of :data:`TARGETS`.
    text : str
        The campaign file's content ('' for a campaign built in code).
    file : str
        The file's path, or '' .
    """

    name: str = "default"
    description: str = ""
    vehicle: str = "nal-spaceplane"
    runs: int = 100
    seed: int = 0
    turbulence: str = "paper"
    severity: object = "light"
    feedforward: str = "reference"
    dt_s: float = DEFAULT_DT_S
    record_dt_s: float = 0.1
    dispersions: tuple = ()
    text: str = ""
    file: str = ""

    @property
    def sha256(self) -> str:
        """SHA-256 of the campaign file's content (of the canonical spec for a campaign built in code)."""
        import json

        data = self.text if self.text else json.dumps(self.spec(), sort_keys=True)
        return hashlib.sha256(data.encode("utf-8")).hexdigest()

    def spec(self) -> dict:
        """The campaign's effective content as plain data (provenance, resume check)."""
        return {"name": self.name, "vehicle": self.vehicle, "turbulence": self.turbulence,
                "severity": self.severity, "feedforward": self.feedforward, "dt_s": self.dt_s,
                "record_dt_s": self.record_dt_s,
                "dispersions": {d.name: d.to_dict() for d in self.dispersions}}

    def sample(self, seeds) -> dict[str, np.ndarray]:
        """Dispersion factors for the runs of the given run seeds: name -> (R,) array.

        Parameters
        ----------
        seeds : sequence of int
            Run seeds (one per run).
        """
        out = {}
        for d in self.dispersions:
            key = zlib.crc32(d.name.encode("ascii"))
            out[d.name] = np.array([d.sample(np.random.default_rng(np.random.SeedSequence(int(s), spawn_key=(key,))))
                                    for s in seeds], dtype=float)
        return out


#: campaigns shipped with the package: name -> file in ``spaceplane/data``
EMBEDDED = {"dispersed": "campaign_dispersed.toml"}


def load_campaign(path) -> Campaign:
    """Read and validate a campaign TOML file, or an embedded campaign by name (:data:`EMBEDDED`).

    Parameters
    ----------
    path : path or str
        The file, or an embedded campaign's name.

    Raises
    ------
    CampaignFileError
        One line ``FILE: key.path: problem``.
    """
    if str(path) in EMBEDDED:
        from importlib import resources

        path = Path(str(resources.files("spaceplane.data").joinpath(EMBEDDED[str(path)])))
    path = Path(path)
    text = read_utf8(path, CampaignFileError)
    return campaign_from_text(text, file=str(path), base=path.parent)


def campaign_from_text(text: str, *, file: str = "<campaign>", base=None) -> Campaign:
    """Validate a campaign file's text (see :func:`load_campaign`).

    Parameters
    ----------
    text : str
        TOML.
    file : str
        File name for the error messages and the provenance.
    base : path, optional
        Folder against which a relative vehicle path is resolved.
    """
    name = Path(file).name if file else "<campaign>"
    data = parse_toml(text, name, CampaignFileError)
    try:
        return _parse(data, name, text, file, base)
    except InputFileError as exc:  # the strict reader's one-line errors, as campaign-file errors
        raise CampaignFileError(str(exc)) from None


def _parse(data, name, text, file, base) -> Campaign:
    root = Table(data, name)
    version = root.integer("schema_version", SCHEMA_VERSION)
    if version != SCHEMA_VERSION:
        raise root.error("schema_version", f"unsupported version {version}; this program reads {SCHEMA_VERSION}")
    kw = {}
    c = root.table("campaign", optional=True)
    if c is not None:
        kw["name"] = c.string("name", "default")
        kw["description"] = c.string("description", "")
        vehicle = c.string("vehicle", "nal-spaceplane")
        from spaceplane.vehicles.loader import EMBEDDED

        if vehicle not in EMBEDDED and base is not None and not Path(vehicle).is_absolute():
            vehicle = str((Path(base) / vehicle).resolve())
        kw["vehicle"] = vehicle
        runs = c.integer("runs", 100, maximum=10**12)
        if runs < 1:
            raise c.error("runs", f"must be at least 1, got {runs}")
        kw["runs"] = runs
        seed = c.integer("seed", 0)
        if seed < 0:
            raise c.error("seed", f"must not be negative, got {seed}")
        kw["seed"] = seed
        c.finish()
    s = root.table("simulation", optional=True)
    if s is not None:
        kw["turbulence"] = s.string("turbulence", "paper", choices=TURBULENCE_MODELS)
        if s.has("severity") and not isinstance(s._data["severity"], str):
            from spaceplane.environment.turbulence import load_turbulence_table

            probs = load_turbulence_table().probability
            kw["severity"] = s.number("severity", minimum=float(np.min(probs)), maximum=float(np.max(probs)))
        else:
            kw["severity"] = s.string("severity", "light", choices=SEVERITIES)
        kw["feedforward"] = s.string("feedforward", "reference", choices=FEEDFORWARDS)
        # 1 ms at least: a campaign of 1e-9 s steps would run for hours (the CLI's --dt bound)
        kw["dt_s"] = s.number("dt_s", DEFAULT_DT_S, positive=True, minimum=1e-3, maximum=1.0)
        kw["record_dt_s"] = s.number("record_dt_s", 0.1, positive=True)
        s.finish()
    d = root.table("dispersions", optional=True)
    found = {}
    if d is not None:
        for target in d._data:
            if target not in TARGETS:
                from spaceplane.io.toml import _did_you_mean

                raise d.error(target, f"unknown dispersion target{_did_you_mean(target, list(TARGETS))}; "
                                      "see spaceplane.simulation.campaign.TARGETS")
            found[target] = _dispersion(d.table(target), target)
        d.finish()
    kw["dispersions"] = tuple(found[t] for t in TARGETS if t in found)
    root.finish()
    return Campaign(text=text, file=str(file), **kw)


def _dispersion(t: Table, target: str) -> Dispersion:
    dist = t.string("distribution", choices=tuple(DISTRIBUTIONS))
    required, optional = DISTRIBUTIONS[dist]
    params = {k: t.number(k) for k in required}
    params.update({k: t.number(k, v) for k, v in optional.items()})
    lo = t.number("min", None)
    hi = t.number("max", None)
    if dist == "normal" and params["std"] < 0:
        raise t.error("std", f"must not be negative, got {params['std']:g}")
    if dist == "lognormal":
        if params["sigma"] < 0:
            raise t.error("sigma", f"must not be negative, got {params['sigma']:g}")
        if params["median"] <= 0:
            raise t.error("median", f"must be positive, got {params['median']:g}")
    if dist == "uniform" and not params["low"] < params["high"]:
        raise t.error("high", f"must be greater than low ({params['low']:g}), got {params['high']:g}")
    if dist == "triangular" and not params["low"] <= params["mode"] <= params["high"]:
        raise t.error("mode", "must lie between low and high")
    if lo is not None and hi is not None and not lo <= hi:
        raise t.error("max", f"must not be less than min ({lo:g}), got {hi:g}")
    t.finish()
    return Dispersion(name=target, distribution=dist, params=tuple(params.items()), clip=(lo, hi))
