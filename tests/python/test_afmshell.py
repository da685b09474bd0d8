"""The Python module against the command line (issue 16). Run by CTest (python_module, label
slow) with PYTHONPATH at build-dir/python, AFMSHELL_BIN and AFM_SOURCE_DIR set."""
import csv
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


@pytest.fixture(scope="module")
def definity():
    return afmshell.Case.from_file(str(DEFINITY))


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
    import json
    j = json.loads((tmp_path / "fit" / "fit.json").read_text())
    assert py["bending_modulus"] == j["bending_modulus"]
    for k in ("r2", "rms_N", "aic", "bic", "iterations", "curves", "range_m"):
        assert py[k] == j[k], k

    # the same data as arrays: the estimators see what they read from the file (to its 10 digits)
    from_file, from_arrays = afmshell.estimate(str(data), definity), afmshell.estimate(truth, definity)
    assert from_file["status"] == from_arrays["status"] == "ok", from_file["reason"]
    for key in ("area_dilatation_modulus", "bending_modulus"):
        assert from_arrays[key]["value"] == pytest.approx(from_file[key]["value"], rel=1e-8), key


def test_example_script_writes_its_figures(tmp_path):
    out = tmp_path / "walkthrough"
    r = subprocess.run([sys.executable, str(SOURCE / "examples" / "notebook_walkthrough.py"), "--out", str(out),
                        "--quick"], capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stdout + r.stderr
    for name in ("curve.png", "fit.png"):
        assert (out / name).stat().st_size > 10000, name
    assert (out / "measured.csv").read_text().startswith("delta_c_nm,force_nN\n")


def test_curve_stops_on_keyboard_interrupt(definity):
    """A signal handler that raises during afmshell.curve stops the curve at its next solve."""
    import signal
    import time

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, interrupt)
    signal.setitimer(signal.ITIMER_REAL, 0.3)
    t0 = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            afmshell.curve(definity, points=5000, integrator="odeint")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    assert time.monotonic() - t0 < 10  # 5000 points would take minutes
