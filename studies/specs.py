"""Declarative study specs: which scene, which parameters vary, what is measured.

A spec is a TOML file under `studies/specs/<study>/NAME.toml` (or any path, or
a Python dict with the same keys). It names only scene parameters, so the
studies stay generic over scenes: what a scene offers comes from
`sph list --json`, what a run measured from its summary.json. Formulations
are never listed here: a spec that names none runs every formulation the
built `sph` registers.

Convergence spec (also read by work-precision)::

    scene = "hydrostatic"
    metric = "pressure_error_l2"        # key of summary.json "metrics"
    resolution_key = "resolution"       # the scene parameter that sets dx
    ladder = [10, 14, 20, 28]           # its values, at least 4
    spacing = "dx"                      # abscissa of the fit: summary "dx" or "h"
    targets = [1e-2]                    # optional: errors for "fastest to reach E"
    [axes]                              # one configuration per combination;
    kernel = ["wendland_c2"]            #   formulation: every registered one unless given
    [set]                               # fixed for every case
    t_end = 1.0

Stability spec::

    scene = "rising_bubble"
    formulations = ["monaghan"]         # optional; default every registered formulation
    [set]
    t_end = 5.0
    [scaled.sound_speed_factor]         # an axis in units of a reference value:
    key = "sound_speed_heavy"           #   key = factor * scale, scale evaluated on
    scale = "sound_speed_heavy / 10"    #   the case's resolved scene without the axis
    [[sweeps]]
    name = "density_ratio"
    axes = { density_ratio = [0.5, 0.1, 1e-2, 1e-3, 1e-4] }   # one or two axes
    set = { t_end = 2.0 }               # optional, per sweep

Sweep spec (every other study: hydrostatic, rising-bubble, ...)::

    scene = "static_drop"
    analysis = "drop"                   # which tables and figures the study makes
    formulations = ["monaghan"]         # optional; default every registered formulation
    [set]                               # every case
    t_end = 5.0
    [[groups]]                          # cases: each group's axes combined, times the formulations
    axes = { resolution = [10, 20], density_ratio = [0.5, 0.1] }   # first axis varies slowest
    set = { background_pressure = 10.0 }                           # optional, this group only
    [[groups]]
    points = [{ resolution = 10, density_ratio = 0.8 }]            # or explicit points
    formulations = ["monaghan"]                                    # optional, this group only

A top-level `[axes]` table is a spec with one group.

Every fault of a spec is a SpecError whose message is one line naming the
spec's file, the key and what was expected.
"""

from __future__ import annotations

import ast
import itertools
import math
import operator
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .errors import InputError
from .runner import Case

SPEC_DIR = Path(__file__).resolve().parent / "specs"

# Bounds that keep a mistyped spec from exhausting the machine before `sph` sees it.
MAX_SPEC_BYTES = 1_000_000
MAX_AXIS_VALUES = 1000
MAX_CASES = 10_000
MAX_EXPRESSION = 500


class SpecError(InputError, ValueError):
    """A spec that cannot describe a study (unknown key, wrong type, unknown parameter)."""


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _where(name: str, source: str) -> str:
    return f"spec '{name}' ({source})"


# --- checking values ---------------------------------------------------------------------------

def _finite(value) -> bool:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:  # an integer beyond any float
        return False


def _scalar(value) -> bool:
    """A value `sph run --set` can take: a string, number, boolean or a list of those."""
    if isinstance(value, list):
        return len(value) <= MAX_AXIS_VALUES and all(_scalar(v) and not isinstance(v, list)
                                                     for v in value)
    return isinstance(value, (str, int, float, bool))


#: (what is expected, test) for each kind of value a spec key may hold.
STRING = ("a string", lambda v: isinstance(v, str))
TABLE = ("a table", lambda v: isinstance(v, dict))
LIST = ("a list", lambda v: isinstance(v, list))
SCALE = ("an arithmetic expression (a string) or a finite number",
         lambda v: isinstance(v, str) or _finite(v))
NAMES = ("a non-empty list of distinct names", lambda v: isinstance(v, list) and bool(v)
         and all(isinstance(x, str) and x for x in v) and len(set(v)) == len(v))
POSITIVE_NUMBERS = ("a list of finite positive numbers", lambda v: isinstance(v, list)
                    and all(_finite(x) and x > 0 for x in v))
