"""The result dicts agree with their TypedDicts (``bikedyn.results``): every method whose stub
return annotation names a TypedDict (or a list of them) is called on the benchmark bicycle
with small arguments, and the dict it returns has exactly the keys of its TypedDict (keys of a
``total=False`` class may be left out, but some call must return each), recursively through
nested TypedDicts and lists of them; the values have the declared types; and no method of the
stub still returns a bare ``dict[str, Any]``."""

import ast
import functools
import pathlib
import warnings

import numpy as np
import pytest

import bikedyn
from bikedyn import Bicycle, _bikedyn
from bikedyn.geometry import Design


def stub_path():
    """The stub the wheel installs beside the module, else the one in the source tree."""
    installed = pathlib.Path(bikedyn.__file__).parent / "_bikedyn.pyi"
    if installed.exists():
        return installed
    return pathlib.Path(__file__).resolve().parent.parent / "python" / "bikedyn" / "_bikedyn.pyi"


TREE = ast.parse(stub_path().read_text())
RESULTS = ast.parse(pathlib.Path(bikedyn.results.__file__).read_text())


class TypedDictSpec:
    """A TypedDict of the stub: each key's annotation, the keys every value has, the others."""

    def __init__(self, name):
        self.name = name
        self.annotations = {}
        self.required = set()
        self.optional = set()

    @property
    def keys(self):
        return self.required | self.optional


def typed_dicts(tree):
    """The stub's TypedDict classes by name, with the keys inherited from their bases."""
    classes = [node for node in tree.body if isinstance(node, ast.ClassDef)]
    found = {}
    pending = True
    while pending:
        pending = False
        for node in classes:
            if node.name in found:
                continue
            bases = [ast.unparse(b) for b in node.bases]
            if not bases or not all(b in ("TypedDict", "typing.TypedDict") or b in found for b in bases):
                continue
            spec = TypedDictSpec(node.name)
            for base in bases:
                if base in found:
                    spec.annotations.update(found[base].annotations)
                    spec.required |= found[base].required
                    spec.optional |= found[base].optional
            total = True
            for keyword in node.keywords:
                if keyword.arg == "total":
                    total = bool(ast.literal_eval(keyword.value))
            for item in node.body:
                if isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    key = item.target.id
                    spec.annotations[key] = item.annotation
                    (spec.required if total else spec.optional).add(key)
            found[node.name] = spec
            pending = True
    return found


def functions(tree):
    """Every ``def`` of the stub by qualified name (``Bicycle.sweep``, ``to_moore``)."""
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out[node.name] = node
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    out[f"{node.name}.{item.name}"] = item
    return out


TYPED_DICTS = typed_dicts(RESULTS)
FUNCTIONS = functions(TREE)


def names_in(annotation):
    """The bare names an annotation mentions (``list[FamilyEndDict]``: ``list``, ``FamilyEndDict``)."""
    return {n.id for n in ast.walk(annotation) if isinstance(n, ast.Name)}


def typed_methods():
    """The methods whose return annotation names a TypedDict of the stub."""
    return sorted(
        name
        for name, f in FUNCTIONS.items()
        if f.returns is not None and names_in(f.returns) & set(TYPED_DICTS)
    )


def untyped(annotation):
    """Whether an annotation holds a dict whose values are ``Any``, or a bare ``dict``."""
    for node in ast.walk(annotation):
        if isinstance(node, ast.Subscript) and ast.unparse(node.value) in ("dict", "Dict", "typing.Dict"):
            args = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
            if any(ast.unparse(a) in ("Any", "typing.Any") for a in args[1:]):
                return True
    subscripted = {id(n.value) for n in ast.walk(annotation) if isinstance(n, ast.Subscript)}
    return any(
        isinstance(n, ast.Name) and n.id in ("dict", "Dict") and id(n) not in subscripted
        for n in ast.walk(annotation)
    )


# ----------------------------------------------------------------------------------------
# The calls: small, fast arguments that still give every key (and every optional one).

BIKE = Bicycle.benchmark()
_A = np.linspace(0.0, 1.2, 40)
ARC = np.column_stack([15 * np.sin(_A), 15 * (1 - np.cos(_A))])  # as in the optimize_path example


