"""oilsph from Python: the same run as the CLI bit for bit, typed errors with the key, numpy
views of the current state, and studies run locally and on Ray writing the same summary.

The CLI binary is ``$OILSPH_BIN``, else ``target/release/oilsph`` (``cargo build
--release`` makes it; ``.ci/run`` runs these tests after ``cargo test --release``).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import oilsph
import oilsph.study

ROOT = Path(__file__).resolve().parents[2]
DAM_BREAK = ROOT / "cases" / "dam_break_2d.toml"
# Coarse and short: 5,000 particles, about 200 steps.
COARSE = ["resolution.dx=0.02", "time.end=0.03", "output.interval=0.01",
          "output.diagnostics_interval=0.005"]


def cli():
    exe = os.environ.get("OILSPH_BIN") or str(ROOT / "target" / "release" / "oilsph")
    if not Path(exe).exists():
        pytest.fail(f"{exe}: no oilsph binary (run `cargo build --release`, or set OILSPH_BIN)")
    return exe


def coarse_case():
    return oilsph.Case.load(DAM_BREAK, COARSE)


def test_the_package_imports_with_its_version():
    assert oilsph.__version__.count(".") == 2
    assert issubclass(oilsph.CaseError, oilsph.OilsphError)
    assert issubclass(oilsph.UnstableError, oilsph.OilsphError)


def test_a_python_run_writes_the_same_diagnostics_as_the_cli_bit_for_bit(tmp_path):
    sim = oilsph.Simulation(coarse_case(), out=tmp_path / "py", threads=2)
    # In pieces (a step, a pause, the rest) to show that pausing changes nothing.
    assert sim.step() is None
    assert sim.run(until=0.011) == "paused"
    assert sim.run() == "completed"
    args = [cli(), "run", str(DAM_BREAK), "--out", str(tmp_path / "cli"), "--quiet",
            "--threads", "1"]
    for s in COARSE:
        args += ["--set", s]
    subprocess.run(args, check=True)
    for f in ["diagnostics.csv", "snapshots.pvd", "snap_00003.vtu"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    # The in-memory table is the file's.
    d = sim.diagnostics_table()
    rows = (tmp_path / "cli" / "diagnostics.csv").read_text().splitlines()
    assert len(d["t"]) == len(rows) - 1
    last = [float(x) for x in rows[-1].split(",")]
    assert d["kinetic_energy"][-1] == last[rows[0].split(",").index("kinetic_energy")]


def test_bad_input_raises_case_error_naming_the_key():
    case = coarse_case()
    with pytest.raises(oilsph.CaseError) as e:
        case.set("physics.artificial_viscosity", -1.0)
    assert e.value.key == "physics.artificial_viscosity"
    assert e.value.file.endswith("dam_break_2d.toml")
    assert e.value.fix
    with pytest.raises(oilsph.CaseError) as e:
        case.set("time.cfl", "fast")
    assert e.value.key == "time.cfl"
    # A refused value leaves the case as it was.
    assert case.overrides == COARSE
    with pytest.raises(oilsph.CaseError) as e:
        oilsph.Case.load(ROOT / "cases" / "no_such_case.toml")
    assert "no_such_case.toml" in e.value.file and e.value.key is None
    with pytest.raises(oilsph.CaseError) as e:
        case.set("phases", {"x": object()})
    assert "cannot write" in str(e.value)


def test_check_reports_as_a_dict(tmp_path):
    r = coarse_case().check()
    assert r["particles"] == r["fluid"] + r["boundary"] > 1000
    assert r["stable"] and r["dt"] > 0 and r["phases"][0]["name"] == "water"
    assert r["memory_estimate_bytes"] > 0


def test_numpy_views_share_memory_and_see_the_state_after_step(tmp_path):
    sim = oilsph.Simulation(coarse_case(), out=tmp_path / "views", threads=1)
    p = sim.particles
    x0 = p.position
    assert x0.shape == (len(p), 2) and x0.dtype == np.float64
    assert not x0.flags.writeable and not x0.flags.owndata
    with pytest.raises(ValueError):
        x0[0, 0] = 1.0
    before = x0.copy()
    sim.run(until=0.005)  # stops at the first step past a diagnostics time
    x, m, kind, phase = p.position, p.mass, p.kind, p.phase
    fluid = (kind == 0) & (phase == 0)
    assert not np.array_equal(before[fluid], x[fluid]) or not np.array_equal(
        p.id, np.arange(len(p)))
    # The view is the state the last diagnostics row was computed from.
    d = sim.diagnostics_table()
    assert d["t"][-1] == sim.time
    xc = (m[fluid] * x[fluid, 0]).sum() / m[fluid].sum()
    assert abs(xc - d["water_xc"][-1]) < 1e-12
    v = p.velocity
    ke = 0.5 * (m[kind == 0] * (v[kind == 0] ** 2).sum(axis=1)).sum()
    assert abs(ke - d["kinetic_energy"][-1]) <= 1e-9 * ke
    assert sim.phases == ["water"] and len(sim.bodies) >= 1
    assert sim.removed["count"] == 0 and sim.removed["mass_per_phase"] == {"water": 0.0}


def test_a_particle_thrown_out_of_the_domain_is_removed_and_counted(tmp_path):
    # A tank with a blob of 2 x 2 particles thrown out through the top of the domain.
    case = oilsph.Case.load(ROOT / "crates" / "oilsph" / "tests" / "data" / "splash.toml")
    sim = oilsph.Simulation(case, out=tmp_path / "thrown", threads=1)
    n = len(sim.particles)
    assert sim.run() == "completed"
    r = sim.removed
    assert r["count"] == 4 and len(sim.particles) == n - 4
    assert [e["side"] for e in r["first"]] == ["top"] * 4
    assert abs(r["mass_per_phase"]["water"] - 4 * 1000.0 * 0.05 ** 2) < 1e-9


def test_close_leaves_a_folder_the_cli_resumes(tmp_path):
    out = tmp_path / "resumable"
    with oilsph.Simulation(coarse_case(), out=out) as sim:
        sim.run(until=0.01)
    args = [cli(), "run", str(DAM_BREAK), "--out", str(out), "--resume", "--quiet"]
    for s in COARSE:
        args += ["--set", s]
    subprocess.run(args, check=True)
    ref = oilsph.Simulation(coarse_case(), out=tmp_path / "straight")
    ref.run()
    assert (out / "diagnostics.csv").read_bytes() == (
        tmp_path / "straight" / "diagnostics.csv").read_bytes()


STUDY = """
name = "py_study"
base = "{base}"
set = {set}

