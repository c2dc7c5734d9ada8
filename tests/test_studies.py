"""Studies -> named cases (gwpaper.studies.expand) and the study definitions in config/config.yaml."""
from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
import yaml

from gwpaper.model.case import arrival_rate, speed_kmh, speed_m_s
from gwpaper.studies import expand as studies
from gwpaper.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def expanded():
    return studies.expand_studies(CONFIG)


# ---------------------------------------------------------------- names
@pytest.mark.parametrize("value, text", [
    (0.5, "0.50"), (0.08, "0.08"), (0.1, "0.10"), (0.12, "0.12"), (0.005, "0.005"),
    (0.0625, "0.0625"), (2, "2"), ("smooth", "smooth"), (True, "true"), (1.25e-6, "1.25e-06"),
])
def test_format_token(value, text):
    assert studies.format_token(value) == text


def test_grid_is_a_product_in_axis_order():
    study = {"label": "x", "grid": [
        {"key": "vehicles.length", "tag": "l", "values": [0.4, 0.5]},
        {"key": "f_v", "tag": "fv", "values": [0.06, 0.08, 0.1]},
    ]}
    cases = studies.expand_study("s", study, {"f_g": 0.01})
    assert list(cases) == ["l0.40_fv0.06", "l0.40_fv0.08", "l0.40_fv0.10",
                           "l0.50_fv0.06", "l0.50_fv0.08", "l0.50_fv0.10"]
    c = cases["l0.50_fv0.10"]
    assert c.case == {"f_g": 0.01, "vehicles": {"length": 0.5}, "f_v": 0.1}
    assert c.coords == {"l": 0.5, "fv": 0.1}
    # deterministic: the same study gives the same cases again
    assert studies.expand_study("s", study, {"f_g": 0.01}) == cases


def test_variants_zip_and_label_axes():
    study = {"label": "x", "grid": [
        {"name": "vehicle", "variants": {"two": {}, "eight": {"vehicles": {"count": 8}}}},
        {"zip": [{"key": "f_v", "tag": "fv", "values": [0.02, 0.03]},
                 {"name": "resonance", "values": ["f1", "f2"]}]},
    ]}
    cases = studies.expand_study("s", study)
    assert list(cases) == ["two_fv0.02", "two_fv0.03", "eight_fv0.02", "eight_fv0.03"]
    assert cases["eight_fv0.03"].case == {"vehicles": {"count": 8}, "f_v": 0.03}
    assert cases["eight_fv0.03"].coords == {"vehicle": "eight", "fv": 0.03, "resonance": "f2"}


def test_untagged_string_axis_names_by_value():
    study = {"label": "x", "grid": [{"key": "approach", "name": "approach",
                                     "values": ["smooth", "rough"]}]}
    assert list(studies.expand_study("s", study)) == ["smooth", "rough"]


@pytest.mark.parametrize("grid, message", [
    ([{"zip": [{"key": "f_v", "tag": "fv", "values": [0.1, 0.2]},
               {"name": "r", "values": ["a"]}]}], "different lengths"),
    ([{"key": "f_v", "values": [0.1, 0.10]}], "same case name"),
    ([{"key": "vehicles.lenght", "tag": "l", "values": [0.1]}], "unknown case key"),
    ([{"name": "v", "variants": {"a b": {}}}], "not filename-safe"),
])
def test_bad_grids_are_input_errors(grid, message):
    with pytest.raises(InputError, match=message):
        studies.expand_study("s", {"label": "x", "grid": grid})


def test_roughness_merge_and_intensity_conversion():
    base = {"roughness": {"q0_L3": 6.25e-8, "dc_L": 2.5}}
    assert studies.merge_case(base, {"roughness": {"dc_L": 1.0}})["roughness"] == \
        {"q0_L3": 6.25e-8, "dc_L": 1.0}
    assert studies.merge_case(base, {"roughness": {"fit": "fra4"}})["roughness"] == {"fit": "fra4"}
    merged = studies.merge_case(base, {"roughness": {"S0_L3": 3e-9, "dc_L": 1.67}})
    case = studies.normalise_roughness(merged)
    assert case["roughness"]["q0_L3"] == pytest.approx(2 * math.pi * 3e-9)  # eq. 2.15
    assert "S0_L3" not in case["roughness"]


