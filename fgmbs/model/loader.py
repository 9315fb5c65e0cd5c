"""Model files (TOML) -> validated `Transmission` in SI units.

Every key of a model file is declared below with its type, unit and the range
of physical values; anything else is an error that names the file, the key
and what is expected. Overrides (`--set KEY=VALUE`, named study knobs) are
applied to the raw file content before validation, so that they are checked
exactly like the file itself."""

from __future__ import annotations

import copy
import hashlib
import json
import math
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from fgmbs import units
from fgmbs.model.transmission import (
    AXES,
    Bearing,
    Gear,
    LoadSharingGroup,
    Mesh,
    ModelError,
    Operating,
    Rotor,
    Shaft,
    SolverSettings,
    Spline,
    StiffnessCurve,
    Transmission,
)
from fgmbs.physics.ltca import LtcaSettings
from fgmbs.physics.stiffness_curve import rectangular_curve

GEAR_KINDS = ("spur", "helical", "face")
STIFFNESS_KINDS = ("ltca", "table", "constant", "rectangular")
LIST_TABLES = ("gear", "rotor", "mesh", "bearing", "spline", "shaft", "load_sharing")
CENTRE_TOLERANCE = 0.01 * units.MM  # [m] allowed mismatch of a centre distance and the pitch radii


@dataclass(frozen=True)
class Key:
    """One model-file key: its type, its factor to SI, its default (None:
    required) and a check of the physical range."""

    kind: str  # "float", "int", "str", "vec2", "vec3", "strs", "table"
    factor: float = 1.0
    default: Any = None
    check: Callable[[Any], bool] | None = None
    expect: str = ""


def positive(v):
    return v > 0


def nonneg(v):
    return v >= 0


def all_positive(v):
    return all(x > 0 for x in v)


def all_nonneg(v):
    return all(x >= 0 for x in v)


OPTIONAL = object()  # default for an optional key without a value

