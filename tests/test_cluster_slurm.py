"""The SLURM profile on a real one-node SLURM cluster, through the official executor plugin.

The module starts munged, slurmctld and slurmd (its own slurm.conf, munge key, spool and
state folders in a temporary directory; loopback only, no accounting database), runs a
small study (four cases, one figure, one table, a two-bridge moving-force envelope, the
report and its audit) through
workflow/profiles/slurm, and compares it with a local run of the same config: the same
files, every data variable of every dataset equal, and every job a SLURM job that the
controller saw complete with the profile's memory and time limit. Every daemon is stopped
by its process id when the module ends, also when a test fails or on Ctrl-C.

Needs root and the Debian packages slurm-wlm and munge (.ci/run installs them); skips
with the reason otherwise, and fails instead under GWPAPER_REQUIRE_SYSTEM_TESTS=1 (CI).
"""
from __future__ import annotations

import importlib.util
import os
import re
import shutil
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import pytest
import xarray as xr
import yaml

from conftest import require_system
from test_workflow import copy_workflow, job_counts, snakemake, write_config

PROFILE = Path(__file__).resolve().parents[1] / "workflow" / "profiles" / "slurm" / "config.yaml"
PROGRAMS = ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue", "srun", "sinfo",
           "scancel")

# Four cases, one figure (surface change, the repository's entry), one table (the study's
# default peak table), a two-bridge EN 1991-2 envelope (two trains as moving forces at
# 240-260 km/h: per bridge its envelope and its outputs), the report and its audit: twelve
# jobs in four dependency levels.
ENVELOPE = {"trains": ["HSLM-A1", "HSLM-A3"], "speeds_kmh": {"start": 240.0}, "models": {"forces": {}},
            "bridges": {"paper": {"modes": 2, "line_speed_kmh": 216.7},
                        "short-span": {"bridge": {"spans": 1, "span_m": 15.0, "f1_hz": 8.0, "mass_per_m_kg": 12000.0,
                                                  "damping": 0.015}, "modes": 2, "line_speed_kmh": 216.7}}}
SMALL = {
    "defaults": {"output_points": 51},
    "figures": {"chapter2": False},
    "report": {"pdf": "off"},
    "response_surface": {"enabled": False},
    "design": ENVELOPE,
    "studies": {
        "surface_change": {
            "label": "Sudden change from a smooth to a rough surface",
            "base": {"f_v": 0.08, "vehicles": {"length": 0.5}},
            "grid": [
                {"key": "approach", "name": "approach", "values": ["smooth", "rough"]},
                {"key": "vehicles.f_c", "tag": "fc", "values": [0.02, 0.08]},
            ],
            "figures": yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "config.yaml")
                                      .read_text())["studies"]["surface_change"]["figures"],
        }
    },
}
TARGETS = ["report/audit.txt"]  # pulls in every other job


def _which(name: str) -> str | None:
    # the daemons live in /usr/sbin, which a user's PATH may lack
    path = os.pathsep.join([os.environ.get("PATH", ""), "/usr/sbin", "/sbin"])
    return shutil.which(name, path=path)


