"""Expand a study (config/config.yaml ``studies.<name>``) into named cases.

A study is a ``base`` (overrides on top of the config's ``defaults``) and a ``grid``: a
list of axes whose Cartesian product gives the cases. An axis is one of

``{key: f_v, tag: fv, values: [0.06, 0.08]}``
    a *value axis*: sets the dotted case key (``vehicles.length``, ``f_v``, ...) to each
    value; the case name gets ``tag`` + the formatted value (``fv0.08``);
``{name: vehicle, variants: {two: {...}, eight: {...}}}``
    a *variant axis*: each named variant is a dict of case overrides; the case name
    gets ``tag`` + the variant name (``two``);
``{name: resonance, values: [f1, f2]}``
    a *label axis*: no case key, only a coordinate (useful inside ``zip``); it enters
    the name only when it has a ``tag``;
``{zip: [axis, axis, ...]}``
    value or label axes of equal length taken element by element (not crossed).

Every case carries *coordinates* (axis name -> value) besides its case dict; figures
and tables select and group cases by them. Case names are the axis tokens joined by
``_`` in axis order: deterministic and filename-safe (``l0.50_fv0.08``).

Roughness may be given as ``{q0_L3, dc_L}`` (the solver's keys), as ``{S0_L3, dc_L}``
(the paper's Chapter 2 intensity, converted with q0 = 2 pi S0, paper eq. 2.15) or as
``{fit: NAME}``: the parameters of the roughness fit ``NAME`` (config
``roughness.fits``), resolved from that fit's JSON by :func:`resolve_roughness` when
the case is solved, so the DAG really runs fit -> solve.
"""
from __future__ import annotations

import copy
import itertools
import math
import re
import zlib
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping

from ..errors import InputError
from ..model.case import load_case
from ..model.physical import is_physical
from ..util import coords_match, deep_merge, format_token, set_dotted

#: case keys a value axis may set (dotted paths into the case dict)
CASE_KEYS = (
    "beam.spans", "beam.modes", "beam.damping", "beam.response_method", "beam.static_peak",
    "vehicles.count", "vehicles.length", "vehicles.positions", "vehicles.mu",
    "vehicles.eta", "vehicles.f_k1", "vehicles.f_k2", "vehicles.f_c",
    "f_v", "f_g",
    "roughness.q0_L3", "roughness.S0_L3", "roughness.dc_L", "roughness.fit", "roughness.lag",
    "approach", "tau_end", "output_points", "solver.exact_lag_rtol",
)

#: the keys a value axis of a physical study (``physical:`` in place of ``base``) may set
PHYSICAL_KEYS = ("speed_kmh", "acceleration_m_s2", "vehicle.train", "vehicle.model", "modes", "bridge.damping")

_SAFE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


@dataclass(frozen=True)
class Case:
    """One expanded case: its name, the solver's case dict and its coordinates."""

    study: str
    name: str
    case: dict
    coords: dict = field(default_factory=dict)

    @property
    def fit(self) -> str | None:
        """Name of the roughness fit this case takes its roughness from, if any."""
        return fit_name(self.case)


# ------------------------------------------------------------------ dict helpers
_STRENGTH_KEYS = ("q0_L3", "S0_L3", "fit")
#: roughness keys that are not the surface itself and survive a change of strength or fit
_MODEL_KEYS = ("lag",)


def merge_case(base: Mapping[str, Any] | None, override: Mapping[str, Any] | None) -> dict:
    """:func:`deep_merge` for case dicts, where a roughness override that names its
    strength (``q0_L3``, ``S0_L3`` or ``fit``) replaces the base's strength, and a
    ``fit`` replaces the whole roughness (the fit gives ``dc_L`` too) but its lag model."""
    base = copy.deepcopy(dict(base or {}))
    rough = (override or {}).get("roughness")
    if isinstance(rough, Mapping) and isinstance(base.get("roughness"), Mapping):
        if "fit" in rough:
            base["roughness"] = {k: v for k, v in base["roughness"].items() if k in _MODEL_KEYS}
        elif any(k in rough for k in _STRENGTH_KEYS):
            base["roughness"] = {k: v for k, v in base["roughness"].items()
                                 if k not in _STRENGTH_KEYS}
    return deep_merge(base, override)


# ------------------------------------------------------------------ names
def _check_name(name: str, where: str) -> str:
    if not _SAFE.match(name):
        raise InputError(f"{where}: case name {name!r} is not filename-safe "
                         "(letters, digits, '.', '_', '-'; starting with a letter or digit)")
    return name


# ------------------------------------------------------------------ axes
@dataclass(frozen=True)
class _Point:
    """One element of an axis: a name token (may be empty), coordinates, overrides."""

    token: str
    coords: dict
    overrides: dict


def _axis_name(axis: Mapping[str, Any]) -> str:
    if axis.get("name"):
        return str(axis["name"])
    if axis.get("tag"):
        return str(axis["tag"])
    if axis.get("key"):
        return str(axis["key"]).split(".")[-1]
    raise InputError("an axis needs a name, a tag or a key")