SCHEMA: dict[str, dict[str, Key]] = {
    "meta": {
        "name": Key("str"),
        "source": Key("str"),
        "doi": Key("str", default=""),
        "date": Key("str", default=""),
        "decisions": Key("strs", default=[]),
    },
    "operating": {
        "input_body": Key("str"),
        "output_body": Key("str"),
        "input_power_W": Key("float", 1.0, check=nonneg, expect="a power >= 0"),
        "input_speed_rpm": Key("float", units.RPM, check=positive, expect="a positive speed"),
    },
    "solver": {
        "duration_s": Key("float", 1.0, OPTIONAL, positive, "a positive time"),
        "step_s": Key("float", 1.0, OPTIONAL, positive, "a positive time step"),
        "transient_s": Key("float", 1.0, OPTIONAL, nonneg, "a time >= 0"),
        "averaging_turns": Key("int", 1, 2, positive, "a whole number >= 1"),
        "record_every": Key("int", 1, 1, positive, "a whole number >= 1"),
    },
    "gear": {
        "name": Key("str"),
        "kind": Key("str", check=lambda v: v in GEAR_KINDS, expect=f"one of {', '.join(GEAR_KINDS)}"),
        "teeth": Key("int", 1, check=positive, expect="a positive tooth count"),
        "module_mm": Key("float", units.MM, check=positive, expect="a positive module"),
        "face_width_mm": Key("float", units.MM, check=positive, expect="a positive face width"),
        "pressure_angle_deg": Key(
            "float", units.DEG, check=lambda v: 0 < v < 45 * units.DEG, expect="between 0 and 45 degrees"
        ),
        "helix_angle_deg": Key("float", units.DEG, 0.0, lambda v: 0 <= v < 45 * units.DEG, "between 0 and 45 degrees"),
        "mass_kg": Key("float", 1.0, check=positive, expect="a positive mass"),
        "inertia_kg_m2": Key("float", 1.0, check=positive, expect="a positive moment of inertia"),
        "centre_mm": Key("vec3", units.MM),
        "axis": Key("str", check=lambda v: v in AXES, expect="one of x, y, z"),
        "lateral_dofs": Key(
            "strs",
            check=lambda v: len(v) == 2 and all(a in AXES for a in v) and v[0] != v[1],
            expect='two different world axes, e.g. ["x", "y"]',
        ),
        "eccentricity_um": Key("float", units.UM, 0.0, nonneg, "an error amplitude >= 0"),
        # angle of the eccentricity at t = 0 from e1 of the gear's frame (its first lateral axis, or the second where
        # the first is its axis), counted in its sense of rotation (fgmbs.physics.errors)
        "eccentricity_phase_deg": Key("float", units.DEG, 0.0),
        "installation_um": Key("float", units.UM, 0.0, nonneg, "an error amplitude >= 0"),
        "installation_phase_deg": Key("float", units.DEG, 0.0),
        "youngs_modulus_GPa": Key("float", units.GPA, 206.0 * units.GPA, positive, "a positive Young's modulus"),
        "poisson_ratio": Key("float", 1.0, 0.3, lambda v: 0 <= v < 0.5, "a Poisson ratio between 0 and 0.5"),
        "inner_radius_mm": Key("float", units.MM, OPTIONAL, positive, "a positive radius"),
    },
    "rotor": {
        "name": Key("str"),
        "inertia_kg_m2": Key("float", 1.0, check=positive, expect="a positive moment of inertia"),
    },
    "mesh": {
        "name": Key("str"),
        "driver": Key("str"),
        "driven": Key("str"),
        "backlash_um": Key("float", units.UM, check=nonneg, expect="a half backlash >= 0"),
        "damping_N_s_per_m": Key("float", 1.0, check=nonneg, expect="a damping >= 0"),
        "stiffness": Key("table"),
        "stiffness_phase_cycles": Key("float", 1.0, OPTIONAL),  # absent: derived from the layout (mesh_phasing)
    },
    "stiffness": {
        "kind": Key(
            "str",
            check=lambda v: v in STIFFNESS_KINDS,
            expect=f"one of {', '.join(STIFFNESS_KINDS)}",
        ),
        "value_N_per_mm": Key("float", units.N_PER_MM, OPTIONAL, positive, "a positive stiffness"),
        "min_N_per_mm": Key("float", units.N_PER_MM, OPTIONAL, positive, "a positive stiffness"),
        "max_N_per_mm": Key("float", units.N_PER_MM, OPTIONAL, positive, "a positive stiffness"),
        "mean_N_per_mm": Key("float", units.N_PER_MM, OPTIONAL, positive, "a positive stiffness"),
        "edge_fraction": Key("float", 1.0, 0.05, lambda v: 0 < v < 0.5, "a fraction of the cycle between 0 and 0.5"),
        "samples": Key("int", 1, 64, lambda v: v >= 4, "at least 4 samples"),
        "slices": Key("int", 1, 20, lambda v: v >= 2, "at least 2 slices across the face width"),
        "tip_relief_um": Key("float", units.UM, 0.0, nonneg, "a tip relief >= 0"),
        "tip_relief_length_mm": Key("float", units.MM, 0.0, nonneg, "a relief length >= 0"),
        "values_N_per_mm": Key("floats", units.N_PER_MM, OPTIONAL, all_positive, "a list of positive stiffnesses"),
        "source": Key("str", default=""),
    },
    "bearing": {
        "gear": Key("str"),
        "stiffness_N_per_m": Key("vec2", 1.0, check=all_positive, expect="two positive stiffnesses"),
        "damping_N_s_per_m": Key("vec2", 1.0, check=all_nonneg, expect="two dampings >= 0"),
        "clearance_um": Key("float", units.UM, check=nonneg, expect="a clearance >= 0"),
    },
    "spline": {
        "gear": Key("str"),
        "stiffness_N_per_m": Key("float", 1.0, check=positive, expect="a positive bending stiffness"),
        "damping_N_s_per_m": Key("vec2", 1.0, check=all_nonneg, expect="two dampings >= 0"),
        "clearance_um": Key("float", units.UM, check=nonneg, expect="a floating range S2 >= 0"),
        "friction_coefficient": Key("float", 1.0, check=nonneg, expect="a friction coefficient >= 0"),
        "spline_radius_mm": Key("float", units.MM, check=positive, expect="a positive radius"),
        "friction_damping_N_s_per_m": Key("float", 1.0, check=nonneg, expect="a damping >= 0"),
        "transition_um": Key("float", units.UM, check=positive, expect="a positive width of the stop's ramp"),
    },
    "shaft": {
        "name": Key("str"),
        "a": Key("str"),
        "b": Key("str"),
        "stiffness_Nm_per_rad": Key("float", 1.0, check=positive, expect="a positive torsional stiffness"),
        "damping_Nm_s_per_rad": Key("float", 1.0, check=nonneg, expect="a damping >= 0"),
    },
    "load_sharing": {
        "name": Key("str"),
        "pairs": Key("strs"),
        "sub_groups": Key("strss", default=[]),
    },
}
TOP_LEVEL = {"meta", "calibration", "operating", "solver", "knobs", "paper", *LIST_TABLES}