def test_fit_reference_resolves_from_the_fit_result():
    case = {"f_v": 0.08, "roughness": {"fit": "fra4"}}
    assert studies.fit_name(case) == "fra4"
    fit = {"q0_L3": 5.8e-5, "dc_L": 18.4,
           "case_roughness": {"q0_L3": 9.2e-6, "dc_L": 2.94, "reading": "ode"}}
    assert studies.resolve_roughness(case, fit)["roughness"] == {"q0_L3": 9.2e-6, "dc_L": 2.94}
    plain = {"q0_L3": 5.8e-5, "dc_L": 18.4}
    assert studies.resolve_roughness(case, plain)["roughness"] == {"q0_L3": 5.8e-5, "dc_L": 18.4}
    with pytest.raises(InputError, match="fra4"):
        studies.resolve_roughness(case, None)
    assert studies.resolve_roughness({"f_v": 0.1}, None) == {"f_v": 0.1}


def test_validate_cases_names_study_case_and_field():
    bad = studies.expand_studies({"studies": {"s": {"label": "x", "grid": [
        {"key": "f_v", "tag": "fv", "values": [0.08, -0.1]}]}}})
    with pytest.raises(InputError, match=r"studies\.s, case fv-0\.10: f_v"):
        studies.validate_cases(bad)
    missing_fit = studies.expand_studies({"studies": {"s": {"label": "x", "base": {
        "roughness": {"fit": "nope"}}}}})
    with pytest.raises(InputError, match="'nope' is not defined"):
        studies.validate_cases(missing_fit, fits=["fra4"])


# ---------------------------------------------------------------- the paper's studies
def test_config_studies_and_case_counts(expanded):
    counts = {s: len(c) for s, c in expanded.items()}
    assert counts == {"high_speed_two_span": 16, "axle_count": 8, "axle_count_converged": 4,
                      "normal_speed_two_span": 8, "single_span_road": 24, "surface_change": 8,
                      "roughness_levels": 14, "high_speed_two_span_exact": 16, "axle_count_exact": 8,
                      "axle_count_exact_converged": 4, "braking_hslm": 20,
                      "viaduct_three_span": 60, "viaduct_three_span_units": 6}
    # the exact-lag companions solve the same cases with exact lags
    for study, companion in (("high_speed_two_span", "high_speed_two_span_exact"), ("axle_count", "axle_count_exact")):
        assert list(expanded[study]) == list(expanded[companion])
        for name, c in expanded[companion].items():
            assert c.case["roughness"]["lag"] == "exact"
            other = dict(expanded[study][name].case)
            assert {**other, "roughness": {**other.get("roughness", {}), "lag": "exact"}} == c.case
    studies.validate_cases(expanded, CONFIG["roughness"]["fits"])
    for cases in expanded.values():
        for name in cases:
            assert studies._SAFE.match(name)


def test_high_speed_grid_is_table_3_1(expanded):
    cases = expanded["high_speed_two_span"]
    assert "l0.50_fv0.08" in cases and "l0.40_fv0.12" in cases
    c = cases["l0.50_fv0.08"].case
    assert c["vehicles"]["count"] == 2 and c["vehicles"]["length"] == 0.5
    assert c["roughness"] == {"q0_L3": 0.0625e-6, "dc_L": 2.5}
    assert c["vehicles"]["mu"] == 0.2 and c["vehicles"]["eta"] == 0.1  # Chapter 3


def test_eight_units_keep_the_two_unit_totals(expanded):
    two = expanded["axle_count"]["two_fv0.08"].case["vehicles"]
    eight = expanded["axle_count"]["eight_fv0.08"].case["vehicles"]
    n2, n8 = two.get("count", 2), eight["count"]
    assert n8 == 8 and eight["length"] == 0.5
    for key in ("mu", "eta", "f_c"):  # mass and dashpot totals
        assert n8 * eight[key] == pytest.approx(n2 * two[key])
    for key in ("f_k1", "f_k2"):  # spring totals: k ~ f_k^2
        assert n8 * eight[key] ** 2 == pytest.approx(n2 * two[key] ** 2)
    # each unit's natural frequencies: k/M and k/m unchanged
    assert eight["f_k1"] ** 2 / eight["mu"] == pytest.approx(two["f_k1"] ** 2 / two["mu"])
    assert eight["f_k2"] ** 2 / eight["eta"] == pytest.approx(two["f_k2"] ** 2 / two["eta"])