def _axis_points(axis: Mapping[str, Any], where: str, physical: bool = False) -> list[_Point]:
    if "zip" in axis:
        members = [_axis_points(a, f"{where}.zip[{i}]", physical) for i, a in enumerate(axis["zip"])]
        lengths = {len(m) for m in members}
        if len(lengths) != 1:
            raise InputError(f"{where}.zip: axes have different lengths "
                             f"{[len(m) for m in members]}")
        points = []
        for parts in zip(*members):
            token = "_".join(p.token for p in parts if p.token)
            coords, overrides = {}, {}
            for p in parts:
                coords.update(p.coords)
                overrides = merge_case(overrides, p.overrides)
            points.append(_Point(token, coords, overrides))
        return points
    name = _axis_name(axis)
    tag = str(axis.get("tag", ""))
    if "variants" in axis:
        variants = axis["variants"]
        if not isinstance(variants, Mapping) or not variants:
            raise InputError(f"{where}.variants: needs at least one named variant")
        return [_Point(f"{tag}{vname}", {name: str(vname)}, dict(over or {}))
                for vname, over in variants.items()]
    values = axis.get("values")
    if not isinstance(values, list) or not values:
        raise InputError(f"{where}.values: needs a non-empty list")
    key = axis.get("key")
    keys = PHYSICAL_KEYS if physical else CASE_KEYS
    if key is not None and key not in keys:
        raise InputError(f"{where}.key: unknown case key {key!r}; allowed: {', '.join(keys)}")
    points = []
    for value in values:
        overrides: dict = {}
        if key is not None:
            set_dotted(overrides, key, value)
        token = f"{tag}{format_token(value)}" if (tag or key is not None) else ""
        points.append(_Point(token, {name: value}, overrides))
    return points


# ------------------------------------------------------------------ studies
def normalise_roughness(case: dict) -> dict:
    """Convert a ``S0_L3`` roughness to the solver's ``q0_L3`` (q0 = 2 pi S0, eq. 2.15)."""
    rough = case.get("roughness")
    if isinstance(rough, Mapping) and "S0_L3" in rough:
        rough = dict(rough)
        if "q0_L3" in rough:
            raise InputError("roughness: give either S0_L3 or q0_L3, not both")
        rough["q0_L3"] = 2.0 * math.pi * float(rough.pop("S0_L3"))
        case = {**case, "roughness": rough}
    if isinstance(rough, Mapping) and "fit" in rough:
        extra = sorted(set(rough) - {"fit"})
        if extra:
            raise InputError(f"roughness: 'fit' takes its parameters from the fit; "
                             f"remove {', '.join(extra)}")
    return case


def expand_study(name: str, study: Mapping[str, Any],
                 defaults: Mapping[str, Any] | None = None) -> dict[str, Case]:
    """All cases of one study, in grid order: ``{case name: Case}``."""
    where = f"studies.{name}"
    physical = study.get("physical")
    if physical is not None:  # a physical study: its cases are physical case files, not over defaults
        if study.get("base"):
            raise InputError(f"{where}.base: not with physical (a physical study's cases are physical case files)")
        base = copy.deepcopy(dict(physical))
    else:
        base = merge_case(defaults, study.get("base"))
    axes = study.get("grid") or []
    point_lists = [_axis_points(axis, f"{where}.grid[{i}]", physical is not None) for i, axis in enumerate(axes)]
    cases: dict[str, Case] = {}
    for combo in itertools.product(*point_lists) if point_lists else [()]:
        tokens = [p.token for p in combo if p.token]
        case_name = "_".join(tokens) if tokens else "base"
        _check_name(case_name, where)
        coords: dict = {}
        case = base
        for p in combo:
            coords.update(p.coords)
            case = merge_case(case, p.overrides)
        case = case if physical is not None else normalise_roughness(case)
        if case_name in cases:
            raise InputError(f"{where}: two grid points give the same case name "
                             f"{case_name!r}; give the axes tags")
        cases[case_name] = Case(name, case_name, case, coords)
    return cases


def expand_studies(config: Mapping[str, Any]) -> dict[str, dict[str, Case]]:
    """``{study: {case name: Case}}`` for every study in the config."""
    defaults = config.get("defaults") or {}
    return {name: expand_study(name, study, defaults)
            for name, study in (config.get("studies") or {}).items()}


def select(cases: Mapping[str, Case] | Iterable[Case],
           where: Mapping[str, Any] | None = None) -> list[Case]:
    """Cases whose coordinates match ``where`` (a value or a list of allowed values)."""
    items = cases.values() if isinstance(cases, Mapping) else cases
    return [c for c in items if coords_match(c.coords, where)]


@dataclass(frozen=True)
class CaseJob:
    """Cases of one study that one workflow job solves in one process."""

    study: str
    index: int
    cases: tuple

    @property
    def rule(self) -> str:
        """The job's rule name: ``solve_<study>_<index>``."""
        return f"solve_{self.study}_{self.index}"