class _Reader:
    """Reads one model file and phrases every problem as one sentence."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, where: str, message: str) -> None:
        raise ModelError(f"{self.path}: {where}: {message}")

    def table(self, raw: Any, schema_name: str, where: str) -> dict[str, Any]:
        """Check one table against its schema; return {SI name: SI value}."""
        schema = SCHEMA[schema_name]
        if not isinstance(raw, dict):
            self.fail(where, f"expected a table, got {type(raw).__name__}")
        unknown = sorted(set(raw) - set(schema))
        if unknown:
            self.fail(
                f"{where} key '{unknown[0]}'", f"unknown key; the keys of [{schema_name}] are: {', '.join(schema)}"
            )
        out = {}
        for key, spec in schema.items():
            name = _si_name(key)
            if key not in raw:
                if spec.default is None:
                    self.fail(f"{where} key '{key}'", "missing; it is required")
                out[name] = None if spec.default is OPTIONAL else spec.default
                continue
            out[name] = self.value(raw[key], spec, f"{where} key '{key}'")
        return out

    def value(self, v: Any, spec: Key, where: str) -> Any:
        kind = spec.kind
        is_num = lambda x: isinstance(x, (int, float)) and not isinstance(x, bool)
        if kind == "float":
            if not is_num(v) or not math.isfinite(v):
                self.fail(where, f"expected a number, got {v!r}")
            v = float(v) * spec.factor
        elif kind == "int":
            if not isinstance(v, int) or isinstance(v, bool):
                self.fail(where, f"expected a whole number, got {v!r}")
        elif kind == "str":
            if not isinstance(v, str):
                self.fail(where, f"expected a text string, got {v!r}")
        elif kind in ("vec2", "vec3", "floats"):
            n = {"vec2": 2, "vec3": 3}.get(kind)
            if not isinstance(v, list) or (n and len(v) != n) or not v or not all(is_num(x) for x in v):
                self.fail(where, f"expected a list of {n or 'one or more'} numbers, got {v!r}")
            v = [float(x) * spec.factor for x in v]
        elif kind == "strs":
            if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
                self.fail(where, f"expected a list of text strings, got {v!r}")
        elif kind == "strss":
            if not isinstance(v, list) or not all(
                isinstance(g, list) and all(isinstance(x, str) for x in g) for g in v
            ):
                self.fail(where, f"expected a list of lists of text strings, got {v!r}")
        elif kind == "table" and not isinstance(v, dict):
            self.fail(where, f"expected a table, got {v!r}")
        if spec.check is not None and not spec.check(v):
            shown = v if kind not in ("float", "vec2", "vec3", "floats") else _shown(v, spec.factor)
            self.fail(where, f"expected {spec.expect}, got {shown}")
        return v


def _si_name(key: str) -> str:
    """Model-file key without its unit suffix: `backlash_um` -> `backlash`."""
    for suffix in (
        "_N_per_mm",
        "_N_per_m",
        "_N_s_per_m",
        "_Nm_per_rad",
        "_Nm_s_per_rad",
        "_mm_per_s",
        "_kg_m2",
        "_kg",
        "_mm",
        "_um",
        "_deg",
        "_rpm",
        "_GPa",
        "_W",
        "_s",
        "_cycles",
    ):
        if key.endswith(suffix):
            return key[: -len(suffix)]
    return key


def _shown(v, factor):
    if isinstance(v, list):
        return [x / factor for x in v]
    return v / factor


# ---------------------------------------------------------------- overrides


def parse_value(text: str) -> Any:
    """A command-line value as TOML would read it (number, list, string)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _locate(raw: dict, dotted: str, source: str) -> tuple[dict, str]:
    """The table that holds a dotted key (`gear.O1.mass_kg`, `operating.input_power_W`,
    `mesh.12.stiffness.mean_N_per_mm`) and the key's last part."""
    parts = dotted.split(".")
    if parts[0] not in TOP_LEVEL:
        raise ModelError(
            f"{source}: key '{dotted}': unknown table '{parts[0]}'; expected one of {', '.join(sorted(TOP_LEVEL))}"
        )
    node: Any = raw.setdefault(parts[0], [] if parts[0] in LIST_TABLES else {})
    rest = parts[1:]
    if parts[0] in LIST_TABLES:
        if not rest:
            raise ModelError(f"{source}: key '{dotted}': name the item, e.g. '{parts[0]}.NAME.KEY'")
        ident = "gear" if parts[0] in ("bearing", "spline") else "name"
        matches = [item for item in node if str(item.get(ident)) == rest[0]]
        if not matches:
            names = ", ".join(str(item.get(ident)) for item in node)
            raise ModelError(
                f"{source}: key '{dotted}': no [[{parts[0]}]] with {ident} '{rest[0]}'; there are: {names}"
            )
        node, rest = matches[0], rest[1:]
    if not rest:
        raise ModelError(f"{source}: key '{dotted}': name a key inside the table")
    for part in rest[:-1]:
        node = node.setdefault(part, {})
    return node, rest[-1]