@functools.lru_cache(maxsize=None)
def measured():
    """Browser's bench measurement file: a bicycle with an uncertainty."""
    path = (pathlib.Path(__file__).resolve().parents[3] / "tests" / "data" / "bicycleparameters"
            / "measured" / "raw" / "bicycles" / "Browser" / "RawData" / "BrowserMeasured.txt")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bikedyn.FileWarning)
        warnings.simplefilter("ignore", bikedyn.ParameterWarning)
        return Bicycle.from_file(path)


def orbit_run():
    """A run on the first periodic weave orbit, from its state for two and a half periods."""
    first = results("Bicycle.periodic_orbits")[0]["orbits"][0]
    s = first["state"]
    return BIKE.simulate(s["speed"], lean=s["lean"], steer=s["steer"], lean_rate=s["lean_rate"],
                         steer_rate=s["steer_rate"], duration=2.5 * first["period"],
                         contact_forces=False)


def seated():
    """Jason seated on Browser: a bicycle with a rider."""
    root = pathlib.Path(__file__).resolve().parents[3] / "tests" / "data" / "yeadon" / "riders"
    rider = bikedyn.Rider.from_yeadon(root / "JasonYeadonMeas.txt", root / "JasonBrowserYeadonCFG.txt")
    return measured().with_rider(rider)


def rider_lean():
    """BicycleParameters' Browser with Jason leaning."""
    return bikedyn.RiderLeanModel.from_file(
        pathlib.Path(__file__).resolve().parents[3] / "tests" / "data" / "bicycleparameters" / "yaml"
        / "mooreriderlean2012-browserjason.yml")


CALLS = {
    "Design.to_dict": lambda: [Design.road_bike().to_dict()],
    "Bicycle.rider": lambda: [seated().rider, BIKE.rider],
    "RiderLeanModel.critical_speeds": lambda: [
        rider_lean().critical_speeds(),
        rider_lean().critical_speeds(np.linspace(0.0, 10.0, 101)),
    ],
    "Bicycle.whole_bicycle": lambda: [BIKE.whole_bicycle(), Bicycle.preset("road-bike").whole_bicycle()],
    "Bicycle.critical_speeds": lambda: [
        BIKE.critical_speeds(),
        BIKE.critical_speeds(np.linspace(0.0, 10.0, 101)),
        measured().critical_speeds(np.linspace(0.0, 10.0, 101), uncertainty="first-order"),
        measured().critical_speeds(np.linspace(0.0, 10.0, 101), uncertainty="monte-carlo", samples=250),
    ],
    "Bicycle.covariance": lambda: [measured().covariance()],
    "Bicycle.budget": lambda: [measured().budget(np.linspace(0.0, 10.0, 101))],
    "Bicycle.monte_carlo": lambda: [measured().monte_carlo(np.linspace(0.0, 10.0, 101), samples=300)],
    "Bicycle.monte_carlo_merge": lambda: [
        measured().monte_carlo_merge(
            np.linspace(0.0, 10.0, 101),
            [measured().monte_carlo_part(np.linspace(0.0, 10.0, 101), samples=300, chunks=(0, 2))],
        )
    ],
    "Bicycle.accelerations": lambda: [
        BIKE.accelerations({"lean": 0.1, "rear_wheel_rate": -15.0}),
        BIKE.accelerations({"lean": 0.1, "rear_wheel_rate": -15.0}, torques=[0.0, 1.0, 2.0], method="kane"),
        BIKE.accelerations(BIKE.state(lean=0.1, steer=0.2), method="lagrange"),
    ],
    "Bicycle.linearize": lambda: [BIKE.linearize(5.0), BIKE.linearize(5.0, handlebar="reversed", method="kane")],
    "Bicycle.sweep": lambda: [
        BIKE.sweep({"c": [0.06, 0.08]}, speeds=[0.0, 5.0, 10.0]),
        BIKE.sweep({"c": [0.08], "w": [1.0, 1.1]}, speeds=[0.0, 5.0, 10.0]),
        Bicycle.preset("road-bike").sweep({"trail": [0.05, 0.06]}, speeds=[0.0, 5.0, 10.0]),
    ],
    "Bicycle.steady_turn": lambda: [
        BIKE.steady_turn(-2.2588798195, lean_guess=-0.3, steer_guess=-0.4),
        BIKE.steady_turn(zero_gravity=True, speed=2.0),
    ],
    "Bicycle.circular_families": lambda: BIKE.circular_families(max_step=0.05, min_points=10),
    "Bicycle.steer_torque_map": lambda: [BIKE.steer_torque_map([3.0, 5.0], [5.0, -10.0])],
    "Bicycle.basin": lambda: [BIKE.basin(5.0, {"lean_rate": [-0.5, 0.0, 0.5, 2.0]}, bisections=4)],
    "Bicycle.disturbance_tolerance": lambda: [BIKE.disturbance_tolerance([3.0, 5.0], max_value=2.0, bisections=4)],
    "Bicycle.optimize_lane_change": lambda: [
        BIKE.optimize_lane_change(nodes=40),
        BIKE.optimize_lane_change(nodes=40, objective="time"),  # with the drive torque
    ],
    "Bicycle.optimize_path": lambda: [
        BIKE.optimize_path(ARC, nodes=60),
        BIKE.optimize_path(ARC, nodes=60, objective="time"),  # with the drive torque
    ],
    "Bicycle.riding_support": lambda: [BIKE.riding_support(duration=2.0, speeds=[5.0])],
    "Bicycle.periodic_orbits": lambda: [
        BIKE.periodic_orbits(max_orbits=2),
        # 14 orbits by pseudo-arclength reach the branch's first cyclic fold (`points`).
        BIKE.periodic_orbits(max_orbits=14, continuation="arclength"),
    ],
    "Bicycle.periodic_orbit_from": lambda: [BIKE.periodic_orbit_from(orbit_run())],
}