[[variants]]
name = "alpha_low"
set = ["physics.artificial_viscosity=0.02"]

[[variants]]
name = "alpha_high"
set = ["physics.artificial_viscosity=0.08"]

[[metrics]]
name = "ke_end"
file = "diagnostics.csv"
column = "kinetic_energy"
"""


def write_study(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(STUDY.format(base=DAM_BREAK, set=str(COARSE).replace("'", '"')))
    return path


def test_a_study_runs_locally_from_python(tmp_path):
    path = write_study(tmp_path)
    plan = oilsph.study.plan(path, tmp_path / "local")
    assert [v["name"] for v in plan["variants"]] == ["alpha_low", "alpha_high"]
    states = oilsph.study.run(path, out=tmp_path / "local", jobs=2, threads=2,
                              pictures=False)
    assert states == {"alpha_low": "completed", "alpha_high": "completed"}
    summary = (tmp_path / "local" / "summary.csv").read_text().splitlines()
    assert summary[0].startswith("variant,status,ke_end") and len(summary) == 3
    with pytest.raises(oilsph.StudyError):
        oilsph.study.run(path, out=tmp_path / "local", only=["nothing*"])


def test_study_overrides_apply_to_every_variant_after_the_study_s_own(tmp_path):
    path = write_study(tmp_path)
    plan = oilsph.study.plan(path, tmp_path / "coarse", overrides=["resolution.dx=0.04"])
    assert plan["overrides"] == ["resolution.dx=0.04"]
    for v in plan["variants"]:
        assert v["overrides"][-1] == "resolution.dx=0.04"
        assert "dx = 0.04" in open(v["case_file"]).read()
    assert oilsph.study.main(["plan", str(path), "--out", str(tmp_path / "cli"), "--dx",
                              "0.04", "--set", "time.end=0.01"]) == 0
    plan = json.loads((tmp_path / "cli" / "plan.json").read_text())
    assert plan["overrides"] == ["resolution.dx=0.04", "time.end=0.01"]
    with pytest.raises(oilsph.StudyError, match="KEY=VALUE"):
        oilsph.study.plan(path, tmp_path / "bad", overrides=["resolution"])
    # Planned again without them, a folder keeps its overrides; [] plans the study as
    # written, and the folder's runs (none here) would then be of another case.
    assert oilsph.study.plan(path, tmp_path / "coarse")["overrides"] == ["resolution.dx=0.04"]
    assert oilsph.study.main(["plan", str(path), "--out", str(tmp_path / "cli")]) == 0
    plan = json.loads((tmp_path / "cli" / "plan.json").read_text())
    assert plan["overrides"] == ["resolution.dx=0.04", "time.end=0.01"]
    assert oilsph.study.plan(path, tmp_path / "coarse", overrides=[])["overrides"] == []
    assert oilsph.study.main(["plan", str(path), "--out", str(tmp_path / "cli"),
                              "--no-overrides"]) == 0
    plan = json.loads((tmp_path / "cli" / "plan.json").read_text())
    assert plan["overrides"] == []


def test_the_ray_executor_says_how_to_install_ray(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(oilsph.study.ExecutorError, match="pip install"):
        oilsph.study.run(write_study(tmp_path), executor="ray", out=tmp_path / "s")
    with pytest.raises(oilsph.study.ExecutorError, match="local, ray"):
        oilsph.study.run(write_study(tmp_path), executor="dask", out=tmp_path / "s")


def test_a_two_variant_study_on_ray_writes_the_local_summary(tmp_path):
    ray = pytest.importorskip("ray")
    path = write_study(tmp_path)
    oilsph.study.run(path, out=tmp_path / "local", jobs=2, threads=2, pictures=False)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        states = oilsph.study.run(path, executor="ray", out=tmp_path / "ray", threads=1,
                                  pictures=False)
        assert states == {"alpha_low": "completed", "alpha_high": "completed"}
        local = (tmp_path / "local" / "summary.csv").read_bytes()
        assert (tmp_path / "ray" / "summary.csv").read_bytes() == local
        for v in ["alpha_low", "alpha_high"]:
            d = "runs/" + v + "/diagnostics.csv"
            assert (tmp_path / "ray" / d).read_bytes() == (tmp_path / "local" / d).read_bytes()
        # A rerun skips the finished variants: their files stay as they are.
        stamp = (tmp_path / "ray" / "runs" / "alpha_low" / "run.json").stat().st_mtime_ns
        oilsph.study.run(path, executor="ray", out=tmp_path / "ray", pictures=False)
        assert (tmp_path / "ray" / "runs" / "alpha_low" / "run.json").stat().st_mtime_ns == stamp
        # A variant that cannot run (its folder is a file) is tried twice, then marked
        # failed; the other variant runs.
        (tmp_path / "bad" / "runs").mkdir(parents=True)
        (tmp_path / "bad" / "runs" / "alpha_high").write_text("not a folder")
        states = oilsph.study.run(path, executor="ray", out=tmp_path / "bad", pictures=False)
        assert states == {"alpha_low": "completed", "alpha_high": "failed"}
        log = (tmp_path / "bad" / "failures.log").read_text().splitlines()
        assert len(log) == 2 and all(line.startswith("alpha_high on ") for line in log)
    finally:
        ray.shutdown()


def test_the_cli_runs_a_study_on_ray_through_python(tmp_path):
    pytest.importorskip("ray")
    path = write_study(tmp_path)
    env = dict(os.environ, OILSPH_PYTHON=sys.executable, RAY_ENABLE_UV_RUN_RUNTIME_ENV="0")
    r = subprocess.run([cli(), "study", "run", str(path), "--out", str(tmp_path / "cli_ray"),
                        "--executor", "ray", "--no-pictures", "--set", "time.end=0.02"],
                       env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "cli_ray" / "summary.csv").read_text().count("completed") == 2
    # The command line's overrides reach the Ray executor's plan and runs.
    plan = json.loads((tmp_path / "cli_ray" / "plan.json").read_text())
    assert plan["overrides"] == ["time.end=0.02"]
    run = json.loads((tmp_path / "cli_ray" / "runs" / "alpha_low" / "run.json").read_text())
    assert run["case"]["time"]["end"] == 0.02
    env["OILSPH_PYTHON"] = "/nonexistent/python"
    r = subprocess.run([cli(), "study", "run", str(path), "--executor", "ray"], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 2 and "OILSPH_PYTHON" in r.stderr


def test_ctrl_c_raises_keyboard_interrupt_after_a_checkpoint(tmp_path):
    import signal
    import threading
    case = coarse_case()
    case.set("time.end", 0.1)
    sim = oilsph.Simulation(case, out=tmp_path / "int", threads=1)
    # Python's own Ctrl-C handler, also where this process was started with SIGINT ignored
    # (a background job of a script, as CI may be).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        with pytest.raises(KeyboardInterrupt):
            sim.run()
    finally:
        signal.signal(signal.SIGINT, previous)
    t = sim.time
    assert 0 < t < 0.1 and (tmp_path / "int" / "checkpoint.bin").exists()
    # The run goes on from where it stopped, and ends as one never interrupted.
    assert sim.run() == "completed"
    ref = oilsph.Simulation(case, out=tmp_path / "straight", threads=2)
    ref.run()
    assert (tmp_path / "int" / "diagnostics.csv").read_bytes() == (
        tmp_path / "straight" / "diagnostics.csv").read_bytes()


def test_a_validation_runs_from_python_as_the_cli_runs_it(tmp_path):
    names = [n for n, _ in oilsph.validations()]
    assert "poiseuille" in names and "dam_break" in names
    r = oilsph.validate("poiseuille", out=tmp_path / "py", quick=True)
    assert r["name"] == "poiseuille" and r["pass"] is True
    assert r["compared_with_expected"] is True and r["drift"] == []
    assert Path(r["report"]).read_text().startswith("# Validation `poiseuille`: PASS")
    subprocess.run([cli(), "validate", "poiseuille", "--quick", "--quiet", "--out",
                    str(tmp_path / "cli")], check=True, stdout=subprocess.DEVNULL)
    import json
    c = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    assert [m["value"] for m in c["metrics"]] == [m["value"] for m in r["metrics"]]
    with pytest.raises(oilsph.OilsphError, match="known validations: dam_break"):
        oilsph.validate("no_such_validation")