LADDER = ("a list of at least 4 distinct finite numbers", lambda v: isinstance(v, list)
          and len(v) >= 4 and all(_finite(x) for x in v) and len(set(v)) == len(v))


def _take(data, where: str, required: dict, optional: dict) -> dict:
    """Checks the keys and values of one table of a spec; returns the values present."""
    if not isinstance(data, dict):
        raise SpecError(f"{where}: expected a table, got {_short(data)}")
    unknown = sorted(set(data) - set(required) - set(optional))
    if unknown:
        raise SpecError(f"{where}: unknown key{'s' if len(unknown) > 1 else ''} "
                        f"{', '.join(unknown)}; expected {', '.join([*required, *optional])}")
    for key in required:
        if key not in data:
            raise SpecError(f"{where}: missing key '{key}'")
    out = {}
    for key, (expected, test) in {**required, **optional}.items():
        if key in data:
            if not test(data[key]):
                raise SpecError(f"{where}: '{key}' must be {expected}, got {_short(data[key])}")
            out[key] = data[key]
    return out


def flatten(table: dict, prefix: str = "") -> dict:
    """TOML tables to dotted keys, as `sph run --set` takes them."""
    flat = {}
    for key, value in table.items():
        if isinstance(value, dict):
            flat.update(flatten(value, f"{prefix}{key}."))
        else:
            flat[prefix + key] = value
    return flat


def _sets(table: dict, where: str) -> dict:
    sets = flatten(table)
    for key, value in sets.items():
        if not _scalar(value):
            raise SpecError(f"{where}: '{key}' must be a string, number, boolean or a list of "
                            f"those, got {_short(value)}")
    return sets


def _axes(table: dict, where: str) -> dict:
    axes = flatten(table)
    for key, values in axes.items():
        if not isinstance(values, list) or not values or len(values) > MAX_AXIS_VALUES:
            raise SpecError(f"{where}: axis '{key}' must be a list of 1 to {MAX_AXIS_VALUES} "
                            f"values, got {_short(values)}")
        for value in values:
            if not _scalar(value):
                raise SpecError(f"{where}: axis '{key}': values must be strings, numbers, "
                                f"booleans or lists of those, got {_short(value)}")
    return axes


def _count(axes: dict) -> int:
    return math.prod(len(v) for v in axes.values())


def _check_size(count: int, where: str) -> None:
    if count > MAX_CASES:
        raise SpecError(f"{where}: {count} cases; expected at most {MAX_CASES} (split the spec)")


def _check_formulations(named, registered: list[str], where: str) -> None:
    unknown = [f for f in named if f not in registered]
    if unknown:
        raise SpecError(f"{where}: formulation {', '.join(map(repr, unknown))} is not registered "
                        f"in this sph; registered: {', '.join(registered) or 'none'}")


def _check_keys(spec, scene, keys) -> None:
    unknown = sorted({k for k in keys if not scene.has(k)})
    if unknown:
        raise SpecError(f"{spec.where}: {', '.join(unknown)} "
                        f"{'is not a parameter' if len(unknown) == 1 else 'are not parameters'}"
                        f" of scene '{scene.name}' (see `sph list {scene.name}`)")


# --- the three kinds of spec -------------------------------------------------------------------

@dataclass
class ConvergenceSpec:
    name: str
    scene: str
    metric: str
    resolution_key: str
    ladder: list
    axes: dict = field(default_factory=dict)  # parameter -> list of values
    sets: dict = field(default_factory=dict)  # parameter -> value, fixed for every case
    spacing: str = "dx"
    targets: list = field(default_factory=list)
    description: str = ""
    source: str = "inline"

    @property
    def where(self) -> str:
        return _where(self.name, self.source)

    def check_against(self, scene) -> None:
        _check_keys(self, scene, [self.resolution_key, *self.axes, *self.sets])

    def resolve_formulations(self, registered: list[str]) -> None:
        """Varies every registered formulation unless the spec fixes or lists them."""
        if "formulation" in self.axes:
            _check_formulations(self.axes["formulation"], registered, self.where)
        elif "formulation" not in self.sets:
            self.axes = {"formulation": list(registered), **self.axes}
        _check_size(_count(self.axes) * len(self.ladder), self.where)


