"""Load and validate vehicle files (TOML, schema version 1) with the checks the vehicle schema states for each key."""

from __future__ import annotations

import difflib
import hashlib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from spaceplane.aerodynamics.polar import Polar
from spaceplane.errors import VehicleFileError
from spaceplane.io.toml import Table, _did_you_mean, decode_utf8, parse_toml, read_bytes_limited
from spaceplane.mach_table import MachTable
from spaceplane.propulsion import RationalFactor, SeparableRationalEngine
from spaceplane.vehicles.model import (
    DEFAULT_ACTUATORS,
    Actuator,
    AscentSpec,
    DesignSpec,
    Environment,
    Geometry,
    MassProperties,
    Vehicle,
    inertia_tensor,
)
from spaceplane.vehicles.schema import (
    AXES,
    DERIVATIVE_LIMIT,
    DESIGN_REGIONS,
    MAX_LENGTH_M,
    MAX_MASS_KG,
    MIN_ASCENT_Q_PA,
    RANGES,
    SCHEMA_VERSION,
    USUAL,
    Key,
    TableSpec,
    table_spec,
)

_SCHEMA_DEFAULT = object()

__all__ = [
    "SCHEMA_VERSION",
    "EMBEDDED",
    "RANGES",
    "USUAL",
    "REFERENCE_COLUMNS",
    "DERIVATIVE_CHECKS",
    "MAX_LENGTH_M",
    "MAX_MASS_KG",
    "REFERENCE_REQUIRED",
    "AXES",
    "list_vehicles",
    "resolve_vehicle_path",
    "load_vehicle",
    "vehicle_from_dict",
    "DESIGN_REGIONS",
    "read_design",
    "MIN_ASCENT_Q_PA",
]

EMBEDDED = {
    "nal-spaceplane": "nal_spaceplane.toml",
    # Textbook aircraft for the general rigid-vehicle equations, every number sourced.
    "boeing-747-cruise": "boeing_747_cruise.toml",
    "navion": "navion.toml",
    # A hypersonic cruiser's published longitudinal model: one axis only.
    "winged-cone": "winged_cone.toml",
}

#: Columns of ``[reference_conditions]`` (Table A.1 and the conditions of other vehicles), with
#: their checks (from the schema).
REFERENCE_COLUMNS = {k.name: k.checks() for k in table_spec("reference_conditions").columns}
#: Checks of every stability derivative (from the schema).
DERIVATIVE_CHECKS = {"minimum": -DERIVATIVE_LIMIT, "maximum": DERIVATIVE_LIMIT}
#: Columns a ``[reference_conditions]`` table must have (``CL`` and ``thrust_N`` unless ``trim = true``).
REFERENCE_REQUIRED = tuple(k.name for k in table_spec("reference_conditions").columns if k.required)


def _get(t: Table, key: Key, n: int | None = None, *, name: str | None = None, default: Any = _SCHEMA_DEFAULT):
    """The value of ``key`` in ``t``, read with the schema's type, presence, default and checks.

    ``n`` is the number of Mach numbers of the table (for a per-Mach column), ``name`` the key's
    name where the schema's is a pattern (a free-form key), ``default`` a default the schema states
    in words (a surface's ``source``: the ``[actuators]`` one).
    """
    name = key.name if name is None else name
    args: tuple = ()
    if not key.required:
        args = (key.default if default is _SCHEMA_DEFAULT else default,)
    checks = key.checks(n)
    if key.type == "string":
        return t.string(name, *args, choices=key.choices or None)
    if key.type == "boolean":
        return t.boolean(name, *args)
    if key.type == "integer":
        return t.integer(name, *args, **checks)
    if key.type == "number":
        return t.number(name, *args, **checks)
    if key.type in ("array", "array of rows"):
        return t.array(name, *args, **checks)
    if key.type == "table":
        return t.table(name, optional=not key.required)
    # the design goals' roots: one root (or [Re, Im]), or with n Mach numbers one per Mach number
    if key.type == "root pair":
        return t.array(name, *args, length=2) if n is None else t.array(name, *args, ndim=2, length=n, row_length=2)
    if key.type == "root":
        return t.number(name, *args) if n is None else t.array(name, *args, length=n)
    raise TypeError(f"{key.type!r}: no reader for this key type")


