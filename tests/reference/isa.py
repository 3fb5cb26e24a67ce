"""The instruction sets a reference set was recorded on.

Reductions are vectorised with the machine's vector width and use fused multiply-adds
where it has them, so the last bits of a run depend on the instruction set `-march=native`
builds for. Each set of stored outputs names the instruction set it was recorded on
(isa.json); a machine compares against the set of its own, and skips, with the reason,
where there is none.
"""

import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
INDEX = HERE / "isa.json"
FEATURES = {"avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl", "sse4_2"}


def machine_isa() -> list[str]:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("flags"):
            return sorted(FEATURES & set(line.split(":", 1)[1].split()))
    return []


def reference_sets() -> list[dict]:
    """[{"isa": [...], "dir": NAME}]: a case's outputs of that set are in <case>/<dir>."""
    return json.loads(INDEX.read_text())["sets"]


def set_dir(isa: list[str]) -> str | None:
    for s in reference_sets():
        if s["isa"] == isa:
            return s["dir"]
    return None


def new_set_dir(isa: list[str]) -> str:
    """A directory name for a set not stored yet: the widest vector extension it has."""
    for name in ("avx512f", "avx2", "avx", "sse4_2"):
        if name in isa:
            return name
    return "generic"


def add_set(isa: list[str], directory: str) -> None:
    sets = reference_sets()
    sets.append({"isa": isa, "dir": directory})
    lines = ",\n".join(" " + json.dumps(s) for s in sets)
    INDEX.write_text('{"sets": [\n' + lines + "\n]}\n")
