"""Refactors change no result: every stored reference run (tests/reference/) is
reproduced bitwise, from its stored scene.toml.

The references were computed on one instruction set (reductions vectorised
with its vector width, fused multiply-adds where it has them); on a machine
with another one the last bits may legitimately differ, so the comparison is
skipped there, with the reason, rather than loosened.
"""

import json
from pathlib import Path

import pytest

from tests.reference.cases import CASES
from tests.reference.refresh import final_frame_digest

REFERENCE = Path(__file__).resolve().parents[1] / "reference"


def isa() -> list[str]:
    wanted = {"avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl", "sse4_2"}
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("flags"):
            return sorted(wanted & set(line.split(":", 1)[1].split()))
    return []


def recorded_isa() -> list[str]:
    return json.loads((REFERENCE / "isa.json").read_text())["isa"]


# neighbour_list = compact stores the same entries in the same order in fewer bytes, so
# it must reproduce every reference (recorded with the default, indices) bitwise too.
@pytest.mark.parametrize("storage", ["indices", "compact"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_reference_output_is_reproduced_bitwise(sph, tmp_path, name, storage):
    if isa() != recorded_isa():
        pytest.skip(f"references recorded on {recorded_isa()}, this machine has {isa()}")
    stored = REFERENCE / name
    sph("run", stored / "scene.toml", "--set", f"neighbour_list={storage}", "--out", tmp_path,
        "--quiet", "--threads", "2")
    assert (tmp_path / "diagnostics.csv").read_text() == (stored / "diagnostics.csv").read_text()
    assert final_frame_digest(tmp_path) == (stored / "final_frame.sha256").read_text().strip()


def test_every_case_is_stored():
    assert sorted(p.name for p in REFERENCE.iterdir() if p.is_dir() and not p.name.startswith("__")) == sorted(CASES)