def _finish(t: Table, spec: TableSpec) -> None:
    """Refuse every key of ``t`` that the schema's table ``spec`` does not have (likely a typo)."""
    allowed = spec.names
    holder = spec.placeholder
    for key in t._data:
        if key in allowed or spec.free_form is not None:
            continue
        if holder is not None:
            if not holder.choices or key in holder.choices:
                continue
            raise t.error(
                key,
                f"unknown {holder.noun}{_did_you_mean(key, list(holder.choices))} (have {', '.join(holder.choices)})",
            )
        raise t.error(key, f"unknown key{_did_you_mean(key, sorted(allowed))}")


def _check_rules(t: Table, spec: TableSpec, present: set[str], values: dict) -> None:
    """The schema's rules between the keys of ``t`` (:class:`~spaceplane.vehicles.schema.Rule`)."""
    for rule in spec.rules:
        key = rule.violation(present, values)
        if key is not None:
            raise t.error(key, rule.message)


def list_vehicles() -> list[str]:
    """Names of the vehicles embedded in the package.

    Examples
    --------
    >>> from spaceplane.vehicles import list_vehicles
    >>> list_vehicles()
    ['boeing-747-cruise', 'nal-spaceplane', 'navion', 'winged-cone']
    """
    return sorted(EMBEDDED)


def resolve_vehicle_path(name_or_path) -> Path:
    """The file behind ``--vehicle``: an embedded vehicle's name, or a path to a TOML file.

    Parameters
    ----------
    name_or_path : str or path-like
        An embedded vehicle's name or a file path.

    Examples
    --------
    >>> resolve_vehicle_path("navion").name
    'navion.toml'
    """
    key = str(name_or_path)
    if key in EMBEDDED:
        return Path(str(resources.files("spaceplane.vehicles").joinpath(EMBEDDED[key])))
    path = Path(key)
    if path.suffix.lower() != ".toml" and not path.exists():
        close = difflib.get_close_matches(key, list_vehicles(), n=1, cutoff=0.6)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise VehicleFileError(
            f"{key}: no such vehicle{hint}; give a path to a .toml file or one of: {', '.join(list_vehicles())}"
        )
    return path


def load_vehicle(name_or_path="nal-spaceplane") -> Vehicle:
    """Load a vehicle by embedded name (``"nal-spaceplane"``) or from a TOML file path.

    Raises
    ------
    VehicleFileError
        One line naming the file, the key path and the problem.

    Parameters
    ----------
    name_or_path : str or path-like
        Embedded name (``"nal-spaceplane"``, ``"navion"``, ...) or a TOML file path.

    Examples
    --------
    >>> from spaceplane.vehicles import load_vehicle
    >>> v = load_vehicle("nal-spaceplane")
    >>> v.id, v.mass.takeoff_mass_kg, v.geometry.reference_area_m2
    ('nal-spaceplane', 350000.0, 532.5)
    >>> import pathlib, tempfile                    # a file of one's own: here a copy of the Navion
    >>> from spaceplane.vehicles import resolve_vehicle_path
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "my_aircraft.toml"
    >>> _ = path.write_text(resolve_vehicle_path("navion").read_text())
    >>> load_vehicle(path).name
    'Navion (sea level, 176 ft/s)'
    """
    path = resolve_vehicle_path(name_or_path)
    raw = read_bytes_limited(path, VehicleFileError)  # once: the hash is of the bytes parsed
    data = parse_toml(decode_utf8(raw, path, VehicleFileError), path, VehicleFileError)
    digest = hashlib.sha256(raw).hexdigest()
    return vehicle_from_dict(data, file=path.name, path=path, sha256=digest)