# Methods whose entry above is the list one call returns, not a list of results.
LIST_RESULTS = {"Bicycle.circular_families"}


@functools.lru_cache(maxsize=None)
def results(method):
    """What the calls of ``method`` return (each made once for all the tests below)."""
    out = CALLS[method]()
    assert isinstance(out, list) and out, f"{method}: no result to check"
    return tuple(out)


def returned(method):
    """The return annotation of ``method`` in the stub."""
    return FUNCTIONS[method].returns


def each_result(method):
    """``(where, value, annotation)`` for each result of ``method``'s calls."""
    annotation = returned(method)
    values = results(method)
    if method in LIST_RESULTS:
        # One call, whose list is the result.
        yield "result", list(values), annotation
        return
    for i, value in enumerate(values):
        yield f"call {i}", value, annotation


# ----------------------------------------------------------------------------------------
# Walking a value along its annotation.


def subscript_args(annotation):
    s = annotation.slice
    return list(s.elts) if isinstance(s, ast.Tuple) else [s]


def union_members(annotation):
    """The members of ``Optional[X]``, ``Union[...]`` or ``X | Y``; None where it is no union."""
    if isinstance(annotation, ast.Subscript):
        head = ast.unparse(annotation.value)
        if head in ("Optional", "typing.Optional"):
            return subscript_args(annotation) + [ast.Constant(value=None)]
        if head in ("Union", "typing.Union"):
            return subscript_args(annotation)
    if isinstance(annotation, ast.BinOp) and isinstance(annotation.op, ast.BitOr):
        return (union_members(annotation.left) or [annotation.left]) + (
            union_members(annotation.right) or [annotation.right]
        )
    return None


def is_none(annotation):
    return (isinstance(annotation, ast.Constant) and annotation.value is None) or (
        isinstance(annotation, ast.Name) and annotation.id == "None"
    )


