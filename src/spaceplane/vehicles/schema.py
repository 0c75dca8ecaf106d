"""The vehicle file format as data: every table and key of a vehicle file (schema version 1).

One declarative description that the loader validates with (presence, type, default, range,
array shape, unknown keys and the rules that tie keys together) and that the documentation's
format page is generated from. A key is a :class:`Key`, a table a :class:`TableSpec`; :data:`SCHEMA`
lists the tables in the order of the page. A table name in capitals in a path (``CONFIG`` in
``derivatives.CONFIG``) stands for any name the file chooses (or one of a fixed set,
the ``choices`` of the placeholder key).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from spaceplane.environment.atmosphere import ATMOSPHERES
from spaceplane.io.toml import MAX_ARRAY_LENGTH
from spaceplane.vehicles.model import (
    DEFAULT_ACTUATORS,
    DERIVATIVE_NAMES,
    GOAL_MODES,
    HQ_CATEGORIES,
    HQ_CLASSES,
    OSCILLATORY_GOALS,
    SURFACES,
)

__all__ = [
    "SCHEMA_VERSION",
    "RANGES",
    "USUAL",
    "RANGE_NOTES",
    "DERIVATIVE_LIMIT",
    "MAX_LENGTH_M",
    "MAX_MASS_KG",
    "MAX_INERTIA_KGM2",
    "MIN_ASCENT_Q_PA",
    "AXES",
    "DESIGN_REGIONS",
    "KEY_TYPES",
    "Key",
    "Rule",
    "TableSpec",
    "SCHEMA",
    "table_spec",
    "iter_keys",
    "schema_dict",
    "markdown_tables",
    "markdown_ranges",
]

SCHEMA_VERSION = 1

#: Plausible ranges of the physical quantities of a vehicle file (SI). Outside them the loader refuses
#: the file naming the key and the range: a mass of 1e-29 kg or a gravity of 1e30 m/s^2 gave roots of
#: 4e10 1/s and thrusts of 4e35 N. Each is wide enough for any aircraft or launch vehicle: 0.1 kg (a
#: model) to 1e8 kg; speeds to 10 km/s (orbital 7.8 km/s); heights from -1 km (below sea level) to
#: 1000 km; gravity of the solar system's bodies (Moon 1.62, Jupiter 24.8 m/s^2); angle of attack
#: within +-60 deg (post-stall manoeuvres reach 60-70 deg, where no linear model of this format holds).
RANGES = {
    "mass_kg": (0.1, 1e8),
    "V_mps": (0.1, 1e4),
    "h_m": (-1e3, 1e6),
    "alpha_deg": (-60.0, 60.0),
    "gamma_deg": (-90.0, 90.0),
    "theta_deg": (-90.0, 90.0),
    "time_s": (0.0, 1e6),
    "density_kgpm3": (1e-12, 10.0),
    "dynamic_pressure_Pa": (1e-3, 1e7),
    "thrust_N": (0.0, 1e9),
    "dthrust_dV_N_per_mps": (-1e7, 1e7),
    "CL": (-10.0, 10.0),
    "CD": (1e-5, 10.0),
    "Cm": (-10.0, 10.0),
    "gravity_mps2": (0.1, 100.0),
    "planet_radius_m": (1e5, 1e8),
    "reference_area_m2": (1e-4, 1e8),
    "length_m": (1e-2, 1e4),
}

#: Usual ranges, inside :data:`RANGES`: a value outside is analysed as given, with one warning
#: naming the key (:class:`~spaceplane.errors.UnusualValueWarning`). They hold the embedded vehicles
#: and the aircraft and launch vehicles of the literature: an angle of attack beyond 30 deg is
#: post-stall; a mass below 10 kg a model; heights above 200 km and speeds above 8 km/s are orbital;
#: a gravity below 1 m/s^2 is smaller than the Moon's; a drag coefficient above 2 is a flat plate's.
USUAL = {
    "mass_kg": (10.0, 1e7),
    "V_mps": (1.0, 8000.0),
    "h_m": (-500.0, 2e5),
    "alpha_deg": (-30.0, 30.0),
    "density_kgpm3": (1e-10, 2.0),
    "dynamic_pressure_Pa": (1.0, 2e5),
    "CL": (-3.0, 3.0),
    "CD": (1e-3, 2.0),
    "gravity_mps2": (1.0, 30.0),
    "reference_area_m2": (0.01, 1e4),
}

#: Why each plausible range is what it is (the format page's last column).
RANGE_NOTES = {
    "mass_kg": "a model aircraft to ten Saturn Vs",
    "V_mps": "orbital speed is 7.8 km/s",
    "h_m": "below sea level (the Dead Sea, −430 m) to 1 000 km",
    "alpha_deg": "post-stall manoeuvres reach 60–70°, where no linear model of this format holds",
    "density_kgpm3": "sea level 1.225; 1e-12 is above 500 km",
    "thrust_N": "a Saturn V's first stage is 3.5e7 N",
    "gravity_mps2": "the Moon 1.62, Jupiter 24.8",
}

#: Bound of every stability derivative: nondimensional derivatives of real vehicles are of order
#: 0.001-10 (Cm_q of the NAL Spaceplane: -4.4 at Mach 1.5); 1000 leaves room for any convention, while
#: a value like 1e301 would give eigenvalues of 7e301.
DERIVATIVE_LIMIT = 1e3
#: Physical bounds of the geometry and mass: no flying vehicle is longer than 10 km or heavier than
#: 1e8 kg (an A380 is 73 m and 5.8e5 kg); a span of 3e7 m made the design's matrices singular.
MAX_LENGTH_M = 1e4
MAX_MASS_KG = 1e8
#: Largest moment of inertia: the heaviest vehicle with all its mass at the largest length.
MAX_INERTIA_KGM2 = MAX_MASS_KG * MAX_LENGTH_M**2
#: Lowest constant dynamic pressure of an ascent [Pa]: winged ascents fly 20-100 kPa (the paper's 50 kPa);
#: a value below 1 kPa is almost always kPa written where Pa is meant.
MIN_ASCENT_Q_PA = 1000.0
#: Axes a derivative table or the inertia columns may be given in.
AXES = ("body", "stability")
#: Step-2 regions a ``[design]`` table may name (a region file is given on the command line).
DESIGN_REGIONS = ("paper", "mil-l1", "mil-l2", "mil-l3")

#: The value types of a key: TOML scalars, arrays of numbers (``"array of rows"``: a list of
#: equal-length lists), sub-tables, and the design goals' roots (``"root pair"``: ``[Re, Im]``).
KEY_TYPES = ("string", "integer", "number", "boolean", "array", "array of rows", "table", "root pair", "root")

_UNITS = (  # unit of a key from its name's suffix (longest first); an explicit Key.unit overrides
    ("_N_per_mps", "N s/m"),
    ("_deg_per_kPa", "deg/kPa"),
    ("_deg_per_s", "deg/s"),
    ("_kgpm3", "kg/m³"),
    ("_kgm2", "kg m²"),
    ("_mps2", "m/s²"),
    ("_mps", "m/s"),
    ("_m2", "m²"),
    ("_Pa", "Pa"),
    ("_kg", "kg"),
    ("_km", "km"),
    ("_deg", "deg"),
    ("_m", "m"),
    ("_N", "N"),
    ("_s", "s"),
)


@dataclass(frozen=True)
class Key:
    """One key of a vehicle file's table: its type, unit, presence, default, checks and meaning.

    Parameters
    ----------
    name : str
        The key; in capitals (``CONFIG``) a placeholder for sub-tables named by the file.
    type : str
        One of :data:`KEY_TYPES`.
    description : str
        One line: what the value is.
    unit : str, optional
        Unit of the value; by default from the name's suffix (``_kgm2``: kg m²), none for a
        non-dimensional key.
    required : bool
        Whether the file must give it (a table's ``rules`` may require it conditionally).
    default : object
        The value taken when the key is absent (None: absent, the quantity is not given); a mapping
        gives one default per name of the enclosing placeholder table (the actuators' surfaces).
    default_text : str
        The default as the documentation states it when it is not the plain value (``"[mass]"``).
    default_source : str
        Where the default comes from.
    choices : tuple
        The allowed values of a string (the names of a placeholder table).
    positive, nonnegative : bool
        Every value > 0, or >= 0.
    minimum, maximum : float, optional
        Bounds (inclusive); from :data:`RANGES` when ``quantity`` names one and they are not given.
    usual : (float, float), optional
        The usual range (:data:`USUAL`); outside it a value is analysed with a warning.
    quantity : str
        The :data:`RANGES` entry whose plausible (and usual) range applies.
    increasing : bool
        Array values strictly increasing.
    per_mach : bool
        An array with one value (row) per Mach number of the table's ``mach`` key.
    length, row_length : int, optional
        Required number of values, and of values per row (``"array of rows"``).
    noun : str
        What a placeholder's names are, for the message refusing an unknown one.

    Examples
    --------
    >>> k = Key("span_m", "number", "wing span b", required=True, positive=True, quantity="length_m")
    >>> k.unit, k.minimum, k.maximum
    ('m', 0.01, 10000.0)
    >>> k.checks()
    {'positive': True, 'minimum': 0.01, 'maximum': 10000.0}
    >>> Key("CL", "array", "lift coefficient", per_mach=True, quantity="CL").checks(n=7)
    {'minimum': -10.0, 'maximum': 10.0, 'usual': (-3.0, 3.0), 'length': 7}
    """

    name: str
    type: str
    description: str
    unit: str | None = None
    required: bool = False
    default: Any = None
    default_text: str = ""
    default_source: str = ""
    choices: tuple = ()
    positive: bool = False
    nonnegative: bool = False
    minimum: float | None = None
    maximum: float | None = None
    usual: tuple[float, float] | None = None
    quantity: str = ""
    increasing: bool = False
    per_mach: bool = False
    length: int | None = None
    row_length: int | None = None
    noun: str = ""

    def __post_init__(self):
        if self.type not in KEY_TYPES:
            raise ValueError(f"{self.name}: unknown key type {self.type!r}")
        if self.quantity:
            lo, hi = RANGES[self.quantity]
            if self.minimum is None:
                object.__setattr__(self, "minimum", lo)
            if self.maximum is None:
                object.__setattr__(self, "maximum", hi)
            if self.usual is None and self.quantity in USUAL:
                object.__setattr__(self, "usual", USUAL[self.quantity])
        if self.unit is None:
            unit = next((u for suffix, u in _UNITS if self.name.endswith(suffix)), "")
            object.__setattr__(self, "unit", unit if self.type not in ("table", "string", "boolean") else "")

    @property
    def placeholder(self) -> bool:
        """Whether the key stands for sub-tables the file names (``CONFIG``, ``SURFACE``).

        Examples
        --------
        >>> table_spec("derivatives")["CONFIG"].placeholder, table_spec("")["derivatives"].placeholder
        (True, False)
        """
        return self.type == "table" and self.name.isupper()

    def checks(self, n: int | None = None) -> dict:
        """The keyword arguments of the value checks, as :class:`~spaceplane.io.toml.Table` takes them.

        Parameters
        ----------
        n : int, optional
            Number of Mach numbers of the table (for a ``per_mach`` array).

        Examples
        --------
        >>> Key("level", "integer", "level", minimum=1, maximum=3).checks()
        {'minimum': 1, 'maximum': 3}
        """
        out: dict[str, Any] = {}
        for name in ("positive", "nonnegative", "increasing"):
            if getattr(self, name):
                out[name] = True
        for name in ("minimum", "maximum", "usual"):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        if self.type == "array of rows":
            out["ndim"] = 2
        length = n if self.per_mach else self.length
        if length is not None:
            out["length"] = length
        if self.row_length is not None:
            out["row_length"] = self.row_length
        return out

    def default_for(self, name: str | None = None) -> Any:
        """The default, for the placeholder table named ``name`` when it is per name.

        Parameters
        ----------
        name : str, optional
            Name of the enclosing placeholder table (``"rudder"``).

        Examples
        --------
        >>> table_spec("actuators.rudder")["rate_limit_deg_per_s"].default_for("rudder")
        14.0
        """
        if isinstance(self.default, Mapping):
            return self.default[name]
        return self.default

    def range_text(self) -> str:
        """The checks of the value as the documentation writes them (``"> 0, ≤ 90"``).

        Examples
        --------
        >>> table_spec("geometry")["reference_area_m2"].range_text()
        '1e-4 – 1e8 (usual 0.01 – 1e4)'
        >>> table_spec("actuators.elevator")["position_limit_deg"].range_text()
        '> 0, ≤ 90'
        """
        parts = []
        lo, hi = self.minimum, self.maximum
        if self.positive and (lo is None or lo <= 0):
            parts.append("> 0")
        elif self.nonnegative and (lo is None or lo < 0):
            parts.append("≥ 0")
        if lo is not None and hi is not None:
            parts.append(f"{_num(lo)} – {_num(hi)}")
        elif hi is not None:
            parts.append(f"≤ {_num(hi)}")
        elif lo is not None:
            parts.append(f"≥ {_num(lo)}")
        if self.increasing:
            parts.append("increasing")
        text = ", ".join(parts)
        if self.usual is not None:
            text += f" (usual {_num(self.usual[0])} – {_num(self.usual[1])})"
        return text

    def type_text(self) -> str:
        """The type and shape as the documentation writes them.

        Examples
        --------
        >>> table_spec("derivatives.clean")["Cm_q"].type_text()
        'array, one per Mach'
        >>> table_spec("environment")["atmosphere"].type_text()
        '`"paper"` or `"ussa1976"`'
        """
        if self.choices and self.type != "table":
            shown = [f'`"{c}"`' if isinstance(c, str) else f"`{c}`" for c in self.choices]
            return " or ".join(shown) if len(shown) <= 2 else ", ".join(shown[:-1]) + " or " + shown[-1]
        if self.type == "root pair":
            return "`[Re, Im]`; with `mach` one per Mach"
        if self.type == "root":
            return "number; with `mach` an array, one per Mach"
        text = self.type
        if self.per_mach:
            text += ", one per Mach" if self.type == "array" else ", one row per Mach"
        if self.length is not None:
            text += f" of {self.length}"
        if self.row_length is not None:
            text += f", rows of {self.row_length}"
        return text

    def default_doc(self) -> str:
        """The presence and default as the documentation writes them.

        Examples
        --------
        >>> table_spec("environment")["gravity_mps2"].default_doc()
        '9.80665 (standard gravity, CGPM 1901)'
        >>> table_spec("geometry")["span_m"].default_doc()
        'required'
        """
        if self.required:
            return "required"
        if self.default_text:
            text = self.default_text
        elif isinstance(self.default, Mapping):
            text = ", ".join(f"{k} {_value(v)}" for k, v in self.default.items())
        elif self.default is None or self.default == ():
            text = "optional"
        else:
            text = _value(self.default)
        return f"{text} ({self.default_source})" if self.default_source else text

    def as_dict(self) -> dict:
        """The key as plain data (JSON): the fields that are set.

        Examples
        --------
        >>> table_spec("vehicle")["id"].as_dict()
        {'name': 'id', 'type': 'string', 'description': 'identifier (the name --vehicle takes)', 'required': True}
        """
        out: dict[str, Any] = {"name": self.name, "type": self.type, "description": self.description}
        if self.unit:
            out["unit"] = self.unit
        out["required"] = self.required
        if not self.required and self.default not in (None, ()):
            out["default"] = dict(self.default) if isinstance(self.default, Mapping) else self.default
        for name in ("default_text", "default_source", "noun"):
            if getattr(self, name):
                out[name] = getattr(self, name)
        if self.choices:
            out["choices"] = list(self.choices)
        for name in ("positive", "nonnegative", "increasing", "per_mach"):
            if getattr(self, name):
                out[name] = True
        for name in ("minimum", "maximum", "length", "row_length", "quantity"):
            if getattr(self, name) not in (None, ""):
                out[name] = getattr(self, name)
        if self.usual is not None:
            out["usual"] = list(self.usual)
        return out


@dataclass(frozen=True)
class Rule:
    """A check that ties keys of one table together (which of them must, or may not, be given).

    The loader applies the rules of a table in order, after its keys are read; the first that fails
    is the error, naming the key and ending with ``message``.

    Parameters
    ----------
    kind : {"required", "forbidden", "one_of", "not_both", "all_or_none"}
        ``required``: each of ``keys`` must be given; ``forbidden``: none of them may be;
        ``one_of``: at least one; ``not_both``: not all of them; ``all_or_none``: all or none.
    keys : tuple of str
        The keys the rule is about.
    message : str
        The end of the error (after the key path).
    text : str
        The rule as the documentation states it.
    when : (str, object), optional
        The rule applies only when this key has this value (a table key of the root: True when the
        file has the table).
    on : str
        The key the error names, when not the one the kind implies (``one_of``: the first key;
        ``not_both``: the last).

    Examples
    --------
    >>> rule = table_spec("reference_conditions").rules[0]
    >>> rule.kind, rule.keys, rule.when
    ('forbidden', ('CL', 'thrust_N'), ('trim', True))
    >>> rule.applies({"trim": False})
    False
    """

    kind: str
    keys: tuple[str, ...]
    message: str
    text: str
    when: tuple[str, Any] | None = None
    on: str = ""

    def applies(self, values: Mapping[str, Any]) -> bool:
        """Whether the rule's condition holds for the table's ``values``.

        Parameters
        ----------
        values : Mapping
            Values of the keys conditions name (``trim``, ``inertia_axes``; for the root: whether
            each table is present).

        Examples
        --------
        >>> table_spec("").rules[0].applies({"ascent": False})        # [q_controller] needs [ascent]
        True
        """
        return self.when is None or values.get(self.when[0]) == self.when[1]

    def violation(self, present: set[str] | frozenset[str], values: Mapping[str, Any]) -> str | None:
        """The key the error names if the rule fails for the keys ``present``, else None.

        Parameters
        ----------
        present : set of str
            Keys the table gives.
        values : Mapping
            As for :meth:`applies`.

        Returns
        -------
        str or None

        Examples
        --------
        >>> rule = table_spec("reference_conditions").rules[-2]        # the moments of inertia
        >>> rule.kind, rule.violation({"Ixx_kgm2", "Iyy_kgm2"}, {})
        ('all_or_none', 'Izz_kgm2')
        >>> rule.violation(set(), {}) is None
        True
        """
        if not self.applies(values):
            return None
        given = [k for k in self.keys if k in present]
        missing = [k for k in self.keys if k not in present]
        if self.kind == "required" and missing:
            return self.on or missing[0]
        if self.kind == "forbidden" and given:
            return self.on or given[0]
        if self.kind == "one_of" and not given:
            return self.on or self.keys[0]
        if self.kind == "not_both" and not missing:
            return self.on or self.keys[-1]
        if self.kind == "all_or_none" and given and missing:
            return self.on or missing[0]
        return None


@dataclass(frozen=True)
class TableSpec:
    """One table of a vehicle file: its keys and the rules between them.

    Parameters
    ----------
    path : str
        Dotted path (``"aerodynamics.polar"``; ``""`` for the top level; capitals for a placeholder).
    description : str
        One line: what the table is.
    keys : tuple of Key
        Its keys, sub-tables included, in the order the documentation lists them.
    rules : tuple of Rule
        Checks between keys (:class:`Rule`).
    free_form : Key, optional
        The type of every other key (``[published.NAME]``: any name, each a number).

    Examples
    --------
    >>> g = table_spec("geometry")
    >>> [k.name for k in g.keys if k.required]
    ['span_m', 'mean_chord_m', 'reference_area_m2']
    >>> g["length_m"].default is None
    True
    """

    path: str
    description: str
    keys: tuple[Key, ...]
    rules: tuple[Rule, ...] = ()
    free_form: Key | None = None
    _by_name: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        by_name = {k.name: k for k in self.keys}
        if len(by_name) != len(self.keys):
            raise ValueError(f"[{self.path}]: a key is listed twice")
        object.__setattr__(self, "_by_name", by_name)

    def __getitem__(self, name: str) -> Key:
        return self._by_name[name]

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    @property
    def names(self) -> tuple[str, ...]:
        """The keys a file may write literally (placeholders excluded).

        Examples
        --------
        >>> table_spec("actuators").names
        ('source',)
        """
        return tuple(k.name for k in self.keys if not k.placeholder)

    @property
    def placeholder(self) -> Key | None:
        """The key standing for sub-tables the file names, if the table has one.

        Examples
        --------
        >>> table_spec("actuators").placeholder.choices, table_spec("mass").placeholder is None
        (('elevator', 'aileron', 'rudder'), True)
        """
        return next((k for k in self.keys if k.placeholder), None)

    @property
    def columns(self) -> tuple[Key, ...]:
        """The keys with one value per Mach number (a Mach table's columns).

        Examples
        --------
        >>> [k.name for k in table_spec("trim.clean").columns]
        ['Cm0', 'elevator_trim_deg']
        """
        return tuple(k for k in self.keys if k.per_mach)

    @property
    def title(self) -> str:
        """The table as a file writes its header (``[derivatives.CONFIG]``; ``(top level)``).

        Examples
        --------
        >>> table_spec("derivatives.clean").title
        '[derivatives.CONFIG]'
        """
        return f"[{self.path}]" if self.path else "(top level)"

    def as_dict(self) -> dict:
        """The table as plain data (JSON).

        Examples
        --------
        >>> d = table_spec("q_controller").as_dict()
        >>> d["path"], [k["name"] for k in d["keys"]]
        ('q_controller', ['mach', 'K_deg_per_kPa', 'source'])
        """
        out: dict[str, Any] = {
            "path": self.path,
            "description": self.description,
            "keys": [k.as_dict() for k in self.keys],
        }
        if self.rules:
            out["rules"] = [r.text for r in self.rules]
        if self.free_form is not None:
            out["free_form"] = self.free_form.as_dict()
        return out


def _source(what: str = "where the table's numbers come from") -> Key:
    return Key("source", "string", what, default="")


def _mach(what: str = "Mach numbers of the rows") -> Key:
    return Key("mach", "array", what, required=True, positive=True, increasing=True)


def _column(name: str, description: str, **kw) -> Key:
    return Key(name, "array", description, per_mach=True, **kw)


_PER = {  # what a derivative is taken with respect to, by its name's suffix
    "alpha": "α, per radian",
    "beta": "β, per radian",
    "q": "(q c/2V)",
    "p": "(p b/2V)",
    "r": "(r b/2V)",
    "alphadot": "(α̇ c/2V)",
    "de": "δe (elevator), per radian",
    "da": "δa (aileron), per radian",
    "dr": "δr (rudder), per radian",
    "u": "(ΔV/V0), the aerodynamic part (below)",
}


def _derivative(name: str) -> Key:
    coefficient, variable = name.split("_", 1)
    return _column(
        name,
        f"∂{coefficient}/∂{_PER[variable]}",
        minimum=-DERIVATIVE_LIMIT,
        maximum=DERIVATIVE_LIMIT,
        default_text="0",
        unit="",
    )


def _factor(stem: str, what: str) -> tuple[Key, Key]:
    return (
        Key(f"{stem}_numerator", "array", f"{what}: numerator coefficients, ascending powers", required=True, unit=""),
        Key(
            f"{stem}_denominator",
            "array",
            f"{what}: denominator coefficients, ascending powers (not all zero)",
            default_text="1",
            unit="",
        ),
    )


def _goal(mode: str) -> Key:
    what = mode.replace("_", "-") + " goal"
    oscillatory = mode in OSCILLATORY_GOALS
    return Key(
        mode,
        "root pair" if oscillatory else "root",
        f"{what}: the upper root of the pair, Re < 0, Im ≥ 0"
        if oscillatory
        else f"{what} root (< 0)"
        if mode == "roll"
        else f"{what} root",
        unit="1/s",
        default_text="from the class",
    )


_INERTIA: dict[str, Any] = {"positive": True, "maximum": MAX_INERTIA_KGM2}

SCHEMA: tuple[TableSpec, ...] = (
    TableSpec(
        "",
        "the file: its schema version and tables",
        (
            Key("schema_version", "integer", "version of this format", required=True, choices=(SCHEMA_VERSION,)),
            Key("vehicle", "table", "identification", required=True),
            Key("geometry", "table", "reference geometry", required=True),
            Key("mass", "table", "mass and inertia", required=True),
            Key("environment", "table", "atmosphere and gravity"),
            Key("aerodynamics", "table", "lift/drag polar of the ascent"),
            Key("propulsion", "table", "engine model of the ascent"),
            Key("ascent", "table", "the constant-dynamic-pressure ascent"),
            Key("reference_conditions", "table", "linearisation points"),
            Key("derivatives", "table", "stability derivatives per configuration"),
            Key("trim", "table", "trim tables per configuration"),
            Key("q_controller", "table", "gains of the dynamic-pressure controller"),
            Key("published", "table", "results the source published"),
            Key("actuators", "table", "control-surface actuators"),
            Key("design", "table", "what the stability augmentation is designed to"),
        ),
        rules=(
            Rule(
                "forbidden",
                ("q_controller",),
                "needs an [ascent] table (the gains belong to the ascent's dynamic-pressure controller)",
                "`[q_controller]` needs `[ascent]`",
                when=("ascent", False),
            ),
            Rule(
                "required",
                ("aerodynamics",),
                "missing table (the [ascent] needs the lift/drag polar)",
                "`[ascent]` needs `[aerodynamics]`",
                when=("ascent", True),
            ),
            Rule(
                "required",
                ("propulsion",),
                "missing table (the [ascent] needs the engine model)",
                "`[ascent]` needs `[propulsion]`",
                when=("ascent", True),
            ),
        ),
    ),
    TableSpec(
        "vehicle",
        "what the vehicle is",
        (
            Key("id", "string", "identifier (the name --vehicle takes)", required=True),
            Key("name", "string", "display name", required=True),
            Key("description", "string", "one paragraph about the vehicle", default=""),
            _source("where the vehicle's data come from"),
        ),
    ),
    TableSpec(
        "geometry",
        "reference geometry b, c, S (and the length and centre of gravity of the NAL panel geometry)",
        (
            Key("span_m", "number", "wing span b", required=True, positive=True, quantity="length_m"),
            Key(
                "mean_chord_m", "number", "mean aerodynamic chord c", required=True, positive=True, quantity="length_m"
            ),
            Key(
                "reference_area_m2",
                "number",
                "reference area S",
                required=True,
                positive=True,
                quantity="reference_area_m2",
            ),
            Key(
                "length_m",
                "number",
                "length (only the NAL panel geometry, Appendix 2, needs it)",
                positive=True,
                quantity="length_m",
            ),
            Key(
                "cg_from_nose_fraction",
                "number",
                "centre of gravity, fraction of the length from the nose",
                minimum=0.0,
                maximum=1.0,
            ),
            _source(),
        ),
    ),
    TableSpec(
        "mass",
        "mass and body-axis inertia (take-off, or the reference mass); sign convention below",
        (
            Key("takeoff_mass_kg", "number", "mass m", required=True, positive=True, quantity="mass_kg"),
            Key("Ixx_kgm2", "number", "moment of inertia I_xx, body axes", required=True, **_INERTIA),
            Key("Iyy_kgm2", "number", "moment of inertia I_yy, body axes", required=True, **_INERTIA),
            Key("Izz_kgm2", "number", "moment of inertia I_zz, body axes", required=True, **_INERTIA),
            _source(),
            Key("Ixy_kgm2", "number", "product of inertia ∫ x y dm, body axes", default=0.0),
            Key("Ixz_kgm2", "number", "product of inertia ∫ x z dm, body axes", default=0.0),
            Key("Iyz_kgm2", "number", "product of inertia ∫ y z dm, body axes", default=0.0),
        ),
    ),
    TableSpec(
        "environment",
        "atmosphere model and gravity (the table is optional: every key has its default)",
        (
            Key(
                "atmosphere",
                "string",
                "atmosphere model",
                default="paper",
                choices=tuple(ATMOSPHERES),
                default_source="the paper's eqs 5–6",
            ),
            Key(
                "gravity_mps2",
                "number",
                "gravity g",
                default=9.80665,
                positive=True,
                quantity="gravity_mps2",
                default_source="standard gravity, CGPM 1901",
            ),
            Key(
                "planet_radius_m",
                "number",
                "planet radius",
                default=6378137.0,
                positive=True,
                quantity="planet_radius_m",
                default_source="WGS 84 equatorial radius",
            ),
            _source(),
            Key(
                "gravity_components",
                "string",
                "gravity in eq (17): as printed (F_y = m g sin Φ, to reproduce the paper's tables) or m g cos θ sin Φ",
                default="paper",
                choices=("paper", "exact"),
            ),
        ),
    ),
    TableSpec(
        "aerodynamics",
        "the lift/drag polar of the ascent¹",
        (
            Key("drag_factor", "number", "multiplies the tabulated drag (1.1 in §3.2)", default=1.0, positive=True),
            _source(),
            Key("polar", "table", "the polar", required=True),
        ),
    ),
    TableSpec(
        "aerodynamics.polar",
        "polynomials of CD and CL in α [deg] per Mach number (Table 1); held constant below the first",
        (
            _mach("Mach grid"),
            Key(
                "CD_alpha_deg_poly",
                "array of rows",
                "CD: ascending-power polynomial coefficients in α [deg]",
                required=True,
                per_mach=True,
                unit="",
            ),
            Key(
                "CL_alpha_deg_poly",
                "array of rows",
                "CL: ascending-power polynomial coefficients in α [deg]",
                required=True,
                per_mach=True,
                unit="",
            ),
            _source(),
        ),
    ),
    TableSpec(
        "propulsion",
        "the engine of the ascent¹: T_max = s_T A(h) B(M), Isp = s_I C(h) D(M), each factor a ratio "
        "of polynomials (h in km)",
        (
            Key("model", "string", "engine model", required=True, choices=("separable-rational",)),
            _source(),
            Key("thrust_max", "table", "maximum thrust, eq (12)", required=True),
            Key("specific_impulse", "table", "specific impulse, eq (13)", required=True),
        ),
    ),
    TableSpec(
        "propulsion.thrust_max",
        "maximum thrust, eq (12)",
        (
            Key("scale_N", "number", "scale s_T", required=True, positive=True),
            *_factor("altitude_km", "A(h), h in km"),
            *_factor("mach", "B(M)"),
        ),
    ),
    TableSpec(
        "propulsion.specific_impulse",
        "specific impulse, eq (13)",
        (
            Key("scale_s", "number", "scale s_I", required=True, positive=True),
            *_factor("altitude_km", "C(h), h in km"),
            *_factor("mach", "D(M)"),
        ),
    ),
    TableSpec(
        "ascent",
        "the constant-dynamic-pressure ascent (§3.1)¹",
        (
            Key(
                "dynamic_pressure_Pa",
                "number",
                f"the constant dynamic pressure Q (at least {MIN_ASCENT_Q_PA:g} Pa: in pascals, not kPa)",
                required=True,
                positive=True,
                maximum=RANGES["dynamic_pressure_Pa"][1],
            ),
            Key("initial_mach", "number", "Mach number at the start", required=True, positive=True),
            Key(
                "initial_flight_path_angle_deg",
                "number",
                "flight-path angle at the start",
                required=True,
                minimum=-90.0,
                maximum=90.0,
            ),
            Key("initial_mass_kg", "number", "mass at the start", required=True, positive=True, quantity="mass_kg"),
            Key("final_mach", "number", "Mach number at the end (above initial_mach)", required=True, positive=True),
            Key(
                "thrust_ramp_s",
                "number",
                "thrust ramp of eq (14); 0: maximum thrust from the start",
                default=0.0,
                nonnegative=True,
            ),
            Key(
                "reference_mach",
                "array",
                "Mach numbers where the state is recorded exactly",
                default=(),
                positive=True,
                increasing=True,
                default_text="none",
            ),
            _source(),
        ),
    ),
    TableSpec(
        "reference_conditions",
        "the linearisation points, one row per flight condition (Table A.1 for the NAL Spaceplane)",
        (
            _mach("Mach numbers of the conditions (a label only when the derivative table has one row)"),
            _source(),
            Key(
                "inertia_axes",
                "string",
                "axes of the table's inertia columns; stability-axis values are rotated to body axes at "
                "each row's α0, J_b = R J_s Rᵀ",
                default="body",
                choices=AXES,
            ),
            Key(
                "trim",
                "boolean",
                "true: CL0 and T0 from the force balance (below) instead of CL, thrust_N",
                default=False,
            ),
            _column("time_s", "time", quantity="time_s"),
            _column("mass_kg", "mass", positive=True, quantity="mass_kg", default_text="`[mass]`"),
            _column("Ixx_kgm2", "moment of inertia I_xx", positive=True, default_text="`[mass]`"),
            _column("Iyy_kgm2", "moment of inertia I_yy", positive=True, default_text="`[mass]`"),
            _column("Izz_kgm2", "moment of inertia I_zz", positive=True, default_text="`[mass]`"),
            _column("alpha_deg", "angle of attack α0 of the body x-axis", required=True, quantity="alpha_deg"),
            _column("gamma_deg", "flight-path angle γ0", quantity="gamma_deg", default_text="0"),
            _column("V_mps", "airspeed V0", required=True, positive=True, quantity="V_mps"),
            _column("h_m", "altitude (density from the atmosphere model)", quantity="h_m"),
            _column("thrust_N", "thrust T0", nonnegative=True, quantity="thrust_N"),
            _column("CL", "lift coefficient CL0", quantity="CL"),
            _column("CD", "drag coefficient CD0", required=True, positive=True, quantity="CD"),
            _column("Ixy_kgm2", "product of inertia I_xy", default_text="`[mass]`"),
            _column("Ixz_kgm2", "product of inertia I_xz", default_text="`[mass]`"),
            _column("Iyz_kgm2", "product of inertia I_yz", default_text="`[mass]`"),
            _column(
                "density_kgpm3",
                "air density (used if given with h_m, which is then for information)",
                positive=True,
                quantity="density_kgpm3",
            ),
            _column(
                "dthrust_dV_N_per_mps",
                "dT/dV at fixed throttle",
                quantity="dthrust_dV_N_per_mps",
                default_text="0 (constant thrust)",
            ),
            _column("Cm", "pitching-moment coefficient C_m0", quantity="Cm", default_text="0 (trimmed)"),
            _column(
                "dynamic_pressure_Pa",
                "dynamic pressure Q (ρ = 2Q/V²; used if given with h_m)",
                positive=True,
                quantity="dynamic_pressure_Pa",
            ),
            _column("theta_deg", "pitch angle θ0 = α0 + γ0", quantity="theta_deg"),
        ),
        rules=(
            Rule(
                "forbidden",
                ("CL", "thrust_N"),
                "not allowed with trim = true (the force balance gives CL and the thrust)",
                "`CL` and `thrust_N` are required unless `trim = true`, and not allowed with it",
                when=("trim", True),
            ),
            Rule(
                "required",
                ("CL", "thrust_N"),
                "missing key (or set trim = true to compute CL and thrust from a force balance)",
                "",
                when=("trim", False),
            ),
            Rule(
                "one_of",
                ("h_m", "density_kgpm3", "dynamic_pressure_Pa"),
                "missing key (give the altitude h_m, the density density_kgpm3 or the dynamic "
                "pressure dynamic_pressure_Pa)",
                "one of `h_m`, `density_kgpm3` and `dynamic_pressure_Pa` is required",
            ),
            Rule(
                "not_both",
                ("gamma_deg", "theta_deg"),
                "give the flight-path angle gamma_deg or the pitch angle theta_deg, not both",
                "`gamma_deg` or `theta_deg`, not both",
            ),
            Rule(
                "not_both",
                ("density_kgpm3", "dynamic_pressure_Pa"),
                "give the density or the dynamic pressure, not both",
                "`density_kgpm3` or `dynamic_pressure_Pa`, not both",
            ),
            Rule(
                "all_or_none",
                ("Ixx_kgm2", "Iyy_kgm2", "Izz_kgm2"),
                "missing key (give all three moments of inertia, or none to use [mass])",
                "`Ixx_kgm2`, `Iyy_kgm2`, `Izz_kgm2`: all three or none",
            ),
            Rule(
                "one_of",
                ("Ixx_kgm2", "Iyy_kgm2", "Izz_kgm2"),
                "is 'stability' but the table has no moments of inertia (Ixx_kgm2, Iyy_kgm2, Izz_kgm2); "
                "[mass] is in body axes",
                '`inertia_axes = "stability"` needs the moments of inertia (`[mass]` is in body axes)',
                when=("inertia_axes", "stability"),
                on="inertia_axes",
            ),
        ),
    ),
    TableSpec(
        "derivatives",
        "stability derivatives, one table per configuration",
        (Key("CONFIG", "table", "one configuration (e.g. clean, canard)", noun="configuration"),),
    ),
    TableSpec(
        "derivatives.CONFIG",
        "the derivatives of one configuration against Mach; a missing derivative is zero",
        (
            _mach(),
            _source(),
            Key("axes", "string", "axes of the table (below)", default="body", choices=AXES),
            Key(
                "CX_u_includes_thrust",
                "boolean",
                "true if CX_u includes the thrust coefficient's change C_Tu (Etkin & Reid's convention)",
                default=False,
            ),
            Key("canard_deg", "number", "canard setting of the configuration"),
            *(_derivative(name) for name in DERIVATIVE_NAMES),
        ),
    ),
    TableSpec(
        "trim",
        "trim tables, one per configuration",
        (Key("CONFIG", "table", "one configuration", noun="configuration"),),
    ),
    TableSpec(
        "trim.CONFIG",
        "the trim of one configuration against Mach",
        (
            _mach(),
            _source(),
            Key("canard_deg", "number", "canard setting of the configuration"),
            _column("Cm0", "pitching moment at zero α", required=True),
            _column("elevator_trim_deg", "elevator angle that trims", required=True),
        ),
    ),
    TableSpec(
        "q_controller",
        "gain of the dynamic-pressure controller, eq (33) (needs `[ascent]`)",
        (
            _mach(),
            _column("K_deg_per_kPa", "gain K", required=True),
            _source(),
        ),
    ),
    TableSpec(
        "published",
        "results the source published, one table per result",
        (Key("NAME", "table", "one published result (e.g. ascent_initial)", noun="result"),),
    ),
    TableSpec(
        "published.NAME",
        "numbers under names of the file's choosing (e.g. h_m, V_mps, mach12_time_s)",
        (_source(),),
        free_form=Key("*", "number", "a published number", unit=""),
    ),
    TableSpec(
        "actuators",
        "control-surface actuators δ̇ = (δ_c − δ)/τ with position and rate limits; every surface optional",
        (
            _source("where the actuator data come from (the default of each surface's source)"),
            Key("SURFACE", "table", "one surface", choices=SURFACES, noun="control surface"),
        ),
    ),
    TableSpec(
        "actuators.SURFACE",
        "one surface's actuator; a missing key takes the surface's default (sources below)",
        (
            Key(
                "time_constant_s",
                "number",
                "lag τ; 0 is an ideal actuator",
                default={s: DEFAULT_ACTUATORS[s].time_constant_s for s in SURFACES},
                nonnegative=True,
                maximum=10.0,
            ),
            Key(
                "position_limit_deg",
                "number",
                "largest deflection either way",
                default={s: DEFAULT_ACTUATORS[s].position_limit_deg for s in SURFACES},
                positive=True,
                maximum=90.0,
            ),
            Key(
                "rate_limit_deg_per_s",
                "number",
                "largest deflection rate either way",
                default={s: DEFAULT_ACTUATORS[s].rate_limit_deg_per_s for s in SURFACES},
                positive=True,
            ),
            Key("source", "string", "where the surface's data come from", default_text="the `[actuators]` source"),
        ),
    ),
    TableSpec(
        "design",
        "what the stability augmentation is designed to; the command line overrides each key",
        (
            Key(
                "level",
                "integer",
                "the MIL-F-8785C level asked for (default step-2 region `mil-l<level>`)",
                minimum=1,
                maximum=3,
                default_text="1",
            ),
            Key("class", "string", "MIL-F-8785C aircraft class", choices=HQ_CLASSES, default_text='`"III"`'),
            Key("category", "string", "flight-phase category", choices=HQ_CATEGORIES, default_text='`"B"`'),
            Key("region", "string", "step-2 region", choices=DESIGN_REGIONS, default_text="`mil-l<level>`"),
            _source(),
            Key("goals", "table", "step-1 goals"),
        ),
    ),
    TableSpec(
        "design.goals",
        "step-1 goals [1/s]; with `mach`, one entry per Mach number; at least one goal",
        (
            _source(),
            Key("mach", "array", "Mach numbers of per-Mach goals", positive=True, increasing=True),
            *(_goal(mode) for mode in GOAL_MODES),
        ),
    ),
)

_BY_PATH = {spec.path: spec for spec in SCHEMA}


def table_spec(path: str) -> TableSpec:
    """The schema of the table at a file's dotted ``path`` (``"derivatives.clean"`` → ``derivatives.CONFIG``).

    Parameters
    ----------
    path : str
        Dotted key path of a table as a file writes it ('' for the top level), or the schema's own
        path with placeholders.

    Raises
    ------
    KeyError
        No table of the format has that path.

    Examples
    --------
    >>> table_spec("derivatives.clean").path, table_spec("actuators.rudder").path
    ('derivatives.CONFIG', 'actuators.SURFACE')
    >>> table_spec("").title
    '(top level)'
    """
    if path in _BY_PATH:
        return _BY_PATH[path]
    parent, _, name = path.rpartition(".")
    holder = table_spec(parent).placeholder if "." in path else None
    if holder is None or (holder.choices and name not in holder.choices):
        raise KeyError(path)
    return _BY_PATH[f"{table_spec(parent).path}.{holder.name}"]


def iter_keys() -> Iterator[tuple[TableSpec, Key]]:
    """Every (table, key) of the format, in the documentation's order.

    Examples
    --------
    >>> sum(1 for _ in iter_keys()) > 150
    True
    """
    for spec in SCHEMA:
        for key in spec.keys:
            yield spec, key


def schema_dict() -> dict:
    """The whole schema as plain data (``spaceplane vehicles --schema --json``).

    Examples
    --------
    >>> d = schema_dict()
    >>> d["schema_version"], d["tables"][1]["path"], sorted(d["ranges"]["CD"])
    (1, 'vehicle', ['maximum', 'minimum', 'usual'])
    """
    return {
        "schema_version": SCHEMA_VERSION,
        "max_array_length": MAX_ARRAY_LENGTH,
        "tables": [spec.as_dict() for spec in SCHEMA],
        "ranges": {
            q: {"minimum": lo, "maximum": hi, **({"usual": list(USUAL[q])} if q in USUAL else {})}
            for q, (lo, hi) in RANGES.items()
        },
    }


def _num(x: float) -> str:
    """A bound as the page writes it: ``1e-4``, ``0.01``, ``−1000``, ``1e16``."""
    if x == 0:
        return "0"
    sign = "−" if x < 0 else ""
    a = abs(x)
    if a == int(a) and a < 1e4:
        return f"{sign}{int(a)}"
    exponent = math.floor(math.log10(a))
    mantissa = a / 10**exponent
    if abs(mantissa - round(mantissa)) < 1e-9 and round(mantissa) == 1 and (a >= 1e4 or a < 1e-3):
        return f"{sign}1e{exponent}"
    if abs(mantissa - round(mantissa, 1)) < 1e-9 and (a >= 1e4 or a < 1e-3):
        return f"{sign}{round(mantissa, 1):g}e{exponent}"
    return f"{sign}{a:g}"


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return f"`{str(v).lower()}`"
    if isinstance(v, str):
        return f'`"{v}"`' if v else '`""`'
    if isinstance(v, float) and v == int(v) and abs(v) < 1e15:
        return f"{int(v)}" if abs(v) >= 1 or v == 0 else f"{v:g}"
    return f"{v:g}" if isinstance(v, float) else str(v)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def markdown_tables(level: int = 3) -> str:
    """The format's tables as Markdown: a heading, a line and a key table per table.

    Parameters
    ----------
    level : int
        Heading level of each table's heading.

    Examples
    --------
    >>> text = markdown_tables()
    >>> print(text.splitlines()[0])
    ### The top level
    >>> "| `span_m` | number | m | required | 0.01 – 1e4 | wing span b |" in text
    True
    """
    out = []
    for spec in SCHEMA:
        out.append(f"{'#' * level} `{spec.title}`" if spec.path else f"{'#' * level} The top level")
        out.append(spec.description[:1].upper() + spec.description[1:] + ".")
        rows = ["| key | type | unit | default | range | meaning |", "|---|---|---|---|---|---|"]
        for key in spec.keys:
            name = f"`[{spec.path}.{key.name}]`" if key.type == "table" and spec.path else f"`{key.name}`"
            if key.type == "table" and not spec.path:
                name = f"`[{key.name}]`"
            if key.placeholder:
                name += f" ({key.noun}{': ' + ', '.join(f'`{c}`' for c in key.choices) if key.choices else ''})"
            rng = key.range_text()
            rows.append(
                f"| {name} | {_cell(key.type_text())} | {key.unit} | {_cell(key.default_doc())} | "
                f"{_cell(rng)} | {_cell(key.description)} |"
            )
        if spec.free_form is not None:
            f = spec.free_form
            rows.append(f"| any other key | {f.type_text()} | | optional | | {_cell(f.description)} |")
        out.append("\n".join(rows))
        rules = [r.text for r in spec.rules if r.text]
        if rules:
            out.append("Rules: " + "; ".join(rules) + ".")
    return "\n\n".join(out) + "\n"


def markdown_ranges() -> str:
    """The plausible and usual ranges (:data:`RANGES`, :data:`USUAL`) as a Markdown table.

    Examples
    --------
    >>> print(markdown_ranges().splitlines()[2])
    | `mass_kg` (`mass.takeoff_mass_kg`, `ascent.initial_mass_kg`, `reference_conditions.mass_kg`) | 0.1 – 1e8 kg | 10 – 1e7 kg | a model aircraft to ten Saturn Vs |
    """
    users: dict[str, list[str]] = {}
    for spec, key in iter_keys():
        if key.quantity:
            users.setdefault(key.quantity, []).append(f"{spec.path}.{key.name}")
    rows = ["| key | range | usual | why |", "|---|---|---|---|"]
    for q, (lo, hi) in RANGES.items():
        unit = Key(q, "number", "").unit
        first = f"`{q}` (" + ", ".join(f"`{n}`" for n in users[q]) + ")"
        usual = f"{_num(USUAL[q][0])} – {_num(USUAL[q][1])}{' ' + unit if unit else ''}" if q in USUAL else ""
        rows.append(
            f"| {first} | {_num(lo)} – {_num(hi)}{' ' + unit if unit else ''} | {usual} | {RANGE_NOTES.get(q, '')} |"
        )
    return "\n".join(rows) + "\n"