def vehicle_from_dict(data: dict, *, file: str = "<vehicle>", path=None, sha256: str = "") -> Vehicle:
    """Validate parsed TOML data and build a :class:`~spaceplane.vehicles.Vehicle`.

    Parameters
    ----------
    data : dict
        Parsed TOML.
    file : str
        File name used in error messages.
    path : path-like, optional
        Where the data came from.
    sha256 : str
        Hash of the file, for provenance.

    Examples
    --------
    >>> import tomllib
    >>> data = tomllib.loads(resolve_vehicle_path("navion").read_text())
    >>> data["mass"]["takeoff_mass_kg"] *= 1.1                # the same aircraft, 10 % heavier
    >>> v = vehicle_from_dict(data, file="heavier.toml")
    >>> round(v.mass.takeoff_mass_kg, 1)
    1372.1
    >>> data["geometry"]["span_m"] = -1.0
    >>> try:
    ...     vehicle_from_dict(data, file="bad.toml")
    ... except VehicleFileError as e:
    ...     print(e)
    bad.toml: geometry.span_m: must be positive, got -1
    """
    root = Table(data, file, error=VehicleFileError)
    top = table_spec("")
    version = _get(root, top["schema_version"])
    if version not in top["schema_version"].choices:
        raise root.error("schema_version", f"unsupported version {version}; this program reads {SCHEMA_VERSION}")

    ident = _get(root, top["vehicle"])
    spec = table_spec("vehicle")
    vid, name, description, source = (_get(ident, spec[k]) for k in ("id", "name", "description", "source"))
    _finish(ident, spec)

    g = _get(root, top["geometry"])
    spec = table_spec("geometry")
    geometry = Geometry(
        **{k: _get(g, spec[k]) for k in ("length_m", "cg_from_nose_fraction", "span_m", "mean_chord_m")},
        reference_area_m2=_get(g, spec["reference_area_m2"]),
        source=_get(g, spec["source"]),
    )
    _finish(g, spec)

    m = _get(root, top["mass"])
    spec = table_spec("mass")
    mass = MassProperties(
        **{k: _get(m, spec[k]) for k in ("takeoff_mass_kg", "Ixx_kgm2", "Iyy_kgm2", "Izz_kgm2", "source")},
        **{k: _get(m, spec[k]) for k in ("Ixy_kgm2", "Ixz_kgm2", "Iyz_kgm2")},
    )
    _check_inertia(m, mass.inertia_tensor(), "Ixz_kgm2" if m.has("Ixz_kgm2") else "Ixx_kgm2")
    _finish(m, spec)

    e = _get(root, top["environment"])
    if e is None:
        environment = Environment()
    else:
        spec = table_spec("environment")
        environment = Environment(**{k.name: _get(e, k) for k in spec.keys})
        _finish(e, spec)

    # The spaceplane-specific tables are optional (a conventional aircraft has none), but the ascent
    # needs the polar and the engine, and the dynamic-pressure controller gains need the ascent.
    present = {k.name for k in top.keys if root.has(k.name)}
    _check_rules(root, top, present, {k.name: k.name in present for k in top.keys})
    aero = _get(root, top["aerodynamics"])
    polar = _read_polar(aero) if aero is not None else None
    prop = _get(root, top["propulsion"])
    engine = _read_engine(prop) if prop is not None else None
    at = _get(root, top["ascent"])
    ascent = _read_ascent(at) if at is not None else None

    reference_table = None
    rc = _get(root, top["reference_conditions"])
    if rc is not None:
        reference_table = _read_reference_conditions(rc, mass)

    derivatives = {}
    dt = _get(root, top["derivatives"])
    if dt is not None:
        spec = table_spec("derivatives.CONFIG")  # each sub-table, whatever the file names it
        for config, table in dt.subtables().items():
            meta = {"axes": _get(table, spec["axes"])}
            meta["CX_u_includes_thrust"] = _get(table, spec["CX_u_includes_thrust"])
            if table.has("canard_deg"):
                meta["canard_deg"] = _get(table, spec["canard_deg"])
            derivatives[config] = _read_mach_table(table, spec, f"derivative table '{config}'", meta=meta)
        _finish(dt, table_spec("derivatives"))

    trim = {}
    tt = _get(root, top["trim"])
    if tt is not None:
        spec = table_spec("trim.CONFIG")
        for config, table in tt.subtables().items():
            meta = {}
            if table.has("canard_deg"):
                meta["canard_deg"] = _get(table, spec["canard_deg"])
            trim[config] = _read_mach_table(table, spec, f"trim table '{config}'", meta=meta)
        _finish(tt, table_spec("trim"))

    q_controller = None
    qc = _get(root, top["q_controller"])
    if qc is not None:
        q_controller = _read_mach_table(qc, table_spec("q_controller"), "dynamic-pressure controller gains")

    published = {}
    pub = _get(root, top["published"])
    if pub is not None:
        spec = table_spec("published.NAME")
        for key, table in pub.subtables().items():
            values: dict[str, Any] = {"source": _get(table, spec["source"])}
            free = spec.free_form
            assert free is not None  # the schema's [published.NAME] takes any key
            for k in list(table._data):
                if k not in spec:
                    values[k] = _get(table, free, name=k)
            _finish(table, spec)
            published[key] = values
        _finish(pub, table_spec("published"))

    actuators = _read_actuators(_get(root, top["actuators"]))
    design = read_design(_get(root, top["design"]))

    _finish(root, top)
    return Vehicle(
        id=vid,
        name=name,
        description=description,
        source=source,
        geometry=geometry,
        mass=mass,
        environment=environment,
        polar=polar,
        engine=engine,
        ascent=ascent,
        reference_conditions=reference_table,
        derivatives=derivatives,
        trim=trim,
        q_controller=q_controller,
        published=published,
        actuators=actuators,
        design=design,
        path=Path(path) if path else None,
        sha256=sha256,
    )


