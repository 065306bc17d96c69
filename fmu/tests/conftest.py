"""Fixtures of the FMU's tests: the hemopt binary, the FMU it wrote, that FMU
extracted once.

``HEMOPT`` names the binary (default: ``target/debug/hemopt`` of this
source), ``HEMOPT_FMU_LIBRARY`` the shared library ``hemopt fmu`` packs
(default: ``target/debug/libhemopt_fmu.so``), ``HEMOPT_FMU`` the FMU to test
(default: one written now with ``hemopt fmu``); ``scripts/test.sh`` sets them.
"""

import os
import pathlib
import subprocess
import sys

import pytest
from fmpy import extract, read_model_description

sys.path.insert(0, str(pathlib.Path(__file__).parent))

import mount  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def hemopt():
    path = pathlib.Path(os.environ.get("HEMOPT", ROOT / "target" / "debug" / "hemopt"))
    if not path.is_file():
        pytest.fail(f"no hemopt binary at {path}: build it (cargo build -p hemopt) or set HEMOPT")
    return path


@pytest.fixture(scope="session")
def library():
    path = pathlib.Path(
        os.environ.get("HEMOPT_FMU_LIBRARY", ROOT / "target" / "debug" / "libhemopt_fmu.so")
    )
    if not path.is_file():
        pytest.fail(f"no FMU library at {path}: cargo build -p hemopt-fmu, or set HEMOPT_FMU_LIBRARY")
    return path


@pytest.fixture(scope="session")
def fmu_path(hemopt, library, tmp_path_factory):
    given = os.environ.get("HEMOPT_FMU")
    if given:
        return pathlib.Path(given)
    out = tmp_path_factory.mktemp("fmu") / "mount.fmu"
    subprocess.run(
        [str(hemopt), "fmu", "--out", str(out), "--library", str(library)],
        check=True,
        capture_output=True,
    )
    return out


@pytest.fixture(scope="session")
def fmu(fmu_path, tmp_path_factory):
    unzipdir = extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("unzipped")))
    return mount.Fmu(fmu_path, unzipdir, read_model_description(str(fmu_path)))
