"""Every failure a user meets is one line and an exit status, and leaves no output.

Exit statuses (README, "Exit statuses"): 2 bad input, 3 the solver refused, 4 the
resource guard refused, 1 an unexpected error (a bug) or a failed audit, 130 Ctrl-C.
Also here: the resource guard's limits and --force, numbers in every YAML 1.2 spelling
(case files and the workflow config), the Snakemake scripts' one-line report, the
audit's, and the progress lines.
"""
from __future__ import annotations

import io
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import gwpaper
from gwpaper import cli, solver
from gwpaper.studies import cases as case_jobs
from gwpaper.errors import InputError, ResourceError
from gwpaper.methods import progress, resources
from gwpaper.methods.resources import Limits
from gwpaper.model.case import load_case, load_yaml
from gwpaper.model.system import model_from_case
from gwpaper.studies.expand import read_numbers_as_yaml12

ROOT = Path(__file__).resolve().parents[1]
SMALL = {"output_points": 41}


def solve_cli(tmp_path, capsys, text, *args):
    """Run ``gwpaper solve`` on a case file with ``text``: (status, stderr lines, files left)."""
    case = tmp_path / "case.yaml"
    case.write_text(text)
    out = tmp_path / "out" / "case.nc"
    status = cli.main(["solve", str(case), "-o", str(out), *args])
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    left = sorted(p.name for p in (tmp_path / "out").glob("*")) if (tmp_path / "out").exists() else []
    return status, err, left


@pytest.mark.parametrize("text,status,words", [
    ("vehicles: {count: 0}\n", 2, ["vehicles.count", ">= 1"]),
    ("f_v: '0.1'\n", 2, ["f_v", "expected a number"]),
    ("vehicles: {eta: 1.0e-12}\n", 3, ["solver refused", "vehicles.eta"]),
    ("f_v: 1.0e-9\n", 3, ["solver refused", "f_v"]),
    ("roughness: {dc_L: 1.0e-6}\n", 3, ["solver refused", "roughness.dc_L"]),
    ("output_points: 100000000\n", 4, ["refused", "memory", "GiB", "--force"]),
    ("vehicles: {count: 3000}\n", 4, ["refused", "15012 states", "days"]),
    ("solver: {integrator: ode}\nroughness: {lag: exact}\n", 2,
     ["error: solver.integrator: 'ode' is not allowed with roughness.lag 'exact'; allowed 'magnus'"]),
])
def test_one_line_status_and_no_output(tmp_path, capsys, text, status, words):
    got, err, left = solve_cli(tmp_path, capsys, text)
    assert got == status
    assert len(err) == 1 and "Traceback" not in err[0], err
    assert err[0].startswith(f"gwpaper solve {tmp_path / 'case.yaml'}: ")
    for w in words:
        assert w in err[0]
    assert left == []


def test_time_limit_refuses_with_the_estimate_and_force_overrides(tmp_path, capsys):
    status, err, left = solve_cli(tmp_path, capsys, "output_points: 41\n", "--max-time", "1e-6")
    assert status == 4 and len(err) == 1 and "estimated time" in err[0] and "over the limit" in err[0]
    assert left == []
    status, err, left = solve_cli(tmp_path, capsys, "output_points: 41\n", "--max-time", "1e-6", "--force")
    assert status == 0 and left == ["case.nc"]
    status, err, _ = solve_cli(tmp_path, capsys, "output_points: 41\n", "--max-memory", "lots")
    assert status == 2 and "--max-memory" in err[0]


def _seconds(text: str) -> float:
    """A duration as the resource guard prints it (3 digits: s, min, h, days), in s."""
    value, unit = re.search(r"estimated time ([0-9.e+-]+) (s|min|h|days) over", text).groups()
    return float(value) * {"s": 1.0, "min": 60.0, "h": 3600.0, "days": 86400.0}[unit]