def _check_inertia(t: Table, tensor, key: str) -> None:
    """The tensor of a rigid body: positive definite, principal moments obeying the triangle inequality."""
    tensors = np.asarray(tensor, dtype=float).reshape(-1, 3, 3)
    for i, J in enumerate(tensors):
        ev = np.linalg.eigvalsh(J)
        where = f" (row {i + 1})" if len(tensors) > 1 else ""
        if ev[0] <= 0:
            raise t.error(
                key,
                f"the inertia tensor is not positive definite{where} (principal moments "
                f"{', '.join(f'{v:.4g}' for v in ev)})",
            )
        if ev[2] > ev[0] + ev[1] + 1e-9 * ev[2]:
            largest = ("Ixx_kgm2", "Iyy_kgm2", "Izz_kgm2")[int(np.argmax(np.diag(J)))]
            raise t.error(
                largest,
                f"the principal moments of inertia violate the triangle inequality{where} "
                f"({', '.join(f'{v:.4g}' for v in ev)}): no rigid body has them",
            )


def _read_reference_conditions(t: Table, mass: MassProperties) -> MachTable:
    """``[reference_conditions]``: the rows, checked for what the linearisation needs."""
    spec = table_spec("reference_conditions")
    meta = {"inertia_axes": _get(t, spec["inertia_axes"]), "trim": _get(t, spec["trim"])}
    present = {k.name for k in spec.columns if t.has(k.name)}
    table = _read_mach_table(t, spec, "reference conditions", meta=meta)

    cols = table.columns
    n = len(table.mach)

    def column(name, fallback):
        if name in cols:
            return cols[name]
        return np.full(n, 0.0 if meta["inertia_axes"] == "stability" else fallback)

    J = inertia_tensor(
        column("Ixx_kgm2", mass.Ixx_kgm2),
        column("Iyy_kgm2", mass.Iyy_kgm2),
        column("Izz_kgm2", mass.Izz_kgm2),
        column("Ixy_kgm2", mass.Ixy_kgm2),
        column("Ixz_kgm2", mass.Ixz_kgm2),
        column("Iyz_kgm2", mass.Iyz_kgm2),
    )
    _check_inertia(t, J, "Ixz_kgm2" if "Ixz_kgm2" in present else "Ixx_kgm2")
    return table