def apply_overrides(raw: dict, overrides: dict[str, Any], source: str) -> dict:
    """Apply named knobs (declared in the file's [knobs]) and dotted keys; the
    file content itself is never modified."""
    raw = copy.deepcopy(raw)
    base = copy.deepcopy(raw)
    knobs = raw.get("knobs", {})
    for name, value in overrides.items():
        if name in knobs:
            knob = knobs[name]
            for dotted in knob["keys"]:
                if knob.get("mode", "set") == "scale":
                    if not isinstance(value, (int, float)):
                        raise ModelError(f"{source}: knob '{name}': expected a number, got {value!r}")
                    table, key = _locate(base, dotted, source)
                    old = table.get(key)
                    scaled = [x * value for x in old] if isinstance(old, list) else old * value
                    target, key = _locate(raw, dotted, source)
                    target[key] = scaled
                else:
                    target, key = _locate(raw, dotted, source)
                    target[key] = value
        elif "." in name:
            target, key = _locate(raw, name, source)
            target[key] = value
        else:
            raise ModelError(
                f"{source}: '{name}' is neither a knob of this model ({', '.join(knobs) or 'none'}) "
                "nor a dotted model key such as gear.O1.mass_kg"
            )
    return raw


def check_override_names(path: str | Path, names: list[str]) -> None:
    """Raise ModelError unless every name is a knob of the model or a dotted key
    that addresses an existing item (the values are checked per case)."""
    raw = tomllib.loads(Path(path).read_text())
    for name in names:
        if name not in raw.get("knobs", {}):
            apply_overrides(raw, {name: 0.0}, str(path))