def check_keys(value, annotation, where, problems, seen):
    """Compare the keys of every dict in ``value`` with its TypedDict in ``annotation``;
    record the keys seen of each TypedDict in ``seen``."""
    members = union_members(annotation)
    if members is not None:
        if value is None:
            return
        for m in members:
            if not is_none(m):
                check_keys(value, m, where, problems, seen)
        return
    if isinstance(annotation, ast.Name) and annotation.id in TYPED_DICTS:
        spec = TYPED_DICTS[annotation.id]
        if not isinstance(value, dict):
            problems.append(f"{where}: expected a dict ({spec.name}), got {type(value).__name__}")
            return
        got = set(value)
        missing, extra = spec.required - got, got - spec.keys
        if missing or extra:
            problems.append(
                f"{where} ({spec.name}): missing keys {sorted(missing)}, extra keys {sorted(extra)}"
            )
        seen.setdefault(spec.name, set()).update(got)
        for key in sorted(got & spec.keys):
            check_keys(value[key], spec.annotations[key], f"{where}[{key!r}]", problems, seen)
        return
    if isinstance(annotation, ast.Subscript):
        head = ast.unparse(annotation.value)
        args = subscript_args(annotation)
        if head in ("list", "List", "typing.List", "Sequence") and isinstance(value, (list, tuple)):
            for i, item in enumerate(value):
                check_keys(item, args[0], f"{where}[{i}]", problems, seen)
        elif head in ("tuple", "Tuple") and isinstance(value, tuple) and not (
            len(args) == 2 and isinstance(args[1], ast.Constant) and args[1].value is Ellipsis
        ):
            for i, (item, a) in enumerate(zip(value, args)):
                check_keys(item, a, f"{where}[{i}]", problems, seen)


def reachable(annotation, out=None):
    """The TypedDicts an annotation reaches, through nested ones."""
    out = set() if out is None else out
    for name in names_in(annotation):
        if name in TYPED_DICTS and name not in out:
            out.add(name)
            for a in TYPED_DICTS[name].annotations.values():
                reachable(a, out)
    return out


SCALARS = {"float": float, "int": int, "bool": bool, "str": str, "complex": complex}


def check_types(value, annotation, where, problems):
    """Compare ``value`` with the type ``annotation`` declares (leaves: scalars, None, numpy
    arrays and their dtypes, the module's classes; ``Any`` and unknown names pass)."""
    members = union_members(annotation)
    if members is not None:
        for m in members:
            p = []
            check_types(value, m, where, p)
            if not p:
                return
        problems.append(f"{where}: {value!r:.80} matches no member of {ast.unparse(annotation)}")
        return
    if is_none(annotation):
        if value is not None:
            problems.append(f"{where}: expected None, got {type(value).__name__}")
        return
    if isinstance(annotation, ast.Name):
        name = annotation.id
        if name in TYPED_DICTS:
            if not isinstance(value, dict):
                problems.append(f"{where}: expected a dict ({name}), got {type(value).__name__}")
                return
            spec = TYPED_DICTS[name]
            for key in sorted(set(value) & spec.keys):
                check_types(value[key], spec.annotations[key], f"{where}[{key!r}]", problems)
        elif name in SCALARS:
            kind = SCALARS[name]
            # bool is an int subclass: an int or float must not be a bool.
            if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
                problems.append(f"{where}: expected {name}, got {type(value).__name__} {value!r:.40}")
        elif isinstance(getattr(_bikedyn, name, None), type):
            if not isinstance(value, getattr(_bikedyn, name)):
                problems.append(f"{where}: expected {name}, got {type(value).__name__}")
        return
    if isinstance(annotation, ast.Subscript):
        head = ast.unparse(annotation.value)
        args = subscript_args(annotation)
        if head in ("list", "List", "typing.List"):
            if not isinstance(value, list):
                problems.append(f"{where}: expected a list, got {type(value).__name__}")
                return
            for i, item in enumerate(value):
                check_types(item, args[0], f"{where}[{i}]", problems)
        elif head in ("tuple", "Tuple"):
            if not isinstance(value, tuple):
                problems.append(f"{where}: expected a tuple, got {type(value).__name__}")
                return
            if len(args) == 2 and isinstance(args[1], ast.Constant) and args[1].value is Ellipsis:
                args = [args[0]] * len(value)
            if len(value) != len(args):
                problems.append(f"{where}: expected a tuple of {len(args)}, got {len(value)}")
                return
            for i, (item, a) in enumerate(zip(value, args)):
                check_types(item, a, f"{where}[{i}]", problems)
        elif head in ("npt.NDArray", "NDArray", "numpy.typing.NDArray"):
            if not isinstance(value, np.ndarray):
                problems.append(f"{where}: expected a numpy array, got {type(value).__name__}")
                return
            scalar = ast.unparse(args[0])
            dtype = getattr(np, scalar.split(".")[-1], None) if scalar.startswith(("np.", "numpy.")) else None
            if dtype is not None and value.dtype != np.dtype(dtype):
                problems.append(f"{where}: expected an array of {scalar}, got dtype {value.dtype}")