@dataclass
class Scaled:
    """An axis measured in units of a reference value of the case's scene."""

    key: str  # the scene parameter that is set
    scale: str | float  # expression over the resolved scene's numbers, or a number
    meaning: str = ""


@dataclass
class Sweep:
    name: str
    axes: dict  # axis -> values; an axis is a scene parameter or a `scaled` name
    sets: dict = field(default_factory=dict)
    description: str = ""


@dataclass
class StabilitySpec:
    name: str
    scene: str
    sweeps: list
    formulations: list | None = None  # None: every registered formulation
    sets: dict = field(default_factory=dict)
    scaled: dict = field(default_factory=dict)  # axis name -> Scaled
    description: str = ""
    source: str = "inline"

    @property
    def where(self) -> str:
        return _where(self.name, self.source)

    def check_against(self, scene) -> None:
        keys = [*self.sets, *(s.key for s in self.scaled.values())]
        for sweep in self.sweeps:
            keys += [*sweep.sets, *(a for a in sweep.axes if a not in self.scaled)]
        _check_keys(self, scene, keys)

    def resolve_formulations(self, registered: list[str]) -> None:
        if self.formulations is None:
            self.formulations = list(registered)
        _check_formulations(self.formulations, registered, self.where)
        _check_size(sum(_count(s.axes) for s in self.sweeps) * len(self.formulations), self.where)


@dataclass
class Group:
    """Cases of a sweep spec: the product of `axes`, or explicit `points`."""

    axes: dict = field(default_factory=dict)  # key -> values (empty for a points group)
    points: list = field(default_factory=list)  # [{key: value}] (empty for an axes group)
    sets: dict = field(default_factory=dict)
    formulations: list | None = None  # None: the spec's

    def keys(self) -> list[str]:
        if self.axes:
            return list(self.axes)
        return list(dict.fromkeys(k for p in self.points for k in p))

    def count(self) -> int:
        """How many combinations, without making them (a spec may ask for millions)."""
        return _count(self.axes) if self.axes else len(self.points)

    def combinations(self) -> list[dict]:
        if self.axes:
            return [dict(zip(self.axes, v)) for v in itertools.product(*self.axes.values())]
        return [dict(p) for p in self.points]


@dataclass
class SweepSpec:
    name: str
    scene: str
    groups: list
    analysis: str | None = None
    formulations: list | None = None  # None: every registered formulation
    sets: dict = field(default_factory=dict)
    description: str = ""
    source: str = "inline"

    @property
    def where(self) -> str:
        return _where(self.name, self.source)

    def axis_keys(self) -> list[str]:
        """The keys that vary, in the order of the groups: the label columns after formulation."""
        return list(dict.fromkeys(k for g in self.groups for k in g.keys()))

    def check_against(self, scene) -> None:
        keys = [*self.sets, *self.axis_keys(), *(k for g in self.groups for k in g.sets)]
        _check_keys(self, scene, keys)

    def resolve_formulations(self, registered: list[str]) -> None:
        if "formulation" in self.sets:
            self.formulations = [self.sets.pop("formulation")]
        if self.formulations is None:
            self.formulations = list(registered)
        for group in self.groups:
            if group.formulations is None:
                group.formulations = list(self.formulations)
            _check_formulations(group.formulations, registered, self.where)
        _check_formulations(self.formulations, registered, self.where)
        _check_size(sum(g.count() * len(g.formulations) for g in self.groups), self.where)

    def select_formulations(self, names: list[str]) -> None:
        """Only these formulations (`--formulations`): groups that list their own keep those named."""
        self.formulations = list(names)
        for group in self.groups:
            group.formulations = [f for f in (group.formulations or names) if f in names]

    def override_axes(self, overrides: dict) -> None:
        """New values for axes (`--axis key=v1,v2`), in every group that varies that key."""
        for key, values in overrides.items():
            varied = [g for g in self.groups if key in g.axes]
            pinned = [k for k, g in enumerate(self.groups) if g.points and key in g.keys()]
            if pinned:
                raise SpecError(f"--axis {key}: {self.where} fixes {key} per point in group "
                                f"{pinned[0] + 1}; edit the spec")
            if not varied:
                raise SpecError(f"--axis {key}: not an axis of {self.where}; its axes: "
                                f"{', '.join(self.axis_keys()) or 'none'}")
            for group in varied:
                group.axes[key] = list(values)
        _check_size(sum(g.count() * len(g.formulations or [None]) for g in self.groups),
                    self.where)

    def cases(self, user_sets: dict) -> list[Case]:
        """Every case, formulation varying fastest; a --set cannot override a varied key."""
        clash = sorted(set(user_sets) & {"formulation", *self.axis_keys()})
        if clash:
            raise SpecError(f"--set {', '.join(clash)}: varied by {self.where}; use --axis "
                            f"(or --formulations) instead")
        cases = []
        for group in self.groups:
            for point in group.combinations():
                for f in group.formulations:
                    sets = {**self.sets, **group.sets, **user_sets, **point, "formulation": f}
                    cases.append(Case(self.scene, sets, label={"formulation": f, **point}))
        return cases