def test_converged_cases_repeat_the_table_cases_with_mode_acceleration(expanded):
    conv = expanded["axle_count_converged"]
    assert list(conv) == ["two_fv0.08", "two_fv0.12", "eight_fv0.08", "eight_fv0.12"]
    for name, c in conv.items():
        paper = expanded["axle_count"][name].case
        assert c.case["beam"] == {**paper["beam"], "modes": 12, "response_method": "mode_acceleration"}
        assert {k: v for k, v in c.case.items() if k != "beam"} == \
            {k: v for k, v in paper.items() if k != "beam"}
        assert c.coords == expanded["axle_count"][name].coords


def test_response_method_is_an_axis_key():
    study = {"label": "x", "grid": [{"key": "beam.response_method", "tag": "",
                                     "values": ["modal", "mode_acceleration"]}]}
    cases = studies.expand_study("s", study, {})
    assert list(cases) == ["modal", "mode_acceleration"]
    assert cases["mode_acceleration"].case == {"beam": {"response_method": "mode_acceleration"}}
    studies.validate_cases({"s": cases})
    bad = studies.expand_study("s", {"label": "x", "grid": [
        {"key": "beam.response_method", "values": ["exact"]}]}, {})
    with pytest.raises(InputError, match="response_method"):
        studies.validate_cases({"s": bad})


def test_normal_speed_cases_sit_near_f1_and_f2(expanded):
    f1, f2 = 1.0, 1.5622
    seen = {}
    for c in expanded["normal_speed_two_span"].values():
        f_a = arrival_rate(c.case["f_v"], c.case["vehicles"]["length"])
        target = f1 if c.coords["resonance"] == "f1" else f2
        assert abs(f_a - target) / target < 0.05, c.name
        seen.setdefault(c.coords["fv"], set()).add(c.coords["resonance"])
    assert seen == {0.02: {"f1", "f2"}, 0.03: {"f1", "f2"}, 0.04: {"f1", "f2"}, 0.05: {"f1", "f2"}}


def test_single_span_road_cases(expanded):
    cases = expanded["single_span_road"]
    a = cases["psdA_fv0.02"].case
    assert a["beam"]["spans"] == 1 and a["vehicles"]["count"] == 1 and a["vehicles"]["eta"] == 0.02
    assert {c.case["roughness"]["q0_L3"] for c in cases.values()} == {1.25e-6, 0.25e-6, 0.0625e-6}
    assert sorted({c.coords["fv"] for c in cases.values()}) == \
        [0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1, 0.12]


def test_roughness_levels_take_fits(expanded):
    cases = expanded["roughness_levels"]
    assert {c.fit for c in cases.values()} == {None, "fra4", "fra5", "fra6"}
    assert cases["ch2C_fv0.08"].case["roughness"]["dc_L"] == 5.33


def test_select_by_coordinates(expanded):
    road = expanded["single_span_road"]
    picked = studies.select(road, {"psd": "A", "fv": [0.05, 0.12]})
    assert [c.name for c in picked] == ["psdA_fv0.05", "psdA_fv0.12"]


def test_speeds_for_the_reference_bridge():
    # Table 3.1 header: 0.06 (190 km/h), 0.12 (380 km/h); Sec 3.3.2: 0.08 ~ 70 m/s
    assert speed_kmh(0.06, 20, 7) == pytest.approx(190, abs=0.5)
    assert speed_kmh(0.12, 20, 7) == pytest.approx(380, abs=0.5)
    assert speed_m_s(0.08, 20, 7) == pytest.approx(70, abs=1)
    # conference Table 1: 0.02 (60), 0.05 (160), rounded by the paper
    assert round(speed_kmh(0.02, 20, 7), -1) == 60
    assert round(speed_kmh(0.05, 20, 7), -1) == 160


def test_arrival_rate_reproduces_table_3_1_entry():
    assert round(arrival_rate(0.08, 0.5), 2) == 1.01