@pytest.mark.parametrize("omega_h, halvings", [(3.0, 2), (30.0, 5)])
def test_the_time_estimate_counts_the_halvings_the_fastest_rate_needs(tmp_path, capsys, omega_h, halvings):
    """Steps of omega_max h = 3 or 30 rad are refined about to 1.1 rad: 2 and 5 halvings
    (ceil log2(omega_max h / 1.1)); the estimate that the guard checks names them and
    covers at least the solve at the finest of those steps."""
    case = load_case({"output_points": 11})
    model = model_from_case(case)
    step = omega_h / model.fastest_rate
    status, err, _ = solve_cli(tmp_path, capsys, f"output_points: 11\nsolver: {{max_step: {step!r}}}\n",
                               "--max-time", "1e-9")
    assert status == 4 and len(err) == 1 and f"and {halvings} halvings of the step" in err[0], err
    cost = resources.solve_cost(model, 11, case["tau_end"], "correlated_noise")
    runs = sum(cost(step / 2**j).seconds for j in range(halvings + 1))  # the first solve and each refined one
    assert _seconds(err[0]) >= runs * (1 - 5e-3), (err[0], runs)


def test_the_reference_integrator_is_estimated_slower_than_magnus(tmp_path, capsys):
    """DOP853 on the n (n + 3) / 2 moment equations: its estimate is far above the Magnus
    solve's of the same case (both refused here by a tiny limit, with their estimates)."""
    estimates = {}
    for integrator in ("magnus", "ode"):
        status, err, _ = solve_cli(tmp_path, capsys, f"output_points: 11\nsolver: {{integrator: {integrator}}}\n",
                                   "--max-time", "1e-9")
        assert status == 4 and len(err) == 1, err
        estimates[integrator] = _seconds(err[0])
    assert estimates["ode"] >= 10 * estimates["magnus"], estimates


def test_limits_from_the_environment(monkeypatch):
    monkeypatch.setenv("GWPAPER_MAX_MEMORY", "512M")
    monkeypatch.setenv("GWPAPER_MAX_SECONDS", "42")
    assert Limits.default() == Limits(512 << 20, 42.0, False)
    monkeypatch.delenv("GWPAPER_MAX_MEMORY")
    assert Limits.default().memory == resources.machine_memory() // 2
    with pytest.raises(InputError, match="GWPAPER_MAX_SECONDS|--max-time"):
        monkeypatch.setenv("GWPAPER_MAX_SECONDS", "-1")
        Limits.default()


def test_a_solve_past_the_time_limit_stops(monkeypatch):
    """The guard's backstop: an estimate that is far too low (here made so) does not let
    a solve run past the limit; it stops with a ResourceError."""
    real = resources.lag_run
    monkeypatch.setattr(resources, "lag_run", lambda *a: resources.Estimate(0.0, 0.0, real(*a).steps, "tiny"))
    with pytest.raises(ResourceError, match="ran past the time limit"):
        gwpaper.solve({"output_points": 2001, "solver": {"max_step": 0.0005}}, limits=Limits(1 << 30, 0.05))


def test_an_unexpected_error_is_one_line_naming_it_and_its_log(tmp_path, capsys, monkeypatch):
    """Exit 1, the exception and where it was raised, and the file holding its traceback."""
    def broken(*a, **k):
        raise TypeError("an example")

    monkeypatch.setenv("GWPAPER_LOG_DIR", str(tmp_path / "logs"))
    monkeypatch.setattr(case_jobs, "solve", broken)
    status, err, left = solve_cli(tmp_path, capsys, "{}\n")
    assert status == 1 and len(err) == 1 and left == []
    assert "internal error: TypeError: an example at test_refusals.py" in err[0]
    log = Path(err[0].split("the traceback is in ")[1].rstrip(")"))
    assert log.parent == tmp_path / "logs"
    text = log.read_text()
    assert "Traceback (most recent call last)" in text and 'raise TypeError("an example")' in text
    monkeypatch.setenv("GWPAPER_TRACEBACK", "1")
    status, err, _ = solve_cli(tmp_path, capsys, "{}\n")
    assert status == 1 and any("Traceback" in line for line in err)