def case_jobs(studies: Mapping[str, Mapping[str, Case]], per_job: int) -> list[CaseJob]:
    """Every study's cases grouped into jobs of about ``per_job`` cases.

    One process solves a job's cases in turn, so Python's start and the package's imports
    (about 1 s, more than most solves) are paid once per job, not once per case. The
    study gets ceil(n / per_job) jobs and a case joins job CRC-32(name) mod that count:
    fixed by the case's name, so a case added to a study reruns only the job it joins
    (while the count stays the same) and editing a case reruns its job alone. Jobs no
    case falls into are left out; cases keep their grid order within a job.
    """
    if int(per_job) < 1:
        raise InputError(f"cases_per_job: {per_job!r}; allowed an integer >= 1")
    jobs = []
    for study, cases in studies.items():
        count = math.ceil(len(cases) / int(per_job))
        bins: dict[int, list[Case]] = {}
        for case in cases.values():
            bins.setdefault(zlib.crc32(case.name.encode("utf-8")) % count, []).append(case)
        jobs += [CaseJob(study, k, tuple(bins[k])) for k in sorted(bins)]
    return jobs


# ------------------------------------------------------------------ roughness fits
def fit_name(case: Mapping[str, Any]) -> str | None:
    rough = case.get("roughness")
    if isinstance(rough, Mapping) and "fit" in rough:
        return str(rough["fit"])
    return None


def resolve_roughness(case: Mapping[str, Any], fit: Mapping[str, Any] | None) -> dict:
    """The case with ``roughness: {fit: NAME}`` replaced by the fit's ``q0_L3`` and
    ``dc_L``: those of its ``case_roughness`` entry (written by the fit rule, following
    config ``roughness.case_parameters``) or else the keys of ``FitResult.as_dict()``.
    Cases without a fit are returned as they are (copied)."""
    case = copy.deepcopy(dict(case))
    name = fit_name(case)
    if name is None:
        return case
    if fit is None:
        raise InputError(f"case takes its roughness from fit {name!r} but no fit result was given")
    params = fit.get("case_roughness") or fit  # the parameters the fit rule chose for cases
    try:
        kept = {k: v for k, v in case["roughness"].items() if k in _MODEL_KEYS}
        case["roughness"] = {"q0_L3": float(params["q0_L3"]), "dc_L": float(params["dc_L"]), **kept}
    except KeyError as exc:
        raise InputError(f"fit {name!r} result has no {exc.args[0]!r}") from None
    return case


def placeholder_roughness(case: Mapping[str, Any]) -> dict:
    """The case with a fit reference replaced by valid numbers, so that it can be
    validated before the fit has run."""
    if fit_name(case) is None:
        return copy.deepcopy(dict(case))
    return resolve_roughness(case, {"q0_L3": 1e-7, "dc_L": 1.0})


def validate_cases(studies: Mapping[str, Mapping[str, Case]],
                   fits: Iterable[str] = ()) -> None:
    """Validate every expanded case with :func:`gwpaper.model.case.load_case` and check
    fit references; raise :class:`InputError` naming the study and case."""
    fits = set(fits)
    for study, cases in studies.items():
        for c in cases.values():
            where = f"studies.{study}, case {c.name}"
            name = c.fit
            if name is not None and name not in fits:
                raise InputError(f"{where}: roughness fit {name!r} is not defined in "
                                 f"roughness.fits (defined: {', '.join(sorted(fits)) or 'none'})")
            try:
                if is_physical(c.case):
                    from ..io.physical import convert

                    convert(c.case)  # read and converted: a train that stops on the bridge is refused here
                else:
                    load_case(placeholder_roughness(c.case))
            except InputError as exc:
                raise InputError(f"{where}: {exc}") from None


def read_numbers_as_yaml12(config: dict, files: Iterable) -> int:
    """Put back the numbers Snakemake's YAML 1.1 reading of the config files left as strings.

    Snakemake loads config files with PyYAML (YAML 1.1), which reads 1e6, 1.0e6 or 1E-3
    as strings; the schema would then refuse them as "not a number". Each file is read
    again with :func:`gwpaper.model.case.load_yaml` (YAML 1.2's floats), and wherever
    that gives a float for an unquoted scalar read as a string, and the merged ``config``
    still holds that string (a later file or ``--config`` did not replace it), the float
    goes in. Returns the number of values replaced.
    """
    import os

    import yaml

    from ..model.case import load_yaml

    changed = 0
    for path in files:
        path = os.fspath(path)
        if not os.path.exists(path):
            continue
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        try:
            as_11, as_12 = yaml.safe_load(text), load_yaml(text)
        except yaml.YAMLError:
            continue  # Snakemake has read it, or said why not
        for keys, old, new in _numbers_read_as_strings(as_11, as_12, ()):
            node = config
            try:
                for key in keys[:-1]:
                    node = node[key]
                if node[keys[-1]] == old:
                    node[keys[-1]] = new
                    changed += 1
            except (KeyError, IndexError, TypeError):
                continue
    return changed


def _numbers_read_as_strings(a, b, keys):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in a:
            if k in b:
                yield from _numbers_read_as_strings(a[k], b[k], keys + (k,))
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            yield from _numbers_read_as_strings(x, y, keys + (i,))
    elif isinstance(a, str) and isinstance(b, float):
        yield keys, a, b