def test_every_figure_and_table_of_the_config_resolves(expanded):
    from gwpaper.studies.outputs import figure_cases, study_outputs
    from gwpaper.studies.tables.layout import layout_cases

    figures, tables = study_outputs(CONFIG, expanded)
    assert {"fig-3.2", "fig-3.11", "fig-A5", "fig-A12", "fig-B3", "fig-B5", "fig-3-surface-change"} <= set(figures)
    assert list(tables) == ["table-3.1", "table-3.2", "table-3.3", "table-B1", "table-A-comfort", "table-F-braking-hslm",
                            "table-F-viaduct-three-span", "table-F-viaduct-three-span-units"]
    # every paper study declares its own ids; the F ids are the studies beyond the paper
    beyond = {f"{kind}-F-{name}" for kind in ("fig", "table")
              for name in ("braking-hslm", "viaduct-three-span", "viaduct-three-span-units")}
    assert {i for i in [*figures, *tables] if "-F-" in i} == beyond
    for fig in figures.values():
        assert figure_cases(fig, expanded), fig["id"]
    # Table 3.2 reads the f_v 0.08 cases of axle_count and of its companions (converged,
    # exact lags, exact lags converged)
    assert [(c.study, c.name) for c in layout_cases(tables["table-3.2"], expanded)] == [
        (study, f"{vehicle}_fv0.08") for vehicle in ("two", "eight")
        for study in ("axle_count", "axle_count_converged", "axle_count_exact", "axle_count_exact_converged")]


NEW_STUDY = {"label": "New", "grid": [
    {"key": "vehicles.mu", "tag": "mu", "values": [0.2, 0.4]},
    {"zip": [{"key": "f_v", "tag": "fv", "values": [0.08, 0.12]},
             {"name": "resonance", "values": ["f1", "f2"]}]},
    {"name": "vehicle", "variants": {"two": {}, "eight": {"vehicles": {"count": 8}}}}]}


def test_a_study_without_figures_or_tables_gets_the_defaults():
    from gwpaper.studies.outputs import figure_cases, study_outputs, study_sections
    from gwpaper.studies.tables.layout import table_layout

    config = {"studies": {"heavy_units": NEW_STUDY}}
    cases = studies.expand_studies(config)
    figures, tables = study_outputs(config, cases)
    fig, table = figures["fig-F-heavy-units"], tables["table-F-heavy-units"]
    # peaks against the first axis, one line per value of the others (colour, line style)
    assert {(p["stat"], p["kind"], p["x"]) for p in fig["panels"]} == {
        ("mean", "peak", "mu"), ("variance", "peak", "mu")}
    assert [p["response"] for p in fig["panels"]][::2] == ["v_mid", "M_mid", "M_sup", "S_095", "a_mid"]
    assert (fig["color"], fig["style"], fig["wrap"]) == ("fv", "vehicle", 2)
    assert len(figure_cases(fig, cases)) == 8
    rows, cols, cells = table_layout(table, cases)
    assert len(rows) == 8 and len(cols) == 10
    assert rows[0].label == "mu = 0.20, fv = 0.08, resonance = f1, vehicle = two"
    assert cells[0][3].id == "table-F-heavy-units/mu0.20_fv0.08_two/M_mid/VAR"
    assert study_sections(config, figures, tables, cases) == [
        {"study": "heavy_units", "label": "New", "description": "",
         "items": ["fig-F-heavy-units", "table-F-heavy-units"], "feeds": []}]
    config["studies"]["heavy_units"] = {**NEW_STUDY, "figures": {}, "tables": {}}
    assert study_outputs(config, cases) == ({}, {})