# ----------------------------------------------------------------------------------------
# The tests.


def test_the_stub_declares_the_result_dicts():
    assert len(TYPED_DICTS) >= 15, sorted(TYPED_DICTS)
    assert {"CriticalSpeedsDict", "SteadyTurnDict", "WholeBicycleDict"} <= set(TYPED_DICTS)
    # Optional keys are read from `total=False` subclasses.
    assert TYPED_DICTS["AccelerationsDict"].optional == {"contact_forces"}
    assert "lean_acceleration" in TYPED_DICTS["AccelerationsDict"].required


def test_the_typed_dicts_are_the_results_module_s():
    """Each is a class of ``bikedyn.results``, listed in its ``__all__`` (the private bases
    aside), and not an attribute of the compiled module."""
    public = {name for name in TYPED_DICTS if not name.startswith("_")}
    assert public == set(bikedyn.results.__all__), sorted(public ^ set(bikedyn.results.__all__))
    for name, spec in TYPED_DICTS.items():
        cls = getattr(bikedyn.results, name)
        assert isinstance(cls, type), name
        assert not hasattr(_bikedyn, name), name
        # The keys read from the stub's source are the ones Python's typing sees.
        assert set(cls.__required_keys__) == set(spec.required), name
        assert set(cls.__optional_keys__) == set(spec.optional), name


def test_every_public_name_imports_from_the_package():
    """What the compiled module's stub lists in ``__all__`` and what the package lists both
    import as ``from bikedyn import NAME``."""
    listed = next(
        ast.literal_eval(node.value)
        for node in TREE.body
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "__all__" for t in node.targets)
    )
    for name in set(listed) | set(bikedyn.__all__):
        namespace: dict = {}
        exec(f"from bikedyn import {name}", namespace)
        assert namespace[name] is getattr(_bikedyn, name, namespace[name]), name


def test_no_method_returns_an_untyped_dict():
    """A new method (or key) that returns ``dict[str, Any]`` needs its TypedDict."""
    bare = [name for name, f in FUNCTIONS.items() if f.returns is not None and untyped(f.returns)]
    bare += [
        f"{spec.name}[{key!r}]"
        for spec in TYPED_DICTS.values()
        for key, a in spec.annotations.items()
        if untyped(a)
    ]
    assert not bare, f"untyped dict results in the stub: {bare}"
    # The check itself: it would see one.
    assert untyped(ast.parse("dict[str, Any]", mode="eval").body)
    assert untyped(ast.parse("list[dict[str, Any]]", mode="eval").body)
    assert not untyped(ast.parse("dict[str, float]", mode="eval").body)


def test_every_typed_method_is_called():
    """The calls below cover exactly the methods whose result has a TypedDict."""
    methods = set(typed_methods())
    assert methods == set(CALLS), (
        f"methods without a call here: {sorted(methods - set(CALLS))}; "
        f"calls of methods without a TypedDict result: {sorted(set(CALLS) - methods)}"
    )


@pytest.mark.parametrize("method", sorted(CALLS))
def test_the_keys_are_the_stubs(method):
    problems = []
    seen = {}
    for where, value, annotation in each_result(method):
        check_keys(value, annotation, f"{method} {where}", problems, seen)
    # Every key of every TypedDict the result reaches came back from some call (optional
    # keys too, so that a key the bindings no longer return is found).
    for name in sorted(reachable(returned(method))):
        spec = TYPED_DICTS[name]
        if name not in seen:
            problems.append(f"{method}: no {name} in any result (an empty list?)")
        elif spec.keys - seen[name]:
            problems.append(f"{method}: {name} keys never returned: {sorted(spec.keys - seen[name])}")
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("method", sorted(CALLS))
def test_the_values_have_the_stubs_types(method):
    problems = []
    for where, value, annotation in each_result(method):
        check_types(value, annotation, f"{method} {where}", problems)
    assert not problems, "\n".join(problems[:20])