def _read_actuators(t: Table | None) -> dict:
    """``[actuators]``: one optional sub-table per surface; a missing surface or key takes the default."""
    out = dict(DEFAULT_ACTUATORS)
    if t is None:
        return out
    outer = table_spec("actuators")
    source = _get(t, outer["source"])
    _finish(t, outer)  # an unknown surface, before its keys are read
    for name in list(t._data):
        if name == "source":
            continue
        s = t.table(name)
        spec = table_spec("actuators.SURFACE")
        out[name] = Actuator(
            **{
                k: _get(s, spec[k], default=spec[k].default_for(name))
                for k in ("time_constant_s", "position_limit_deg", "rate_limit_deg_per_s")
            },
            source=_get(s, spec["source"], default=source),
        )
        _finish(s, spec)
    return out


def read_design(t: Table | None) -> DesignSpec:
    """``[design]``: the MIL-F-8785C class, category and level, and optional step-1 goals.

    Every key is optional (docs/vehicle-format.md). ``[design.goals]`` gives a goal per mode,
    ``short_period`` and ``dutch_roll`` as ``[Re, Im]`` (Re < 0, Im >= 0; the conjugate implied),
    ``roll`` (< 0) and ``spiral`` as one root [1/s]; with a ``mach`` array each goal has one entry per
    Mach number instead.

    Parameters
    ----------
    t : Table or None
        The ``[design]`` table (None: the file has none).

    Returns
    -------
    DesignSpec

    Examples
    --------
    >>> from spaceplane.io.toml import Table
    >>> read_design(None).hq_class is None                       # no [design] table
    True
    >>> d = read_design(Table({"class": "III", "category": "B", "level": 1}, "v.toml", "design"))
    >>> d.hq_class, d.category, d.level
    ('III', 'B', 1)
    """
    if t is None:
        return DesignSpec()
    outer = table_spec("design")
    spec: dict[str, Any] = {"level": _get(t, outer["level"])}
    spec.update((field, _get(t, outer[key])) for field, key in (("hq_class", "class"), ("category", "category")))
    spec.update(region=_get(t, outer["region"]), source=_get(t, outer["source"]))
    g = _get(t, outer["goals"])
    _finish(t, outer)
    if g is None:
        return DesignSpec(**spec)
    inner = table_spec("design.goals")
    spec["goals_source"] = _get(g, inner["source"])
    mach = _get(g, inner["mach"])
    n = None if mach is None else len(mach)
    goals = {}
    modes = [k for k in inner.keys if k.type in ("root", "root pair")]
    for key in modes:
        mode = key.name
        if not g.has(mode):
            continue
        oscillatory = key.type == "root pair"
        raw = np.atleast_1d(_get(g, key, n))
        rows = (raw[None] if n is None else raw) if oscillatory else raw[:, None]
        for i, row in enumerate(rows):
            where = mode if n is None else f"{mode}[{i}]"
            if oscillatory and not (row[0] < 0 and row[1] >= 0):
                raise g.error(
                    where,
                    f"expected [Re, Im] with Re < 0 and Im >= 0 (a stable pair, upper root), "
                    f"got [{row[0]:g}, {row[1]:g}]",
                )
            if mode == "roll" and not row[0] < 0:
                raise g.error(where, f"must be negative (a convergent roll mode), got {row[0]:g}")
        goals[mode] = rows[:, 0] + 1j * rows[:, 1] if oscillatory else rows[:, 0].astype(complex)
    _finish(g, inner)
    if not goals:
        raise g.error(None, f"no goals given; expected some of {', '.join(k.name for k in modes)}")
    return DesignSpec(goal_mach=mach, goals=goals, **spec)