# ---------------------------------------------------------------- loading


def load_model(path: str | Path, overrides: dict[str, Any] | None = None) -> Transmission:
    """Read, override and validate a model file; raise ModelError with one
    sentence on the first problem found."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ModelError(
            f"{path}: cannot be read ({exc.strerror}); give the path of a model file such as models/fgdpsts.toml"
        ) from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"{path}: is not valid TOML ({exc})") from None
    raw = apply_overrides(raw, overrides or {}, str(path))
    content_hash = hashlib.sha256(json.dumps(raw, sort_keys=True, default=str).encode()).hexdigest()[:16]
    return _build(raw, path, content_hash)


def _build(raw: dict, path: Path, content_hash: str) -> Transmission:
    r = _Reader(path)
    unknown = sorted(set(raw) - TOP_LEVEL)
    if unknown:
        r.fail(f"table [{unknown[0]}]", f"unknown table; expected one of {', '.join(sorted(TOP_LEVEL))}")
    for table in ("meta", "operating"):
        if table not in raw:
            r.fail(f"table [{table}]", "missing; it is required")
    meta = r.table(raw["meta"], "meta", "[meta]")
    op = r.table(raw["operating"], "operating", "[operating]")
    solver = r.table(raw.get("solver", {}), "solver", "[solver]")

    def items(table):
        value = raw.get(table, [])
        if not isinstance(value, list):
            r.fail(f"[{table}]", f"expected an array of tables [[{table}]]")
        return value

    gears = {}
    for i, g in enumerate(items("gear")):
        d = r.table(g, "gear", f"[[gear]] #{i + 1} '{g.get('name', '?') if isinstance(g, dict) else '?'}'")
        # the SI names of the schema are the dataclass fields
        gears[d["name"]] = Gear(
            **{**d, "centre": np.array(d["centre"]), "axis": AXES[d["axis"]], "lateral_dofs": tuple(d["lateral_dofs"])}
        )
        if gears[d["name"]].kind == "spur" and d["helix_angle"] != 0:
            r.fail(
                f"[[gear]] '{d['name']}' key 'helix_angle_deg'", 'a spur gear has helix angle 0; use kind = "helical"'
            )
        if d["inner_radius"] is not None and d["kind"] != "face":
            r.fail(f"[[gear]] '{d['name']}' key 'inner_radius_mm'", "only a face gear has an inner radius")
        if d["axis"] in d["lateral_dofs"] and d["kind"] != "face":
            r.fail(
                f"[[gear]] '{d['name']}' key 'lateral_dofs'",
                "a cylindrical gear moves laterally across its axis; name the two world axes perpendicular to 'axis'",
            )
    rotors = {}
    for i, g in enumerate(items("rotor")):
        d = r.table(g, "rotor", f"[[rotor]] #{i + 1}")
        rotors[d["name"]] = Rotor(d["name"], d["inertia"])
    names = list(gears) + list(rotors)
    duplicates = {n for n in names if names.count(n) > 1}
    if duplicates:
        r.fail("[[gear]]/[[rotor]] key 'name'", f"body name '{min(duplicates)}' is used twice; names must be unique")

    def body(name, where, allowed=None):
        pool = allowed if allowed is not None else names
        if name not in pool:
            r.fail(
                where,
                f"names '{name}', which is not a {'gear' if allowed is not None else 'body'} of this model; "
                f"expected one of {', '.join(pool)}",
            )
        return name

    meshes = {}
    for i, m in enumerate(items("mesh")):
        where = f"[[mesh]] '{m.get('name', i + 1) if isinstance(m, dict) else i + 1}'"
        d = r.table(m, "mesh", where)
        body(d["driver"], f"{where} key 'driver'", list(gears))
        body(d["driven"], f"{where} key 'driven'", list(gears))
        if d["name"] in meshes:
            r.fail(f"{where} key 'name'", "is used twice; mesh names must be unique")
        meshes[d["name"]] = Mesh(
            d["name"],
            d["driver"],
            d["driven"],
            d["backlash"],
            _stiffness(r, d["stiffness"], f"{where} table 'stiffness'"),
            d["damping"],
            d["stiffness_phase"],
        )
    bearings, splines = [], []
    for i, raw_item in enumerate(items("bearing")):
        d = r.table(raw_item, "bearing", f"[[bearing]] #{i + 1}")
        body(d["gear"], f"[[bearing]] #{i + 1} key 'gear'", list(gears))
        bearings.append(Bearing(**{**d, "stiffness": tuple(d["stiffness"]), "damping": tuple(d["damping"])}))
    for i, raw_item in enumerate(items("spline")):
        d = r.table(raw_item, "spline", f"[[spline]] #{i + 1}")
        body(d["gear"], f"[[spline]] #{i + 1} key 'gear'", list(gears))
        splines.append(Spline(**{**d, "damping": tuple(d["damping"])}))
    shafts = tuple(
        Shaft(
            d["name"],
            body(d["a"], f"[[shaft]] '{d['name']}' key 'a'"),
            body(d["b"], f"[[shaft]] '{d['name']}' key 'b'"),
            d["stiffness"],
            d["damping"],
        )
        for d in (r.table(s, "shaft", f"[[shaft]] #{i + 1}") for i, s in enumerate(items("shaft")))
    )
    operating = Operating(
        body(op["input_body"], "[operating] key 'input_body'"),
        body(op["output_body"], "[operating] key 'output_body'"),
        op["input_power"],
        op["input_speed"],
    )
    groups = []
    for i, g in enumerate(items("load_sharing")):
        d = r.table(g, "load_sharing", f"[[load_sharing]] #{i + 1}")
        for pair in d["pairs"] + [p for sub in d["sub_groups"] for p in sub]:
            if pair not in meshes:
                r.fail(f"[[load_sharing]] '{d['name']}' key 'pairs'", f"names mesh '{pair}', which does not exist")
        groups.append(LoadSharingGroup(d["name"], tuple(d["pairs"]), tuple(tuple(s) for s in d["sub_groups"])))
    _check_knobs(r, raw.get("knobs", {}))

    t = Transmission(
        name=meta["name"],
        source=str(path),
        content_hash=content_hash,
        gears=gears,
        rotors=rotors,
        meshes=meshes,
        bearings=tuple(bearings),
        splines=tuple(splines),
        shafts=shafts,
        operating=operating,
        solver=SolverSettings(**solver),
        load_sharing=tuple(groups),
        meta=meta,
        paper_reference=raw.get("paper", {}),
    )
    _check_topology(r, t)
    return _resolve_ltca(r, t)


def _stiffness(r: _Reader, raw: dict, where: str) -> StiffnessCurve | LtcaSettings:
    """The curve of a stiffness table, or the settings of an LTCA that needs the
    whole transmission (`_resolve_ltca`)."""
    d = r.table(raw, "stiffness", where)
    if d["kind"] == "ltca":
        if d["tip_relief"] > 0 and d["tip_relief_length"] <= 0:
            r.fail(where, "a tip relief needs its length along the line of action, tip_relief_length_mm > 0")
        return LtcaSettings(d["samples"], d["slices"], d["tip_relief"], d["tip_relief_length"])
    need = {"constant": ("value",), "rectangular": ("min", "max", "mean"), "table": ("values",)}[d["kind"]]
    for key in need:
        if d[key] is None:
            r.fail(where, f"kind = \"{d['kind']}\" needs the key '{key}_N_per_mm'")
    if d["kind"] == "constant":
        return StiffnessCurve(np.array([d["value"]]), d["source"] or "constant")
    if d["kind"] == "table":
        return StiffnessCurve(np.array(d["values"]), d["source"] or "table")
    if not d["min"] <= d["mean"] <= d["max"]:
        r.fail(
            where,
            f"expected min_N_per_mm <= mean_N_per_mm <= max_N_per_mm, got "
            f"{d['min'] / 1e3:g} <= {d['mean'] / 1e3:g} <= {d['max'] / 1e3:g}",
        )
    values = rectangular_curve(d["min"], d["max"], d["mean"], d["samples"], d["edge_fraction"])
    return StiffnessCurve(values, d["source"] or "rectangular")


def _resolve_ltca(r: _Reader, t: Transmission) -> Transmission:
    """Replace every LTCA request by the curve computed at the mesh's nominal load."""
    from fgmbs.model import ltca_cache
    from fgmbs.physics.kinematics import kinematics

    requests = {n: m.stiffness for n, m in t.meshes.items() if isinstance(m.stiffness, LtcaSettings)}
    if not requests:
        return t
    kin = kinematics(t)
    meshes = dict(t.meshes)
    for name, settings in requests.items():
        m = t.meshes[name]
        try:
            result = ltca_cache.pair_stiffness(t.gears[m.driver], t.gears[m.driven], kin.nominal_force[name], settings)
        except ValueError as exc:
            r.fail(f"[[mesh]] '{name}' table 'stiffness'", f"the LTCA cannot be made: {exc}")
        curve = StiffnessCurve(result.stiffness, f"LTCA ({len(result.stiffness)} positions)", result)
        meshes[name] = replace(m, stiffness=curve)
    return replace(t, meshes=meshes)