# --- parsing -----------------------------------------------------------------------------------

def convergence_spec(data: dict, name: str, source: str = "inline") -> ConvergenceSpec:
    where = _where(name, source)
    v = _take(data, where, {"scene": STRING, "metric": STRING, "resolution_key": STRING,
                            "ladder": LIST},
              {"axes": TABLE, "set": TABLE, "spacing": STRING, "targets": POSITIVE_NUMBERS,
               "description": STRING})
    if len(v["ladder"]) < 4:
        raise SpecError(f"{where}: 'ladder' needs at least 4 levels, got {_short(v['ladder'])}")
    if not LADDER[1](v["ladder"]):
        raise SpecError(f"{where}: 'ladder' must be {LADDER[0]}, got {_short(v['ladder'])}")
    if v.get("spacing", "dx") not in ("dx", "h"):
        raise SpecError(f"{where}: 'spacing' must be 'dx' or 'h', got {_short(v['spacing'])}")
    axes = _axes(v.get("axes", {}), where)
    if "formulation" in axes and not NAMES[1](axes["formulation"]):
        raise SpecError(f"{where}: axis 'formulation' must be {NAMES[0]}")
    _check_size(_count(axes) * len(v["ladder"]), where)
    return ConvergenceSpec(name=name, scene=v["scene"], metric=v["metric"],
                           resolution_key=v["resolution_key"], ladder=list(v["ladder"]),
                           axes=axes, sets=_sets(v.get("set", {}), where),
                           spacing=v.get("spacing", "dx"),
                           targets=[float(t) for t in v.get("targets", [])],
                           description=v.get("description", ""), source=source)


def stability_spec(data: dict, name: str, source: str = "inline") -> StabilitySpec:
    where = _where(name, source)
    v = _take(data, where, {"scene": STRING, "sweeps": LIST},
              {"formulations": NAMES, "set": TABLE, "scaled": TABLE, "description": STRING})
    scaled = {}
    for axis, entry in v.get("scaled", {}).items():
        e = _take(entry, f"{where} scaled.{axis}", {"key": STRING, "scale": SCALE},
                  {"meaning": STRING})
        check_expression(e["scale"], f"{where} scaled.{axis}.scale")
        scaled[axis] = Scaled(e["key"], e["scale"], e.get("meaning", ""))
    if not v["sweeps"]:
        raise SpecError(f"{where}: 'sweeps' must hold at least one [[sweeps]] table")
    sweeps = []
    for k, entry in enumerate(v["sweeps"]):
        e = _take(entry, f"{where} sweeps[{k}]", {"name": STRING, "axes": TABLE},
                  {"set": TABLE, "description": STRING})
        axes = _axes(e["axes"], f"{where} sweep '{e['name']}'")
        if not 1 <= len(axes) <= 2:
            raise SpecError(f"{where} sweep '{e['name']}': one or two axes, got {list(axes)}")
        sweeps.append(Sweep(e["name"], axes, _sets(e.get("set", {}), where),
                            e.get("description", "")))
    for sweep in sweeps:
        for axis in sweep.axes:
            if axis in scaled and not all(_finite(x) and x >= 0 for x in sweep.axes[axis]):
                raise SpecError(f"{where} sweep '{sweep.name}': axis '{axis}' (a factor of "
                                f"scaled.{axis}.scale) must hold finite numbers >= 0, got "
                                f"{_short(sweep.axes[axis])}")
    names = [s.name for s in sweeps]
    if len(set(names)) != len(names):
        raise SpecError(f"{where}: sweep names must be distinct, got {names}")
    _check_size(sum(_count(s.axes) for s in sweeps), where)
    return StabilitySpec(name=name, scene=v["scene"], sweeps=sweeps,
                         formulations=v.get("formulations"),
                         sets=_sets(v.get("set", {}), where), scaled=scaled,
                         description=v.get("description", ""), source=source)