def _read_polar(aero: Table) -> Polar:
    outer, spec = table_spec("aerodynamics"), table_spec("aerodynamics.polar")
    drag_factor = _get(aero, outer["drag_factor"])
    _get(aero, outer["source"])
    p = _get(aero, outer["polar"])
    mach = _get(p, spec["mach"])
    cd = _get(p, spec["CD_alpha_deg_poly"], len(mach))
    cl = _get(p, spec["CL_alpha_deg_poly"], len(mach))
    source = _get(p, spec["source"])
    _finish(p, spec)
    _finish(aero, outer)
    return Polar(mach=mach, cd_poly=cd, cl_poly=cl, drag_factor=drag_factor, source=source)


def _read_engine(prop: Table) -> SeparableRationalEngine:
    outer = table_spec("propulsion")
    _get(prop, outer["model"])
    source = _get(prop, outer["source"])

    def factor(t: Table, spec: TableSpec, stem: str) -> RationalFactor:
        num = _get(t, spec[f"{stem}_numerator"])
        den_a = _get(t, spec[f"{stem}_denominator"])
        den = (1.0,) if den_a is None else tuple(den_a)
        if not any(den):
            raise t.error(f"{stem}_denominator", "must not be all zeros")
        return RationalFactor(tuple(num), den)

    def scaled(key: str, scale: str) -> tuple:
        t = _get(prop, outer[key])
        spec = table_spec(f"propulsion.{key}")
        out = (_get(t, spec[scale]), factor(t, spec, "altitude_km"), factor(t, spec, "mach"))
        _finish(t, spec)
        return out

    thrust = scaled("thrust_max", "scale_N")
    isp = scaled("specific_impulse", "scale_s")
    _finish(prop, outer)
    return SeparableRationalEngine(
        thrust_scale=thrust[0],
        thrust_altitude=thrust[1],
        thrust_mach=thrust[2],
        isp_scale=isp[0],
        isp_altitude=isp[1],
        isp_mach=isp[2],
        source=source,
    )


def _read_ascent(a: Table) -> AscentSpec:
    spec = table_spec("ascent")
    values = {k.name: _get(a, k) for k in spec.keys}
    values["reference_mach"] = tuple(values["reference_mach"])
    ascent = AscentSpec(**values)
    if ascent.dynamic_pressure_Pa < MIN_ASCENT_Q_PA:
        raise a.error(
            "dynamic_pressure_Pa",
            f"{ascent.dynamic_pressure_Pa:g} Pa is too low to climb on wings (below "
            f"{MIN_ASCENT_Q_PA:g} Pa); the key is in pascals, not kPa: "
            f"{ascent.dynamic_pressure_Pa:g} kPa is {ascent.dynamic_pressure_Pa * 1e3:g}",
        )
    if ascent.final_mach <= ascent.initial_mach:
        raise a.error("final_mach", f"must exceed initial_mach ({ascent.initial_mach:g}), got {ascent.final_mach:g}")
    _finish(a, spec)
    return ascent


def _read_mach_table(t: Table, spec: TableSpec, what: str, *, meta=None) -> MachTable:
    """A table of columns against ``mach``: the columns given, then the schema's presence rules."""
    meta = meta or {}
    mach = _get(t, spec["mach"])
    source = _get(t, spec["source"])
    values = {}
    for key in spec.columns:
        if t.has(key.name):
            values[key.name] = _get(t, key, len(mach))
    for key in spec.columns:
        if key.required and key.name not in values:
            _get(t, key, len(mach))  # the error: missing key (naming a near miss)
    _check_rules(t, spec, set(values), meta)
    _finish(t, spec)
    return MachTable(mach=mach, columns=values, source=source, name=what, meta=meta)
