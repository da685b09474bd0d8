"""The Python module against the command line (issue 16). Run by CTest (python_module, label
slow) with PYTHONPATH at build-dir/python, AFMSHELL_BIN and AFM_SOURCE_DIR set."""
import ast
import csv
import json
import math
import os
import pathlib
import subprocess
import sys
import tomllib

import numpy as np
import pytest

import afmshell

SOURCE = pathlib.Path(os.environ.get("AFM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
AFMSHELL = os.environ.get("AFMSHELL_BIN", str(SOURCE / "build" / "afmshell"))
DEFINITY = SOURCE / "cases" / "definity_fig7.toml"
IMPORT_DATA = SOURCE / "tests" / "data" / "import"
# Short curves with the faster integrator keep the suite within seconds; the comparisons are
# between two runs of the same computation, so the physics does not need the full curve.
FAST = dict(points=12, integrator="odeint")


def cli(*args, cwd):
    return subprocess.run([AFMSHELL, *map(str, args)], cwd=cwd, capture_output=True, text=True)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def g10(x):
    return "%.10g" % x


def without(record, *keys):
    """`record` without `keys` at any depth (timings differ between two runs of one computation)."""
    if isinstance(record, dict):
        return {k: without(v, *keys) for k, v in record.items() if k not in keys}
    if isinstance(record, list):
        return [without(v, *keys) for v in record]
    return record


def but(record, *keys):
    """`record` without its top-level `keys`."""
    return {k: v for k, v in record.items() if k not in keys}


@pytest.fixture(scope="module")
def definity():
    return afmshell.Case.from_file(str(DEFINITY))


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    """"Measured" Definity curves to 150 nm as two-column CSVs (the CLI and the module read the
    same files), 31 rows: noisy.csv with 1% noise of F_max, offset.csv with a force offset of 8%
    of F_max as well."""
    case = afmshell.Case.from_file(str(DEFINITY))
    c = afmshell.curve(case, points=30, integrator="odeint", max_deformation="150 nm")
    fmax = c["force_N"].max()
    noisy = c["force_N"] + np.random.default_rng(3).normal(0, 0.01 * fmax, c["force_N"].size)
    folder = tmp_path_factory.mktemp("measured")
    for name, force in (("noisy.csv", noisy), ("offset.csv", noisy + 0.08 * fmax)):
        with open(folder / name, "w") as f:
            f.write("delta_c_m,force_N\n")
            for d, F in zip(c["delta_c_m"], force):
                f.write(f"{d:.10g},{F:.10g}\n")
    return folder


def test_curve_is_the_cli_curve_csv(definity, tmp_path):
    """Same columns, in order, and the same numbers as curve.csv after its formatting."""
    r = cli("curve", DEFINITY, "--points", 12, "--integrator", "odeint", "--derivatives", "bending_modulus",
            "--no-plot", "-q", "--out", tmp_path / "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(tmp_path / "out" / "curve.csv")

    c = afmshell.curve(definity, derivatives=["bending_modulus"], **FAST)
    names = [k for k in c if k != "metadata"]
    assert names == header
    assert names[-1] == "dF_dbending_modulus"
    assert len(c["delta_c_m"]) == len(rows) > 5
    for i, row in enumerate(rows):
        assert [g10(c[k][i]) for k in names] == row, f"row {i}"
    meta = c["metadata"]
    assert meta["complete"] and meta["status"] == "complete"
    assert meta["solver"]["name"] == "shooting"
    assert meta["derivatives"] == {"keys": ["bending_modulus"], "error": None}


def test_case_from_dict_round_trip(definity):
    sections = tomllib.loads(DEFINITY.read_text())
    case = afmshell.Case.from_dict(sections)
    assert case.keys() == definity.keys()
    for key in definity.keys():
        assert case.get(key) == definity.get(key), key
    # numbers in SI and numpy scalars are accepted as the case file's numbers
    sections["shell"]["radius"] = np.float64(3e-6)
    sections["run"]["points"] = np.int64(7)
    assert afmshell.Case.from_dict(sections).get("radius") == 3e-6


def test_set_and_get_keys(definity):
    case = definity.copy()
    case.set("bending_modulus", "1.2e-15 N*m")
    assert case.get("bending_modulus") == pytest.approx(1.2e-15, rel=1e-15)
    assert definity.get("bending_modulus") == pytest.approx(5.8e-16, rel=1e-15)  # copy, not a view
    case.set("w0", 2e-4)
    assert case.get("cantilever.w0") == case.get("substrate.w0") == 2e-4


def bad_case_text():
    return DEFINITY.read_text().replace('radius = "2.1 um"', 'radius = "-2 um"', 1)


def test_bad_case_is_a_case_error_with_the_cli_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(bad_case_text())
    r = cli("curve", bad, "--no-plot", "-q", "--out", tmp_path / "o", cwd=tmp_path)
    assert r.returncode == 2
    with pytest.raises(afmshell.CaseError) as e:
        afmshell.Case.from_file(str(bad))
    assert "[shell] radius" in str(e.value)
    assert str(e.value) in r.stderr
    sections = tomllib.loads(bad_case_text())
    with pytest.raises(afmshell.CaseError, match=r"\[shell\] radius = \"-2 um\""):
        afmshell.Case.from_dict(sections)
    sections = tomllib.loads(DEFINITY.read_text())
    sections["shell"]["radius_typo"] = 1e-6
    with pytest.raises(afmshell.CaseError, match="radius_typo"):
        afmshell.Case.from_dict(sections)


def test_options_and_keys_fail_as_on_the_command_line(definity, tmp_path):
    r = cli("curve", DEFINITY, "--points", 1, "--no-plot", "-q", "--out", tmp_path / "o", cwd=tmp_path)
    assert r.returncode == 2
    with pytest.raises(afmshell.CaseError) as e:
        afmshell.curve(definity, points=1)
    assert str(e.value).startswith("--points 1:") and str(e.value) in r.stderr
    r = cli("curve", DEFINITY, "--derivatives", "youngs_modulus", "--no-plot", "-q", "--out", tmp_path / "o2",
            cwd=tmp_path)
    assert r.returncode == 2
    with pytest.raises(afmshell.CaseError) as e:
        afmshell.curve(definity, derivatives="youngs_modulus")
    assert str(e.value) in r.stderr
    with pytest.raises(afmshell.CaseError, match="unknown key"):
        definity.get("young_modulus")
    with pytest.raises(afmshell.CaseError, match="--integrator rk4"):
        afmshell.curve(definity, integrator="rk4")


def test_bad_data_is_a_data_error(definity, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("delta_c_nm,force_nN\n0,0\n1,zero\n")
    r = cli("fit", bad, "--case", DEFINITY, "--free", "bending_modulus", "--out", tmp_path / "f", "--no-plot",
            "-q", cwd=tmp_path)
    assert r.returncode == 2
    with pytest.raises(afmshell.DataError) as e:
        afmshell.fit(str(bad), definity, free=["bending_modulus"])
    assert str(e.value) in r.stderr
    with pytest.raises(afmshell.DataError):
        afmshell.import_file(str(bad))
    with pytest.raises(afmshell.DataError, match="at least 5"):
        afmshell.estimate((np.zeros(3), np.zeros(3)), definity)
    with pytest.raises(afmshell.DataError, match="finite"):
        afmshell.estimate((np.linspace(0, 1e-7, 6), np.array([0, 1, np.nan, 2, 3, 4]) * 1e-9), definity)


def test_fit_recovers_the_bending_modulus_and_matches_the_cli(definity, tmp_path):
    """A curve simulated with kb = 5.8e-16 N m, fitted from kb = 8e-16 N m: kb comes back to
    1e-3, and the Python fit of the written file is the CLI's fit of it."""
    truth = afmshell.curve(definity, points=30, integrator="odeint", max_deformation="150 nm")
    data = tmp_path / "data.csv"
    with open(data, "w") as f:
        f.write("delta_c_m,force_N\n")
        for d, F in zip(truth["delta_c_m"], truth["force_N"]):
            f.write(f"{d:.10g},{F:.10g}\n")
    start = definity.copy()
    start.set("bending_modulus", 8e-16)
    start_file = tmp_path / "start.toml"
    start_file.write_text(DEFINITY.read_text().replace('"5.8e-16 N*m"', '"8e-16 N*m"', 1))

    kw = dict(free=["bending_modulus"], fix_contact=True, start="case", points=20, integrator="odeint")
    py = afmshell.fit(str(data), afmshell.Case.from_file(str(start_file)), **kw)
    assert py["status"] == "converged", py["reason"]
    assert py["bending_modulus"]["value"] == pytest.approx(5.8e-16, rel=1e-3)
    assert py["case"].get("bending_modulus") == py["bending_modulus"]["value"]

    r = cli("fit", data, "--case", start_file, "--free", "bending_modulus", "--fix-contact", "--start", "case",
            "--points", 20, "--integrator", "odeint", "--no-plot", "-q", "--out", tmp_path / "fit", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    j = json.loads((tmp_path / "fit" / "fit.json").read_text())
    assert py["bending_modulus"] == j["bending_modulus"]
    assert but(py, "case", "rows") == without(but(j, "case"), "seconds")  # fit.json's record, number for number

    # the same data as arrays: the estimators see what they read from the file. The arrays are
    # rounded to the file's 10 digits first: the fits of the small-deformation terms amplify a
    # rounding of 5e-11 to ~1e-8 in the moduli, which is the data, not the reader.
    rounded = tuple(np.array([float(f"{v:.10g}") for v in truth[k]]) for k in ("delta_c_m", "force_N"))
    from_file, from_arrays = afmshell.estimate(str(data), definity), afmshell.estimate(rounded, definity)
    unrounded = afmshell.estimate(truth, definity)
    assert from_file["status"] == from_arrays["status"] == unrounded["status"] == "ok", from_file["reason"]
    for key in ("area_dilatation_modulus", "bending_modulus"):
        assert from_arrays[key]["value"] == pytest.approx(from_file[key]["value"], rel=1e-12), key
        assert unrounded[key]["value"] == pytest.approx(from_file[key]["value"], rel=1e-6), key


def test_example_script_writes_its_figures(tmp_path):
    out = tmp_path / "walkthrough"
    r = subprocess.run([sys.executable, str(SOURCE / "examples" / "notebook_walkthrough.py"), "--out", str(out),
                        "--quick"], capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stdout + r.stderr
    for name in ("curve.png", "fit.png", "sweep.png"):
        assert (out / name).stat().st_size > 10000, name
    assert (out / "measured.csv").read_text().startswith("delta_c_nm,force_nN\n")
    assert "diagnosis: " in r.stdout and "sweep: kb = " in r.stdout


def seconds_until_interrupted(delay, call):
    """Runs call() with a SIGALRM handler raising KeyboardInterrupt after `delay` s; asserts the
    call ends by it and returns the seconds it took."""
    import signal
    import time

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, interrupt)
    signal.setitimer(signal.ITIMER_REAL, delay)
    t0 = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    return time.monotonic() - t0


def test_curve_stops_on_keyboard_interrupt(definity):
    """A signal handler that raises during afmshell.curve stops the curve at its next solve."""
    took = seconds_until_interrupted(0.3, lambda: afmshell.curve(definity, points=5000, integrator="odeint"))
    assert took < 10  # 5000 points would take minutes


@pytest.mark.parametrize("name, options", [
    ("curve.jpk-force", {}),
    ("workshop_volts.csv", {"spring_constant": 0.05, "sensitivity": "40 nm/V"}),
])
def test_import_file_is_the_cli_import(name, options, tmp_path):
    """force_distance.csv's lines and import.json's record, from the same file and calibration."""
    path = str(IMPORT_DATA / name)
    args = [a for k, v in options.items() for a in ("--" + k.replace("_", "-"), v)]
    r = cli("import", path, *args, "-q", "--out", tmp_path / "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(tmp_path / "out" / "force_distance.csv")
    py = afmshell.import_file(path, **options)
    assert len(py["segment"]) == len(rows) > 100
    for i, row in enumerate(rows):
        assert [str(py["segment"][i])] + [g10(py[k][i]) if k in py else "" for k in header[1:]] == row, f"row {i}"
    assert py["metadata"] == json.loads((tmp_path / "out" / "import.json").read_text())


def test_estimate_is_the_cli_estimate(definity, measured, tmp_path):
    r = cli("estimate", measured / "noisy.csv", "--case", DEFINITY, "-q", "--out", tmp_path / "est", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    j = json.loads((tmp_path / "est" / "estimate.json").read_text())
    py = afmshell.estimate(str(measured / "noisy.csv"), definity)
    assert py["status"] == "ok", py["reason"]
    assert py["case"].get("bending_modulus") == py["bending_modulus"]["value"]
    assert but(py, "case") == but(j, "case")


def test_diagnose_is_the_cli_diagnosis(definity, measured, tmp_path):
    """diagnosis.json's record, number for number: the offset of the data is found as a
    contact offset, with the force baseline second. Cheap settings: the measurement effects only,
    two of them, kb the one base key, 8-point model curves."""
    options = dict(free=["bending_modulus"], measurement_only=True, exclude=["cantilever_compliance", "sensitivity_scale"],
                   points=8, max_iterations=10, integrator="odeint")
    r = cli("diagnose", measured / "offset.csv", "--case", DEFINITY, "--free", "bending_modulus", "--measurement-only", "--exclude",
            "cantilever_compliance,sensitivity_scale", "--points", 8, "--max-iterations", 10, "--integrator", "odeint",
            "--no-plot", "-q", "--out", tmp_path / "diag", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    j = json.loads((tmp_path / "diag" / "diagnosis.json").read_text())
    py = afmshell.diagnose(str(measured / "offset.csv"), definity, **options)
    assert py["verdict"] == "contact_offset", py["verdict_reason"]
    assert [c["effect"] for c in py["ranking"][:2]] == ["contact_offset", "force_baseline"]
    assert py["ranking"][1]["status"] == "converged"
    assert without(py, "seconds") == without(j, "seconds")


def sweep_cells(table, name, i):
    v = table[name][i]
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)):
        return str(v)
    return "" if math.isnan(v) else g10(v)


def test_sweep_is_the_cli_sweep_csv(definity, tmp_path):
    """Two points over kb (one axis given as a list of one value): the module's table is
    sweep.csv's, its sweep.csv the CLI's byte for byte, its curves the points' records."""
    vary = ["bending_modulus=2.9e-16,1.16e-15", "radius=2.1um"]
    run = ["--at", "50nm,100nm", "--points", 8, "--integrator", "odeint", "--max-deformation", "120nm", "-j", 2]
    r = cli("sweep", DEFINITY, "--vary", vary[0], "--vary", vary[1], *run, "-q", "--out", tmp_path / "cli",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "cli" / "sweep.csv").read_text()
    header, rows = read_csv(tmp_path / "cli" / "sweep.csv")

    py = afmshell.sweep(definity, vary=vary, at="50nm,100nm", threads=2, points=8, integrator="odeint",
                        max_deformation="120 nm", out=tmp_path / "py")
    assert (tmp_path / "py" / "sweep.csv").read_text() == text
    assert [k for k in py if k not in ("curves", "metadata")] == header
    assert py["status"] == ["complete", "complete"]
    assert py["F_at_100nm_N"][1] > py["F_at_100nm_N"][0] > 0  # stiffer with kb
    for i, row in enumerate(rows):
        assert [sweep_cells(py, k, i) for k in header] == row, f"point {i}"
        record = json.loads((tmp_path / "cli" / "points" / f"{i:04d}" / "metadata.json").read_text())["sweep_point"]
        assert py["curves"][i]["delta_c_m"].tolist() == record["delta_c_m"]
        assert py["curves"][i]["force_N"].tolist() == record["force_N"]
    assert py["metadata"]["grid"]["points"] == 2 and py["metadata"]["counts"]["status"] == {"complete": 2}
    try:
        import pandas  # noqa: F401  (optional: Debian's python3-pandas)
        frame = afmshell.to_pandas(py)
        assert list(frame.columns) == header and len(frame) == 2
    except ImportError:
        pass

    r = cli("sweep", DEFINITY, "--vary", "radius=", "-q", "--out", tmp_path / "bad", cwd=tmp_path)
    assert r.returncode == 2
    with pytest.raises(afmshell.CaseError) as e:
        afmshell.sweep(definity, vary="radius=")
    assert str(e.value) in r.stderr


def test_sweep_stops_on_keyboard_interrupt(definity):
    """A signal handler that raises during afmshell.sweep stops it after the point being solved."""
    took = seconds_until_interrupted(0.2, lambda: afmshell.sweep(definity, vary="bending_modulus=1e-16:1e-15:40",
                                                                 threads=1, points=60, integrator="odeint"))
    assert took < 10  # 40 curves would take half a minute


def test_readme_five_lines_run():
    """The README's Python example, as written, from the source folder."""
    readme = (SOURCE / "README.md").read_text()
    section = readme[readme.index("### From Python"):]
    block = section[section.index("```python\n") + 10:]
    block = block[:block.index("```")]
    assert len(block.strip().splitlines()) == 5
    r = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True, cwd=SOURCE)
    assert r.returncode == 0, r.stderr
    status, _, record = r.stdout.partition(" ")
    assert status == "converged"
    assert ast.literal_eval(record)["value"] == pytest.approx(5.8e-16, rel=1e-3)  # the case's kb, simulated and fitted back