@pytest.mark.parametrize("change, message", [
    (lambda f: f.__setitem__("rows", "m"),
     "figures.fig-F-x.rows: 'm' is not a coordinate of study s; its coordinates: mu, fv"),
    (lambda f: f["panels"][0].update(kind="peak"), "panels[0].x: a peak panel needs x"),
    (lambda f: f["panels"][0].__setitem__("where", {"q": 1}), "panels[0].where.q: 'q' is not a coordinate"),
    (lambda f: f.__setitem__("overlay", [{"study": "t", "label": "x"}]),
     "overlay[0].study: 't' is not a study; studies: s"),
    (lambda f: f.__setitem__("where", {"mu": 0.3}), "where: selects no case of study s"),
    (lambda f: f.update(rows="mu", wrap=2), "wrap: panels wrap only without rows"),
], ids=["rows", "peak-x", "panel-where", "overlay-study", "no-case", "wrap-rows"])
def test_figure_references_are_checked(change, message):
    from gwpaper.studies.outputs import study_outputs

    fig = {"title": "x", "panels": [{"stat": "mean", "response": "v_mid"}]}
    change(fig)
    config = {"studies": {"s": {"label": "s", "grid": NEW_STUDY["grid"][:2], "figures": {"fig-F-x": fig},
                                "tables": {}}}}
    with pytest.raises(InputError, match=re.escape(message)):
        study_outputs(config, studies.expand_studies(config))


@pytest.mark.parametrize("change, message", [
    (lambda t: t["columns"][0].__setitem__("study", "u"), "columns[0].study: 'u' is not a study"),
    (lambda t: t["rows"][0].__setitem__("each", "speed"), "rows[0].each: 'speed' is not a coordinate"),
    (lambda t: t.__setitem__("arrival_grid", {"l_L": [0.1], "f_v": [0.02]}),
     "an arrival_grid table has a fixed layout"),
], ids=["column-study", "each", "grid-and-rows"])
def test_table_references_are_checked(change, message):
    from gwpaper.studies.outputs import study_outputs

    table = {"title": "x", "rows": [{"each": "case"}], "columns": [{"id": "E", "response": "v_mid",
                                                                   "stat": "mean"}]}
    change(table)
    config = {"studies": {"s": {"label": "s", "grid": NEW_STUDY["grid"][:1], "figures": {},
                                "tables": {"table-F-x": table}}}}
    with pytest.raises(InputError, match=re.escape(message)):
        study_outputs(config, studies.expand_studies(config))


def test_an_id_names_one_item():
    from gwpaper.studies.outputs import study_outputs

    fig = {"fig-F-x": {"title": "x", "panels": [{"stat": "mean", "response": "v_mid"}]}}
    config = {"studies": {"s": {"label": "s", "figures": fig}, "t": {"label": "t", "figures": fig}}}
    with pytest.raises(InputError, match="studies.t.figures.fig-F-x: the id is taken by study s"):
        study_outputs(config, studies.expand_studies(config))


# ------------------------------------------------------------------ cases in jobs
def _study(n):
    return {"s": studies.expand_study("s", {"grid": [{"key": "f_v", "tag": "fv", "values": [0.01 * (k + 1) for k in range(n)]}]})}


def test_case_jobs_hold_every_case_once_in_about_per_job_jobs():
    import zlib

    from gwpaper.studies.expand import case_jobs

    studies = _study(37)
    jobs = case_jobs(studies, 8)
    names = [c.name for j in jobs for c in j.cases]
    assert sorted(names) == sorted(studies["s"]) and len(names) == 37
    assert len(jobs) <= 5 and {j.index for j in jobs} <= set(range(5))
    for j in jobs:  # each case where CRC-32 of its name mod ceil(37 / 8) puts it, in grid order
        assert all(zlib.crc32(c.name.encode()) % 5 == j.index for c in j.cases)
        order = [list(studies["s"]).index(c.name) for c in j.cases]
        assert order == sorted(order) and j.rule == f"solve_s_{j.index}"
    assert len(case_jobs(studies, 1)) <= 37 and len(case_jobs(studies, 100)) == 1


def test_a_case_added_to_a_study_leaves_the_other_jobs_as_they_were():
    from gwpaper.studies.expand import case_jobs

    before = {j.rule: [c.name for c in j.cases] for j in case_jobs(_study(20), 8)}
    after = {j.rule: [c.name for c in j.cases] for j in case_jobs(_study(21), 8)}  # still 3 jobs
    changed = [r for r in after if after[r] != before.get(r)]
    assert len(changed) == 1 and set(after[changed[0]]) - set(before[changed[0]]) == {"fv0.21"}


def test_cases_per_job_below_one_is_refused():
    from gwpaper.errors import InputError
    from gwpaper.studies.expand import case_jobs

    with pytest.raises(InputError, match=r"cases_per_job: 0; allowed an integer >= 1"):
        case_jobs(_study(3), 0)