def test_the_traceback_log_falls_back_to_a_folder_that_can_be_written(tmp_path, monkeypatch):
    from gwpaper.errors import traceback_log

    (tmp_path / "file").write_text("")
    monkeypatch.setenv("GWPAPER_LOG_DIR", str(tmp_path / "file" / "logs"))  # cannot be made
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    try:
        raise ValueError("x")
    except ValueError as exc:
        path = traceback_log(exc)
    assert Path(path).parent == tmp_path / "state" / "gwpaper" and "ValueError: x" in Path(path).read_text()


def test_ctrl_c_is_one_line_status_130(tmp_path, capsys, monkeypatch):
    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(case_jobs, "solve", interrupted)
    status, err, left = solve_cli(tmp_path, capsys, "{}\n")
    assert status == 130 and len(err) == 1 and "interrupted" in err[0] and left == []


def test_out_of_memory_anywhere_is_status_4(tmp_path, capsys, monkeypatch):
    """A MemoryError (inside a solve, or before it) is the resource guard's kind: exit 4."""
    def short(*a, **k):
        raise MemoryError("Unable to allocate 361 GiB")

    monkeypatch.setattr(case_jobs, "solve", short)
    status, err, left = solve_cli(tmp_path, capsys, "{}\n")
    assert status == 4 and len(err) == 1 and left == []
    assert ": refused: out of memory (Unable to allocate 361 GiB); reduce the request" in err[0]


def test_montecarlo_samples_must_be_two_or_more():
    """A variance from one sample path is not defined: samples 1 is bad input."""
    with pytest.raises(InputError, match=r"^samples: 1 is out of range; allowed an integer >= 2"):
        gwpaper.solve({"output_points": 11}, method="montecarlo", samples=1)
    for bad in (0, 2.0, True):
        with pytest.raises(InputError, match="^samples: "):
            gwpaper.solve({"output_points": 11}, method="montecarlo", samples=bad)


@pytest.mark.parametrize("error", [
    lambda: np.linalg.solve(np.zeros((2, 2)), np.ones(2)),  # LinAlgError: singular matrix
    lambda: np.ones((3, 2)) + np.ones((2, 3)),  # ValueError: a broadcast bug
    lambda: 1.0 / 0,  # ZeroDivisionError, an ArithmeticError
])
def test_a_numerical_exception_inside_a_method_is_a_bug_not_a_refusal(tmp_path, capsys, monkeypatch, error):
    """Only the methods' own checks refuse (exit 3); a LinAlgError, a ValueError or an
    ArithmeticError raised inside a solve is exit 1, internal error, with its log."""
    from gwpaper.methods import accuracy

    def lag_model(*a, **k):
        error()

    monkeypatch.setenv("GWPAPER_LOG_DIR", str(tmp_path / "logs"))
    monkeypatch.setattr(accuracy, "lag_model", lag_model)
    status, err, left = solve_cli(tmp_path, capsys, "output_points: 11\n")
    assert status == 1 and len(err) == 1 and left == [], err
    assert "internal error:" in err[0] and "solver refused" not in err[0] and "(a bug; the traceback is in" in err[0]
    with pytest.raises(ResourceError, match="out of memory"):
        with solver.numerical_failures():
            raise MemoryError("Unable to allocate 361 GiB")


def _readme_exit_statuses() -> dict[int, str]:
    """The README's exit-status table: status -> kind."""
    text = (ROOT / "README.md").read_text()
    table = text.split("### Exit statuses", 1)[1].split("\n\n")[2]
    rows = [line.split("|")[1:3] for line in table.splitlines()[2:]]
    return {int(status): kind.strip() for status, kind in rows}


