"""Shared set-up of the Python suite: where the CLI and the examples are, the Agg backend,
and a hypothesis profile that is bounded and writes nothing (no example database)."""
import json
import os
import subprocess
import sys
from pathlib import Path

sys.dont_write_bytecode = True  # nothing written beside the tests (ctest also sets PYTHONDONTWRITEBYTECODE)

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

SOURCE_DIR = Path(os.environ.get("FTFORCE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = Path(os.environ.get("FTFORCE_CLI", SOURCE_DIR / "build" / "ftforce"))
SCENARIOS = SOURCE_DIR / "examples" / "scenarios"
EXAMPLES = SOURCE_DIR / "examples" / "python"

settings.register_profile(
    "ftforce", max_examples=25, deadline=None, database=None, derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
settings.load_profile("ftforce")


def run_cli(*args: str) -> dict:
    """Runs the ftforce CLI and parses its JSON output."""
    out = subprocess.run([str(CLI), *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def builtin_scenarios():
    """Every example scenario (the URDF ones read bundled robot files, inside the project)."""
    return sorted(SCENARIOS.glob("*.yaml"))


@pytest.fixture
def cli():
    if not CLI.exists():
        pytest.skip(f"the ftforce CLI is not built ({CLI})")
    return run_cli