def sweep_spec(data: dict, name: str, source: str = "inline") -> SweepSpec:
    where = _where(name, source)
    v = _take(data, where, {"scene": STRING},
              {"analysis": STRING, "description": STRING, "formulations": NAMES, "set": TABLE,
               "axes": TABLE, "groups": LIST})
    if ("axes" in v) == ("groups" in v):
        raise SpecError(f"{where}: expected either an [axes] table or [[groups]] tables")
    entries = [{"axes": v["axes"]}] if "axes" in v else v["groups"]
    if not entries:
        raise SpecError(f"{where}: 'groups' must hold at least one [[groups]] table")
    groups = []
    for k, entry in enumerate(entries):
        at = f"{where} groups[{k}]"
        e = _take(entry, at, {}, {"axes": TABLE, "points": LIST, "set": TABLE,
                                  "formulations": NAMES})
        if ("axes" in e) == ("points" in e):
            raise SpecError(f"{at}: expected either 'axes' or 'points'")
        group = Group(sets=_sets(e.get("set", {}), at), formulations=e.get("formulations"))
        if "axes" in e:
            group.axes = _axes(e["axes"], at)
            if not group.axes:
                raise SpecError(f"{at}: 'axes' must name at least one axis")
        else:
            if not e["points"] or len(e["points"]) > MAX_CASES:
                raise SpecError(f"{at}: 'points' must be a list of 1 to {MAX_CASES} tables")
            for j, point in enumerate(e["points"]):
                if not isinstance(point, dict) or not point:
                    raise SpecError(f"{at}: points[{j}] must be a non-empty table, got "
                                    f"{_short(point)}")
                group.points.append(_sets(point, f"{at} points[{j}]"))
        if "formulation" in group.keys():
            raise SpecError(f"{at}: 'formulation' cannot be an axis; use 'formulations'")
        groups.append(group)
    sets = _sets(v.get("set", {}), where)
    if "formulation" in sets and "formulations" in v:
        raise SpecError(f"{where}: 'formulations' and set.formulation exclude each other")
    _check_size(sum(g.count() for g in groups), where)
    return SweepSpec(name=name, scene=v["scene"], groups=groups, analysis=v.get("analysis"),
                     formulations=v.get("formulations"), sets=sets,
                     description=v.get("description", ""), source=source)


PARSERS = {"convergence": convergence_spec, "stability": stability_spec}


def spec_names(study: str) -> list[str]:
    """The ready specs of a study (the stems of studies/specs/<study>/*.toml)."""
    return sorted(p.stem for p in (SPEC_DIR / study).glob("*.toml"))


def load_spec(study: str, source) -> ConvergenceSpec | StabilitySpec | SweepSpec:
    """A spec from a dict, a ready spec's name, or a path to a TOML file."""
    parse = PARSERS.get(study, sweep_spec)
    if isinstance(source, dict):
        data = dict(source)
        return parse(data, str(data.pop("name", "inline")), "inline")
    text = str(source)
    if "/" not in text and not text.endswith(".toml"):
        path = SPEC_DIR / study / f"{text}.toml"
        if not path.exists():
            raise SpecError(f"no {study} spec named '{text}'; ready specs: "
                            f"{', '.join(spec_names(study)) or 'none'} (or give a path to a .toml)")
    else:
        path = Path(text)
    return parse(read_toml(path), path.stem, _display_path(path))


