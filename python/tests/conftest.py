"""Shared fixtures of the Python package's tests: the command line to compare
with (``HEMOPT``, default ``target/debug/hemopt``), a configuration whose runs
are short, and a helper that runs a command with ``--json``."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

import hemopt

ROOT = pathlib.Path(__file__).resolve().parents[2]

# Every duty shortened (the run-up to 0.7 s, idle and road to 0.5 s): cheap
# runs that still pass through the settle time and the averaging window.
QUICK = """
[run_up]
t_settle_s = 0.2
t_ramp_s = 0.5

[idle]
settle_s = 0.2
duration_s = 0.3

[road]
settle_s = 0.2
duration_s = 0.3
"""


@pytest.fixture(scope="session")
def hemopt_bin() -> str:
    path = os.path.abspath(os.environ.get("HEMOPT", str(ROOT / "target" / "debug" / "hemopt")))
    if not os.access(path, os.X_OK):
        raise RuntimeError(
            f"the hemopt binary to compare with is not at {path}: "
            "build it (cargo build --profile test -p hemopt) or set HEMOPT"
        )
    return path


@pytest.fixture(scope="session")
def quick_text() -> str:
    return QUICK


@pytest.fixture(scope="session")
def quick() -> hemopt.Config:
    return hemopt.Config.from_toml(QUICK)


@pytest.fixture(scope="session")
def quick_file(tmp_path_factory) -> pathlib.Path:
    p = tmp_path_factory.mktemp("config") / "quick.toml"
    p.write_text(QUICK)
    return p


class Cli:
    """The hemopt command line, run in a folder of its own."""

    def __init__(self, binary: str, cwd: pathlib.Path):
        self.binary = binary
        self.cwd = cwd

    def run(self, *args: str, config: pathlib.Path | None = None) -> subprocess.CompletedProcess:
        cmd = [self.binary]
        if config is not None:
            cmd += ["--config", str(config)]
        cmd += list(args)
        return subprocess.run(cmd, cwd=self.cwd, capture_output=True, text=True, timeout=600)

    def json(self, *args: str, config: pathlib.Path | None = None) -> dict:
        p = self.run("--json", *args, config=config)
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)

    def error(self, *args: str, config: pathlib.Path | None = None) -> str:
        """The one-line message of a refused run (exit status 2), without
        the ``hemopt: `` it starts with."""
        p = self.run(*args, config=config)
        assert p.returncode == 2, (p.returncode, p.stderr)
        line = p.stderr.strip()
        assert line.startswith("hemopt: ") and "\n" not in line, line
        return line.removeprefix("hemopt: ")


@pytest.fixture
def cli(hemopt_bin, tmp_path) -> Cli:
    return Cli(hemopt_bin, tmp_path)


def ratios_arg(row) -> str:
    """A design as ``--ratios`` takes it, every digit kept."""
    return ",".join(repr(float(r)) for r in row)