def test_every_exit_status_of_the_readme_table(tmp_path, capsys, monkeypatch):
    """Each row of the README's table, produced through the command line: its status and
    its kind in the one line."""
    assert _readme_exit_statuses() == {0: "", 1: "internal error", 2: "error", 3: "solver refused", 4: "refused",
                                       130: "interrupted"}
    monkeypatch.setenv("GWPAPER_LOG_DIR", str(tmp_path / "logs"))
    seen = {}
    scenarios = [("output_points: 11\n", (), None), ("vehicles: {count: 0}\n", (), None),
                 ("vehicles: {eta: 1.0e-12}\n", (), None), ("output_points: 11\n", ("--max-time", "1e-9"), None),
                 ("{}\n", (), RuntimeError("planted")), ("{}\n", (), KeyboardInterrupt())]
    for i, (text, args, exc) in enumerate(scenarios):
        def raising(*a, exc=exc, **k):
            raise exc
        with monkeypatch.context() as m:
            if exc is not None:
                m.setattr(case_jobs, "solve", raising)
            (tmp_path / str(i)).mkdir()
            status, err, left = solve_cli(tmp_path / str(i), capsys, text, *args)
        seen[status] = (err, left == (["case.nc"] if status == 0 else []))
    assert sorted(seen) == [0, 1, 2, 3, 4, 130]
    for status, kind in _readme_exit_statuses().items():
        err, files_as_expected = seen[status]
        assert files_as_expected, status
        assert len(err) == 1, (status, err)
        if kind:
            assert f": {kind}: " in err[0], (status, err)
        else:
            assert err[0].startswith("wrote "), err


@pytest.mark.parametrize("command", ["solve", "convert"])
@pytest.mark.parametrize("where,words", [
    ("/proc/nope/x.out", ["cannot write /proc/nope/x.out", "no file can be made in /proc"]),
    ("/proc/x.out", ["cannot write /proc/x.out", "no file can be made in /proc"]),
    ("DIR", ["is a folder; allowed a file path"]),
    ("FILE/x.out", ["is not a folder"]),
])
def test_a_path_that_cannot_be_written_is_exit_2_naming_it(tmp_path, capsys, command, where, words):
    """The user's path, not a bug: exit 2 and one line naming the path, before any solve."""
    (tmp_path / "FILE").write_text("")
    out = where.replace("DIR", str(tmp_path)).replace("FILE", str(tmp_path / "FILE"))
    status = cli.main([command, str(ROOT / "examples" / "bridge.yaml"), "-o", out])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1, err
    assert ": error: -o/--output: " in err[0] and out in err[0]
    for w in words:
        assert w.replace("DIR", str(tmp_path)) in err[0], err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["FILE"]


