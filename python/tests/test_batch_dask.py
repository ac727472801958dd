"""The Dask driver (rectatlas.batch) against the local ``rectatlas batch``: the same records,
and a rerun that does nothing again but the failed mesh."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any, Dict, List

import pytest

from conftest import SHARED_MESHES as MESHES


def _records(path: Path) -> List[Dict[str, Any]]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def _without_seconds(records: List[Dict[str, Any]]) -> List[Dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "seconds"} for r in records]


@pytest.fixture()
def inputs(tmp_path: Path) -> Path:
    """Three small meshes and one bad one."""
    if not (MESHES / "spot.obj").exists():
        pytest.skip(f"no shared meshes at {MESHES}")
    folder = tmp_path / "in"
    folder.mkdir()
    shutil.copy(MESHES / "spot.obj", folder / "spot.obj")
    shutil.copy(MESHES / "fandisk.obj", folder / "fandisk.obj")
    # A cube of 12 triangles.
    (folder / "cube.obj").write_text(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
        "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n"
    )
    (folder / "bad.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    return folder


def test_import_needs_no_dask() -> None:
    code = ("import sys, rectatlas, rectatlas.batch; "
            "assert 'dask' not in sys.modules and 'distributed' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_dask_driver_writes_the_local_records(inputs: Path, tmp_path: Path, cli: Path) -> None:
    pytest.importorskip("dask")
    pytest.importorskip("distributed")
    from rectatlas import batch

    cli = str(cli)

    options = ["--resolution", "128"]
    local_out = tmp_path / "local"
    local = subprocess.run(
        [cli, "batch", str(inputs), "-o", str(local_out), "-q", *options],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=False,
    )
    assert local.returncode == 4, local.stderr
    expected = _records(local_out / "manifest.jsonl")
    assert [r["status"] for r in expected] == ["bad_input", "ok", "ok", "ok"]

    dask_out = tmp_path / "dask"
    result = batch.run([str(inputs)], str(dask_out), workers=2, options=options, rectatlas=cli,
                       quiet=True)
    got = _records(dask_out / "manifest.jsonl")
    assert _without_seconds(got) == _without_seconds(expected)
    assert result["counts"]["ok"] == 3
    assert result["counts"]["bad_input"] == 1
    assert json.loads((dask_out / "summary.json").read_text())["counts"] == result["counts"]
    assert not (dask_out / ".parts").exists()
    for r in got:
        if r["status"] == "ok":
            assert (dask_out / r["output"] / "atlas.json").exists()

    # Again, through the command line: everything is done but the bad mesh.
    rerun = subprocess.run(
        [sys.executable, "-m", "rectatlas.batch", str(inputs), "-o", str(dask_out), "--workers",
         "2", "--rectatlas", cli, *options],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=False,
    )
    assert rerun.returncode == 4, rerun.stderr
    assert "0 ok, 3 skipped (done before), 1 bad_input" in rerun.stdout, rerun.stdout
    again = _records(dask_out / "manifest.jsonl")
    assert _without_seconds(again) == _without_seconds(got)
    assert [r["seconds"] for r in again[1:]] == [r["seconds"] for r in got[1:]]