def _skip_reason() -> str | None:
    if os.name != "posix" or os.geteuid() != 0:
        return "starting slurmctld, slurmd and munged needs root"
    missing = [d for d in PROGRAMS if _which(d) is None]
    if missing:
        return f"needs the Debian packages slurm-wlm and munge (missing: {', '.join(missing)})"
    try:
        import pwd
        pwd.getpwnam("munge")
    except KeyError:
        return "no 'munge' user (installed with the munge package)"
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return "needs snakemake-executor-plugin-slurm (pip install -e '.[test]')"
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """munged + slurmctld + slurmd, each a child process of this one, in ``root``."""

    def __init__(self, root: Path):
        self.root = root
        self.procs: dict[str, subprocess.Popen] = {}
        self.conf = root / "slurm.conf"
        self.env = {**os.environ, "SLURM_CONF": str(self.conf)}

    def start(self) -> None:
        r = self.root
        munge = r / "munge"  # munged checks: owned by munge, traversable by all, key 0400
        munge.mkdir()
        shutil.chown(munge, "munge", "munge")
        key = munge / "munge.key"
        subprocess.run([_which("mungekey"), "--create", f"--keyfile={key}"], check=True,
                       user="munge")
        key.chmod(0o400)
        sock = munge / "munge.socket"
        self._spawn("munged", [_which("munged"), "--foreground", f"--socket={sock}",
                               f"--key-file={key}", f"--log-file={munge / 'munged.log'}",
                               f"--pid-file={munge / 'munged.pid'}",
                               f"--seed-file={munge / 'munged.seed'}"],
                    user="munge", group="munge", extra_groups=[])
        self._wait(lambda: sock.exists(), "munged socket", "munged")

        for d in ("state", "spool", "log"):
            (r / d).mkdir()
        host = socket.gethostname().split(".")[0]
        # slurmd -C: this machine's CPUs, sockets, cores and memory as slurmd sees them
        node = subprocess.run([_which("slurmd"), "-C"], capture_output=True, text=True,
                              check=True).stdout.splitlines()[0]
        node = re.sub(r"^NodeName=\S+", f"NodeName={host} NodeAddr=127.0.0.1", node)
        self.conf.write_text(f"""\
ClusterName=gwpaper-test
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={sock}
StateSaveLocation={r / 'state'}
SlurmdSpoolDir={r / 'spool'}
SlurmctldPidFile={r / 'slurmctld.pid'}
SlurmdPidFile={r / 'slurmd.pid'}
SlurmctldLogFile={r / 'log' / 'slurmctld.log'}
SlurmdLogFile={r / 'log' / 'slurmd.log'}
# no cgroups in containers; no accounting database (status through squeue)
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# finished jobs stay visible to squeue for 5 minutes (the plugin's status check)
MinJobAge=300
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
{node} State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
        self._spawn("slurmctld", [_which("slurmctld"), "-D"])
        self._spawn("slurmd", [_which("slurmd"), "-D"])
        self._wait(lambda: self.query("sinfo", "-h", "-o", "%T").strip() == "idle",
                   "node idle", "slurmctld", "slurmd")

        # The plugin's job step (snakemake-executor-plugin-slurm-jobstep 0.6) drops every
        # SLURM_* variable but the job's ids before its srun, SLURM_CONF included, so srun
        # inside a job finds only /etc/slurm/slurm.conf or a configless slurmd. This
        # cluster's config is private, so the jobs' srun gets it back here; the test's
        # jobs reach the real srun with the real slurmd.
        shim = r / "bin"
        shim.mkdir()
        (shim / "srun").write_text(
            f'#!/bin/sh\nSLURM_CONF={self.conf} exec {_which("srun")} "$@"\n')
        (shim / "srun").chmod(0o755)
        self.env["PATH"] = f"{shim}{os.pathsep}{self.env['PATH']}"

    def _spawn(self, name, cmd, **kw):
        out = open(self.root / f"{name}.out", "w")
        self.procs[name] = subprocess.Popen(cmd, env=self.env, stdout=out,
                                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                            **kw)
        out.close()

    def _wait(self, ready, what, *names, timeout=30.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            dead = [n for n in names if self.procs[n].poll() is not None]
            if dead:
                break
            try:
                if ready():
                    return
            except (subprocess.CalledProcessError, subprocess.TimeoutExpired):
                pass
            time.sleep(0.3)
        raise RuntimeError(f"SLURM test cluster: no {what}" + (f" ({', '.join(dead)} exited)"
                           if dead else f" after {timeout:.0f} s") + "\n" + self.logs())

    def query(self, *cmd) -> str:
        return subprocess.run(cmd, env=self.env, capture_output=True, text=True, check=True,
                              timeout=30).stdout

    def logs(self) -> str:
        parts = []
        for f in sorted([*self.root.glob("*.out"), *self.root.glob("log/*.log")]):
            parts.append(f"--- {f.name}\n" + "\n".join(f.read_text().splitlines()[-15:]))
        return "\n".join(parts)

    def stop(self) -> None:
        """Cancel what is left of the jobs, then stop the daemons by process id."""
        if "slurmctld" in self.procs and self.procs["slurmctld"].poll() is None:
            subprocess.run(["scancel", "--user", "root"], env=self.env, capture_output=True,
                           timeout=30)
            end = time.monotonic() + 20
            while time.monotonic() < end:
                try:
                    if not self.query("squeue", "-h", "-t", "PD,R,CG", "-o", "%i").strip():
                        break
                except (subprocess.CalledProcessError, subprocess.TimeoutExpired):
                    break
                time.sleep(0.5)
        for name in ("slurmd", "slurmctld", "munged"):
            proc = self.procs.pop(name, None)
            if proc is None or proc.poll() is not None:
                continue
            proc.terminate()
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=15)


@pytest.fixture(scope="module")
def cluster():
    reason = _skip_reason()
    require_system("the SLURM cluster test", reason is None, reason or "")
    # not under pytest's tmp_path: munged (user munge) must reach its socket's folder,
    # and pytest's temporary root is root-only
    root = Path(tempfile.mkdtemp(prefix="gwpaper-slurm-"))
    root.chmod(0o755)
    c = Cluster(root)
    try:
        c.start()
        with pytest.MonkeyPatch.context() as mp:
            # snakemake(), sbatch and squeue see this cluster; restored at the end
            for k in ("SLURM_CONF", "PATH"):
                mp.setenv(k, c.env[k])
            yield c
    finally:  # also on a failed start, a failed test or KeyboardInterrupt
        c.stop()
        shutil.rmtree(root, ignore_errors=True)


def _same_study(work: Path) -> None:
    # The study is the config file itself: Snakemake 9.27 does not hand
    # --replace-workflow-config to cluster jobs, which would then see config/config.yaml
    # merged under the study (the report job then asks for tables the study lacks).
    write_config(work / "config" / "config.yaml", SMALL)


@pytest.fixture(scope="module")
def runs(cluster, tmp_path_factory):
    local = copy_workflow(tmp_path_factory.mktemp("local") / "repo")
    _same_study(local)
    run = snakemake(local, "--cores", "2", *TARGETS)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]

    work = copy_workflow(tmp_path_factory.mktemp("slurm") / "repo")
    _same_study(work)
    start = time.monotonic()
    run = snakemake(work, "--profile", "workflow/profiles/slurm",
                    # no accounting database here: squeue answers the status checks
                    "--slurm-status-command", "squeue",
                    "--slurm-init-seconds-before-status-checks", "1",
                    "--slurm-keep-successful-logs", *TARGETS, timeout=600)
    elapsed = time.monotonic() - start
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-5000:] + "\n" + cluster.logs()
    print(f"SLURM run: {elapsed:.1f} s")
    return local, work, out


def _files(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for d in ("results", "report") if (root / d).exists()
            for p in (root / d).rglob("*") if p.is_file()}


def test_the_slurm_run_makes_every_file_of_the_local_run(runs):
    local, work, _ = runs
    made, expected = _files(work), _files(local)
    # the SLURM run adds its own job logs and nothing else
    slurm_logs = {f for f in made if f.startswith("results/logs/slurm/")}
    assert slurm_logs and made - slurm_logs == expected
    assert len([f for f in expected if f.startswith("results/cases/") and f.endswith(".nc")]) == 4
    assert len([f for f in expected if re.match(r"results/figures/[^/]+\.png$", f)]) == 3
    assert "results/tables/table-F-surface-change.json" in expected
    for bridge in ENVELOPE["bridges"]:
        for f in (f"results/design/{bridge}/envelope.nc", f"results/tables/table-R-envelope-{bridge}.json",
                  f"results/figures/fig-R-envelope-{bridge}.png"):
            assert f in expected, f
    assert "Bridge short-span" in (work / "report" / "index.html").read_text()
    for f in ("report/index.html", "report/provenance.json", "report/audit.txt"):
        assert f in made and (work / f).stat().st_size > 0, f
    for f in expected:
        if f.startswith(("results/figures/", "results/tables/")):
            assert (work / f).stat().st_size > 0, f


def test_every_dataset_equals_the_local_run(runs):
    local, work, _ = runs
    datasets = sorted(f for f in _files(local) if f.endswith(".nc"))
    assert len(datasets) == 6  # the four cases and the two bridges' envelopes
    for f in datasets:
        with xr.open_dataset(local / f) as a, xr.open_dataset(work / f) as b:
            assert a.data_vars, f
            xr.testing.assert_equal(b, a)  # every variable and coordinate, exactly


def _profile_resources(rule: str) -> dict:
    """The profile's resources of a rule; a job of cases (solve_<study>_<k>) sets its own memory."""
    profile = yaml.safe_load(PROFILE.read_text())
    res = {**profile["default-resources"], **profile.get("set-resources", {}).get(rule, {})}
    if rule.startswith("solve_"):
        cases = (PROFILE.parents[2] / "rules" / "cases.smk").read_text()
        res["mem_mb"] = int(re.search(r"mem_mb=(\d+)", cases).group(1))
    return res


def test_every_job_was_a_slurm_job_with_the_profiles_resources(runs, cluster):
    _, work, out = runs
    total = job_counts(out)  # the plan: rule -> jobs
    submitted = re.findall(r"Job \d+ has been submitted with SLURM jobid (\d+) \(log: (\S+)\)\.",
                           out)
    assert sum(total.values()) == 9 and len(submitted) == 9, (total, submitted)  # the 4 cases in one job
    # squeue still knows finished jobs (MinJobAge): state, Snakemake's comment, the
    # memory and time limit sbatch was given
    lines = cluster.query("squeue", "-h", "--states=all", "-j", ",".join(j for j, _ in submitted),
                          "-o", "%i|%T|%k|%m|%l|%C").split()
    jobs = {line.split("|")[0]: line.split("|")[1:] for line in lines}
    assert set(jobs) == {j for j, _ in submitted}
    rules = {}
    for jobid, log in submitted:
        state, comment, mem, limit, cpus = jobs[jobid]
        rule = re.match(r"rule_([A-Za-z0-9_]+?)(?:_wildcards_.*)?$", comment).group(1)
        rules[rule] = rules.get(rule, 0) + 1
        res = _profile_resources(rule)
        assert state == "COMPLETED", (jobid, rule, state)
        assert mem == f"{res['mem_mb']}M" and limit == f"{res['runtime']}:00" and cpus == "1", \
            (rule, mem, limit, cpus)
        # the job's own SLURM log: the job step ran the rule on the node
        log = Path(log)
        assert log.is_relative_to(work / "results" / "logs" / "slurm"), log
        text = log.read_text()
        assert f"rule {rule}:" in text and "1 of 1 steps (100%) done" in text, text[-2000:]
    assert rules == total, rules