def read_toml(path: Path) -> dict:
    """A spec file's table; every way it can fail is a one-line SpecError naming the file."""
    try:
        if not path.is_file():
            raise SpecError(f"spec {path}: {'not a regular file' if path.exists() else 'no such file'}")
        with open(path, "rb") as f:
            raw = f.read(MAX_SPEC_BYTES + 1)
    except OSError as e:
        raise SpecError(f"cannot read spec {path}: {e.strerror or e}") from None
    if len(raw) > MAX_SPEC_BYTES:
        raise SpecError(f"spec {path}: larger than {MAX_SPEC_BYTES} bytes; expected a small TOML file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SpecError(f"spec {path}: not UTF-8 text (byte {e.start}); expected a TOML file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError(f"spec {path}: TOML syntax error: {e}") from None
    except RecursionError:
        raise SpecError(f"spec {path}: nested too deeply; expected a small TOML file") from None


def _display_path(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(SPEC_DIR.parent.parent))
    except (ValueError, OSError):
        return str(path)


# --- `scale` expressions -----------------------------------------------------------------------
# A small, safe arithmetic language: numbers, the resolved scene's numeric
# parameters by name, + - * / **, sqrt, and pi.
_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos}
_FUNCTIONS = {"sqrt": math.sqrt}
_ALLOWED = "only numbers, parameter names, + - * / **, sqrt and pi are allowed"


def _parse_expression(expression: str) -> ast.Expression:
    if len(expression) > MAX_EXPRESSION:
        raise SpecError(f"scale: expected an expression of at most {MAX_EXPRESSION} characters, "
                        f"got {len(expression)}")
    try:
        tree = ast.parse(expression, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        raise SpecError(f"scale '{_clip(expression)}': not an arithmetic expression") from None
    for node in ast.walk(tree):
        if isinstance(node, (ast.Expression, ast.Name, ast.Load)) or type(node) in _BINARY \
                or type(node) in _UNARY or isinstance(node, (ast.BinOp, ast.UnaryOp)):
            continue
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
                and not isinstance(node.value, bool):
            continue
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id in _FUNCTIONS and len(node.args) == 1 and not node.keywords):
            continue
        raise SpecError(f"scale '{_clip(expression)}': {_ALLOWED}")
    return tree


def _clip(text: str) -> str:
    return text if len(text) <= 60 else text[:57] + "..."


def check_expression(expression, where: str) -> None:
    """At load time: the syntax, and the value of an expression that names no parameter."""
    try:
        if isinstance(expression, str):
            tree = _parse_expression(expression)
            if not any(isinstance(n, ast.Name) and n.id != "pi" and not _is_function(tree, n)
                       for n in ast.walk(tree)):
                evaluate(expression, {})
        else:
            evaluate(expression, {})
    except SpecError as e:
        raise SpecError(f"{where}: {e}") from None


def _is_function(tree, name: ast.Name) -> bool:
    return any(isinstance(n, ast.Call) and n.func is name for n in ast.walk(tree))


def evaluate(expression, names: dict[str, float]) -> float:
    """Evaluates a `scale` (a number or an expression over `names`): a finite positive number."""
    if isinstance(expression, (int, float)) and not isinstance(expression, bool):
        value = expression
    else:
        tree = _parse_expression(str(expression))

        def ev(node):
            if isinstance(node, ast.Expression):
                return ev(node.body)
            if isinstance(node, ast.Constant):
                return float(node.value)
            if isinstance(node, ast.Name):
                if node.id == "pi":
                    return math.pi
                if node.id not in names:
                    raise SpecError(f"scale '{_clip(str(expression))}': '{node.id}' is not a "
                                    f"number of the resolved scene; known: "
                                    f"{', '.join(sorted(names)) or 'none'}")
                return names[node.id]
            if isinstance(node, ast.BinOp):
                return _BINARY[type(node.op)](ev(node.left), ev(node.right))
            if isinstance(node, ast.UnaryOp):
                return _UNARY[type(node.op)](ev(node.operand))
            return _FUNCTIONS[node.func.id](ev(node.args[0]))

        try:
            value = ev(tree)
        except SpecError:
            raise
        except (ArithmeticError, ValueError, TypeError, RecursionError) as e:
            # 9**9**9**9 overflows, 1/0 divides by zero, sqrt(-1) leaves the reals, ...
            raise SpecError(f"scale '{_clip(str(expression))}': cannot be evaluated "
                            f"({type(e).__name__}: {e}); expected a finite positive number") from None
    try:
        number = float(value)
    except (TypeError, OverflowError):
        number = math.nan  # a complex number (a negative base to a fractional power), ...
    if not (math.isfinite(number) and number > 0):
        raise SpecError(f"scale '{_clip(str(expression))}': evaluates to {_short(value)}; "
                        f"expected a finite positive number")
    return number