def _check_knobs(r: _Reader, knobs: Any) -> None:
    if not isinstance(knobs, dict):
        r.fail("[knobs]", "expected a table of knobs")
    for name, knob in knobs.items():
        if (
            not isinstance(knob, dict)
            or not isinstance(knob.get("keys"), list)
            or knob.get("mode", "set") not in ("set", "scale")
        ):
            r.fail(f"[knobs.{name}]", 'expected keys = [dotted model keys] and mode = "set" or "scale"')


def _check_topology(r: _Reader, t: Transmission) -> None:
    """Centre distances against pitch radii, one lateral support per gear, and
    every body connected to the input through meshes and shafts."""
    from fgmbs.physics.kinematics import check_mesh_geometry

    for mesh in t.meshes.values():
        problem = check_mesh_geometry(t.gears[mesh.driver], t.gears[mesh.driven], CENTRE_TOLERANCE)
        if problem:
            r.fail(f"[[mesh]] '{mesh.name}'", problem)
    supported = [b.gear for b in t.bearings] + [s.gear for s in t.splines]
    for gear in t.gears:
        n = supported.count(gear)
        if n != 1:
            r.fail(
                f"[[gear]] '{gear}'",
                f"has {n} lateral supports; give it exactly one [[bearing]] or [[spline]] "
                "(a gear with no path to ground cannot carry load)",
            )
    links = [(m.driver, m.driven) for m in t.meshes.values()] + [(s.a, s.b) for s in t.shafts]
    reached, frontier = {t.operating.input_body}, [t.operating.input_body]
    while frontier:
        node = frontier.pop()
        for a, b in links:
            for x, y in ((a, b), (b, a)):
                if x == node and y not in reached:
                    reached.add(y)
                    frontier.append(y)
    for name in t.bodies:
        if name not in reached:
            r.fail(
                f"body '{name}'",
                f"is not connected to the input body '{t.operating.input_body}' by any mesh or "
                "shaft; connect it or remove it",
            )
    for s in t.shafts:
        axes = [t.gears[n].axis for n in (s.a, s.b) if n in t.gears]
        if len(axes) == 2 and abs(abs(axes[0] @ axes[1]) - 1) > 1e-9:
            r.fail(f"[[shaft]] '{s.name}'", f"joins '{s.a}' and '{s.b}', whose axes are not parallel")