def test_a_write_that_fails_midway_is_exit_2_naming_the_path(tmp_path, capsys, monkeypatch):
    """A folder that vanishes or a file system that fills up after the check: the writer's
    OSError becomes the same one line (gwpaper.errors.writing)."""
    def full(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(case_jobs, "write_netcdf", full)
    status, err, left = solve_cli(tmp_path, capsys, "output_points: 11\n")
    assert status == 2 and len(err) == 1 and left == []
    assert err[0].endswith(f"error: -o/--output: cannot write {tmp_path / 'out' / 'case.nc'}: No space left on device")


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_written_files_have_the_mode_the_umask_gives(tmp_path, monkeypatch, umask):
    """gwpaper convert's YAML and gwpaper solve's NetCDF file: 0666 less the umask in force
    when they are written (as a file made by open), not mkstemp's 0600."""
    old = os.umask(umask)
    try:
        assert cli.main(["convert", str(ROOT / "examples" / "bridge.yaml"), "-o", str(tmp_path / "c.yaml")]) == 0
        case = tmp_path / "s.yaml"
        case.write_text("output_points: 11\n")
        assert cli.main(["solve", str(case), "-o", str(tmp_path / "s.nc")]) == 0
        with open(tmp_path / "plain", "w"):
            pass
    finally:
        os.umask(old)
    expected = 0o666 & ~umask
    assert (tmp_path / "plain").stat().st_mode & 0o777 == expected
    for name in ("c.yaml", "s.nc"):
        assert (tmp_path / name).stat().st_mode & 0o777 == expected, name


def _parsers(parser):
    import argparse

    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _parsers(sub)


def test_help_has_no_markup_and_every_option_has_help(capsys):
    """--help of gwpaper and of every subcommand: plain text (no reST ``literals`` or
    :roles:), and every option and argument says what it is."""
    parser = cli.build_parser()
    names = []
    for p in _parsers(parser):
        names.append(p.prog)
        for action in p._actions:
            assert action.help, f"{p.prog} {action.option_strings or action.dest}: no help"
        with pytest.raises(SystemExit):
            p.parse_args(["--help"])
        text = capsys.readouterr().out
        assert "``" not in text and not re.search(r":[a-z]+:`", text), text
    assert names == ["gwpaper", "gwpaper solve", "gwpaper convert", "gwpaper fit", "gwpaper iri", "gwpaper audit"]
    assert cli.plain("The ``gwpaper`` script, :func:`gwpaper.solve`, :mod:`~gwpaper.io.audit`, `x`") == \
        "The gwpaper script, gwpaper.solve, gwpaper.io.audit, x"


@pytest.mark.parametrize("where, data, line", [
    ("case", {"vehicles": {"muu": 0.2}}, "vehicles.muu: unknown key (did you mean 'mu'?); allowed keys ['count',"),
    ("case", {"solver": {"max_stepp": 0.01}}, "solver.max_stepp: unknown key (did you mean 'max_step'?)"),
    ("case", {"zzz": 1}, "zzz: unknown key; allowed keys ['acceleration', 'approach'"),  # nothing close: no guess
    ("physical", {"bridge": {"span_mm": 20.0}}, "bridge.span_mm: unknown key (did you mean 'span_m'?)"),
    ("physical", {"vehicle": {"train": "HSLM-A1", "wheel_mass": 1.0}},
     "vehicle.wheel_mass: unknown key (did you mean 'wheel_mass_kg'?)"),
    ("design", {"trainz": ["HSLM-A1"]}, "design.trainz: unknown key (did you mean 'trains'?); allowed keys"),
])
def test_an_unknown_key_names_the_closest_allowed_one(where, data, line):
    from gwpaper.model.physical import read_physical
    from gwpaper.studies.design import settings

    base = {"bridge": {"spans": 2, "span_m": 20.0, "f1_hz": 7.0, "mass_per_m_kg": 15000.0, "damping": 0.01},
            "vehicle": {"train": "HSLM-A1"}, "speed_kmh": 250.0, "roughness": {"spectrum": "fra:6"}}
    check = {"case": load_case, "physical": lambda d: read_physical({**base, **d}), "design": settings}[where]
    with pytest.raises(InputError) as info:
        check(data)
    assert str(info.value).startswith(line), str(info.value)


def test_require_system_skips_with_the_reason_and_fails_under_ci(monkeypatch):
    """tests/conftest.py's require_system: nothing when the part is there; a skip naming
    it and the reason elsewhere; a failure under GWPAPER_REQUIRE_SYSTEM_TESTS=1 (.ci/run)."""
    from conftest import require_system

    monkeypatch.delenv("GWPAPER_REQUIRE_SYSTEM_TESTS", raising=False)
    assert require_system("the browser test", True, "n/a") is None
    with pytest.raises(pytest.skip.Exception, match="the browser test: no chromium"):
        require_system("the browser test", False, "no chromium")
    monkeypatch.setenv("GWPAPER_REQUIRE_SYSTEM_TESTS", "1")
    assert require_system("the browser test", True, "n/a") is None
    with pytest.raises(pytest.fail.Exception, match="the browser test: no chromium; GWPAPER_REQUIRE_SYSTEM_TESTS=1"):
        require_system("the browser test", False, "no chromium")
    ci = (ROOT / ".ci" / "run").read_text()
    assert "export GWPAPER_REQUIRE_SYSTEM_TESTS=1" in ci and "|| echo" not in ci and "|| true" not in ci
    readme_command = next(line.strip() for line in (ROOT / "README.md").read_text().splitlines()
                          if "pip install -e '.[test]'" in line and line.startswith("    "))
    assert ci.rstrip().splitlines()[-1] == readme_command


# ------------------------------------------------------------------ numbers
SPELLINGS = ["0.1", "1e-1", "1.0e-1", "1E-1", "1.e-1", ".1", "+.1", "+0.1", "10e-2", "0.01e+1", "1_0.0e-2"]


@pytest.mark.parametrize("spelling", SPELLINGS)
def test_every_float_spelling_of_a_case_file(tmp_path, spelling):
    case = tmp_path / "case.yaml"
    case.write_text(f"f_v: {spelling}\nroughness: {{q0_L3: 6.25e-8}}\n")
    c = load_case(case)
    assert c["f_v"] == pytest.approx(0.1, rel=1e-15)
    assert c["roughness"]["q0_L3"] == 6.25e-8


def test_quoted_numbers_stay_strings_and_integers_integers(tmp_path):
    assert load_yaml("a: '1e6'\nb: 12\nc: 1e3\n") == {"a": "1e6", "b": 12, "c": 1000.0}
    case = tmp_path / "case.yaml"
    case.write_text("output_points: 1.01e2\n")
    assert load_case(case)["output_points"] == 101
    case.write_text("f_v: '1e-1'\n")
    with pytest.raises(InputError, match="f_v: expected a number"):
        load_case(case)


def test_config_numbers_read_by_snakemake_as_strings_are_put_back(tmp_path):
    text = "defaults: {f_v: 1e-1, roughness: {dc_L: 2.5e0}}\nstudies:\n  s: {label: '1e6', grid: [{key: f_v, values: [6e-2, 0.08]}]}\n"
    path = tmp_path / "c.yaml"
    path.write_text(text)
    config = yaml.safe_load(text)  # what Snakemake's YAML 1.1 reading gives
    assert config["defaults"]["f_v"] == "1e-1"
    config["defaults"]["roughness"]["dc_L"] = 3.0  # a later --config wins
    assert read_numbers_as_yaml12(config, [path, tmp_path / "missing.yaml"]) == 2
    assert config["defaults"] == {"f_v": 0.1, "roughness": {"dc_L": 3.0}}
    assert config["studies"]["s"]["grid"][0]["values"] == [0.06, 0.08]
    assert config["studies"]["s"]["label"] == "1e6"  # quoted: a string


def test_workflow_config_with_yaml12_numbers_passes_the_schema(tmp_path):
    from test_workflow import FAST, copy_workflow, snakemake

    work = copy_workflow(tmp_path / "repo")
    cfg = yaml.safe_dump({**FAST, "defaults": {"output_points": 101, "roughness": {"q0_L3": 1e-7}},
                          "studies": {"s": {"label": "Numbers", "grid": [{"key": "f_v", "tag": "fv",
                                                                          "values": [0.08, 0.12]}]}}})
    cfg = cfg.replace("output_points: 101", "output_points: 1.01e2").replace("- 0.08", "- 8e-2")
    cfg = cfg.replace("1.0e-07", "1e-7")
    assert "8e-2" in cfg and "1.01e2" in cfg and "q0_L3: 1e-7" in cfg  # strings in YAML 1.1
    (work / "numbers.yaml").write_text(cfg)
    run = snakemake(work, "-n", "--cores", "1", configfile=work / "numbers.yaml")
    assert run.returncode == 0, run.stderr[-2000:]
    assert "results/cases/s/fv0.08.nc" in run.stdout + run.stderr


# ------------------------------------------------------------------ scripts, audit
def test_a_failing_workflow_job_reports_one_line_and_leaves_no_output(tmp_path):
    from test_workflow import copy_workflow, snakemake

    work = copy_workflow(tmp_path / "repo")
    cfg = {"figures": {"chapter2": False}, "response_surface": {"enabled": False},
           "studies": {"stiff": {"label": "A unit too stiff to solve", "base": {"vehicles": {"eta": 1.0e-12}},
                                 "grid": [{"key": "f_v", "tag": "fv", "values": [0.08]}]}}}
    (work / "bad.yaml").write_text(yaml.safe_dump(cfg))
    run = snakemake(work, "--cores", "1", "results/cases/stiff/fv0.08.nc", configfile=work / "bad.yaml")
    assert run.returncode != 0
    line = "rule solve_stiff_0 (study=stiff, case=fv0.08): solver refused: no step tried"
    logs = list((work / "results" / "logs").rglob("*.log"))
    text = "".join(p.read_text() for p in logs)
    assert line in text and "Traceback" not in text, text
    assert line in run.stderr
    assert not list((work / "results" / "cases").rglob("*.nc"))


def test_a_bug_in_a_workflow_script_is_exit_1_with_its_traceback_in_the_jobs_log(tmp_path):
    """gwpaper.errors.report_to_log: an unexpected exception in a Snakemake script is one line
    on the console and in the job's log, naming that log, which holds the traceback."""
    log = tmp_path / "job.log"
    script = tmp_path / "job.py"
    script.write_text(
        "import types\n"
        "from gwpaper.errors import report_to_log\n"
        f"snakemake = types.SimpleNamespace(log=[{str(log)!r}], rule='tables', wildcards={{'id': 'table-3.2'}})\n"
        "report_to_log(snakemake)\n"
        "print('started')\n"
        "def broken():\n"
        "    return {}['missing']\n"
        "broken()\n")
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    line = f"rule tables (id=table-3.2): internal error: KeyError: 'missing' at job.py:7 (a bug; the traceback is in {log})"
    assert run.returncode == 1 and run.stderr.strip() == line, run.stderr
    text = log.read_text()
    assert text.startswith("started\n") and "Traceback (most recent call last)" in text and "in broken" in text
    assert text.rstrip().endswith(line)


def test_audit_of_a_bad_provenance_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "provenance.json"
    for text in ("not json", '{"cells": [{"value": "1"}]}', "[1, 2]"):
        bad.write_text(text)
        assert cli.main(["audit", str(bad), "--no-html"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("gwpaper audit: error: provenance:")


# ------------------------------------------------------------------ progress
def test_progress_lines_in_a_log_and_silence_for_short_runs(monkeypatch):
    monkeypatch.delenv("GWPAPER_PROGRESS", raising=False)
    log = io.StringIO()
    with progress.task("solve x", 100, stream=log, delay=0.0):
        for _ in range(100):
            progress.advance(1)
    lines = log.getvalue().splitlines()
    assert 10 <= len(lines) <= 12  # every tenth, and the end
    assert lines[-1].startswith("solve x [####################] 100%")
    assert all(line.startswith("solve x [") for line in lines)
    quiet = io.StringIO()
    with progress.task("solve y", 100, stream=quiet):  # the default delay: a short run says nothing
        progress.advance(100)
    assert quiet.getvalue() == ""


def test_a_solve_shows_its_progress_on_stderr(tmp_path):
    case = tmp_path / "case.yaml"
    case.write_text("output_points: 401\n")
    env = {**os.environ, "GWPAPER_PROGRESS": "1", "OPENBLAS_NUM_THREADS": "1"}
    run = subprocess.run([sys.executable, "-m", "gwpaper.cli", "solve", str(case), "-o", str(tmp_path / "o.nc")],
                         capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0, run.stderr
    lines = run.stderr.splitlines()
    assert any(line.startswith(f"solve {case}: solve [") and "100%" in line for line in lines), lines
    assert any(line.startswith(f"solve {case}: error estimate, steps doubled [") for line in lines)
    assert lines[-1] == f"wrote {tmp_path / 'o.nc'}"


@pytest.mark.parametrize("modes", [6, 20, 30])
def test_predicted_halvings_are_the_refinements_the_error_estimate_asks_for(modes):
    """The up-front estimate's halvings (from the fastest rate) against the refinements a
    solve really makes (from its a-posteriori error estimate): 0, 2 and 3."""
    case = load_case({"beam": {"modes": modes}})
    model = solver.model_from_case(case)
    predicted = resources.expected_halvings(model, case["output_points"], case["tau_end"],
                                            case["solver"]["max_step"])
    ds = gwpaper.solve(case)
    assert predicted == int(ds.attrs["step_refinements"]) == {6: 0, 20: 2, 30: 3}[modes]
