"""The Python module against the CLI: the same bytes, located errors, map shapes and dtypes, the same run report."""
import json
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import weave

ROOT = Path(os.environ["WEAVE_SOURCE_ROOT"])
WEAVE = os.environ["WEAVE_EXE"]
CHART = ROOT / "examples" / "chart.weave"
DOME = ROOT / "examples" / "table1" / "hemisphere_72.weave"


def cli(*args, cwd):
    return subprocess.run([WEAVE, *map(str, args)], cwd=cwd, capture_output=True, text=True)


def without_timings(report):
    """The report minus what changes from run to run (the passes' and the prediction's wall times)."""
    out = {k: v for k, v in report.items() if k != "timings_ms"}
    if "prediction" in out:
        out["prediction"] = {k: v for k, v in out["prediction"].items() if k != "ms"}
    return out


@pytest.mark.parametrize("recipe,predict", [(CHART, False), (DOME, False), (DOME, True)],
                         ids=["chart", "surface", "surface-predicted"])
def test_compile_equals_the_cli_byte_for_byte(recipe, predict, tmp_path):
    # The module predicts only when asked; the CLI unless told not to.
    jobs = weave.compile(str(recipe), predict=True) if predict else weave.compile(str(recipe))
    flag = [] if predict else ["--no-predict"]
    assert cli("compile", "-q", *flag, recipe, "-o", tmp_path / "cli", cwd=tmp_path).returncode == 0
    assert len(jobs) == len(list((tmp_path / "cli").glob("*.wcode")))
    for job in jobs:
        out = tmp_path / "cli"
        assert job.wcode == (out / f"{job.piece}.wcode").read_text()
        assert job.knit == (out / f"{job.piece}.knit").read_text()
        assert without_timings(job.report) == without_timings(json.loads((out / f"{job.piece}.report.json").read_text()))
        written = job.write(str(tmp_path / "py"))
        assert [Path(p).name for p in written] == job.files
        assert (f"{job.piece}.predicted.ply" in job.files) == predict
        for name in job.files:
            if name.endswith((".report.json", ".html")):  # they carry the timings
                continue
            assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name


def test_text_compiles_like_its_file(monkeypatch):
    [from_file] = weave.compile(str(CHART))
    monkeypatch.chdir(CHART.parent)  # the chart file is relative to the text's folder, the working directory
    [from_text] = weave.compile(CHART.read_text())
    # Lines 2 and 3 name the source (`<text>`); the rest is the same.
    assert from_text.wcode.splitlines()[3:] == from_file.wcode.splitlines()[3:]
    assert "source=<text>" in from_text.wcode


def test_a_bad_recipe_raises_recipe_error_with_file_line_col(tmp_path):
    bad = tmp_path / "bad.weave"
    (tmp_path / "chart.knit").write_bytes((CHART.parent / "chart.knit").read_bytes())
    bad.write_text('import "materials"\npiece p {\n  knitmap = "chart.knit"\n  stitch = 2 mm by 1 mm\n'
                   '  warp = cottn\n  weft = cotton\n}\n')
    with pytest.raises(weave.RecipeError) as e:
        weave.compile(str(bad))
    assert re.search(rf"^{re.escape(str(bad))}:5:\d+: error: unknown material `cottn`", str(e.value), re.M)
    d = e.value.diagnostics[0]
    assert (d["file"], d["line"], d["severity"]) == (str(bad), 5, "error")
    assert d["column"] > 0
    r = cli("compile", bad, "-o", tmp_path / "o", cwd=tmp_path)
    assert r.returncode == 1
    assert str(e.value) in r.stderr


def test_maps_have_the_right_shapes_and_dtypes_without_copies():
    [job] = weave.compile(str(CHART))
    report = job.report
    warps, rows = report["warp_threads"], report["weft_rows"]
    assert job.weaving_map.shape == (rows, warps)
    assert job.weaving_map.dtype == np.dtype("S1")
    assert set(np.unique(job.weaving_map)) <= {b"g", b"m", b"b"}
    knit_rows = [line for line in job.knit.splitlines() if line and line[0] in ".#<>"]
    assert job.knit_map.shape == (len(knit_rows), len(knit_rows[0]))
    assert job.knit_map.dtype == np.dtype("S1")
    # Row 0 of the array is the first row woven: the last line of the .knit text.
    assert b"".join(job.knit_map[0]).decode() == knit_rows[-1]
    assert np.shares_memory(job.knit_map, job.knit_map)  # two reads, one buffer
    assert not job.weaving_map.flags.owndata
    assert job.warp_lengths_mm.shape == (warps,)
    assert job.warp_lengths_mm.dtype == np.float64
    assert list(job.warp_lengths_mm) == [w["length_mm"] for w in report["warps"]]


def test_an_override_changes_the_piece_and_a_bad_one_is_refused():
    [base] = weave.compile(str(DOME))
    [taller] = weave.compile(str(DOME), stitch_height_mm=2.0)
    assert taller.report["stitch"]["height_mm"] == 2.0
    assert taller.report["weft_rows"] < base.report["weft_rows"]
    with pytest.raises(TypeError, match="unknown override `stitch_hieght_mm`"):
        weave.compile(str(DOME), stitch_hieght_mm=2.0)
    with pytest.raises(ValueError, match="greater than 0"):
        weave.compile(str(DOME), stitch_height_mm=-1)


def test_check_passes_good_wcode_and_locates_bad(tmp_path):
    [job] = weave.compile(str(CHART))
    good = weave.check(job.wcode)
    assert good["ok"] and good["rows"] == job.report["weft_rows"]
    lines = job.wcode.splitlines()
    line = next(k for k, l in enumerate(lines) if l.startswith("C1")) + 1
    lines[line - 1] = "C12"  # not a bit per warp
    r = weave.check("\n".join(lines) + "\n")
    assert not r["ok"]
    assert r["diagnostics"][0]["line"] == line
    assert r["diagnostics"][0]["severity"] == "error"


def test_a_run_report_equals_the_clis(tmp_path):
    [job] = weave.compile(str(CHART))
    path = tmp_path / "chart.wcode"
    path.write_text(job.wcode)
    ours = weave.run(str(path))
    assert cli("run", path, "--yes", "-q", "--report", tmp_path / "r.json", cwd=tmp_path).returncode == 0
    assert ours == json.loads((tmp_path / "r.json").read_text())
    assert ours["rows_woven"] == job.report["weft_rows"]
