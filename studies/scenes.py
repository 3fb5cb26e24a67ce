"""What the `sph` command offers, from `sph list --json`: scenes and their
parameters, and the registered formulations, kernels and integrators.

Studies never hard-code a scene's parameters or the list of formulations: they
ask the command, so a spec for a scene that is not built yet is skipped with a
message, a spec that names a parameter the scene does not have fails before
anything runs, and a formulation added to the solver joins every study whose
spec does not name its formulations.

`sph list --json` prints an object (`scenes`, `formulations`, `kernels`,
`integrators`, `verification_cases`); older builds printed only the array of
scenes, and then the formulations, kernels and integrators are the `choices` of
the scenes' `formulation`, `kernel` and `integrator` parameters.
"""

from __future__ import annotations

import functools
import json
import subprocess
import tomllib
from dataclasses import dataclass, field

from .runner import sph_executable


@dataclass(frozen=True)
class SceneInfo:
    name: str
    summary: str
    time: str  # how the scene defines t_star
    parameters: dict  # key -> the parameter's entry of `sph list --json`

    def has(self, key: str) -> bool:
        return key in self.parameters


@dataclass(frozen=True)
class Registry:
    scenes: dict  # name -> SceneInfo
    formulations: list  # entries {"name", "description", ...}, in the solver's order
    kernels: list = field(default_factory=list)
    integrators: list = field(default_factory=list)
    verification_cases: list = field(default_factory=list)

    def formulation_names(self) -> list[str]:
        return [f["name"] for f in self.formulations]


def _choices(scenes: list, key: str) -> list[dict]:
    """The union, in order of appearance, of a parameter's choices over the scenes."""
    names: list[str] = []
    for scene in scenes:
        for p in scene.get("parameters", []):
            if p.get("key") == key:
                names += [c for c in p.get("choices", []) if c not in names]
    return [{"name": n, "description": ""} for n in names]


def parse_listing(data) -> Registry:
    """A Registry from the parsed output of `sph list --json`, either shape."""
    if isinstance(data, list):  # an sph from before the registries were listed
        scene_entries, data = data, {}
    elif isinstance(data, dict) and isinstance(data.get("scenes"), list):
        scene_entries = data["scenes"]
    else:
        raise ValueError("expected an array of scenes or an object with 'scenes'")
    scenes = {}
    for entry in scene_entries:
        scenes[entry["name"]] = SceneInfo(entry["name"], entry.get("summary", ""),
                                          entry.get("time", ""),
                                          {p["key"]: p for p in entry.get("parameters", [])})

    def named(key: str, parameter: str) -> list[dict]:
        entries = data.get(key)
        if isinstance(entries, list) and all(isinstance(e, dict) and "name" in e for e in entries):
            return entries
        return _choices(scene_entries, parameter)

    return Registry(scenes, named("formulations", "formulation"), named("kernels", "kernel"),
                    named("integrators", "integrator"), list(data.get("verification_cases", [])))


@functools.lru_cache(maxsize=None)
def _listing(exe: str) -> Registry:
    proc = subprocess.run([exe, "list", "--json"], capture_output=True, text=True, timeout=60)
    try:
        if proc.returncode != 0:
            raise ValueError(proc.stderr.strip() or f"exit code {proc.returncode}")
        return parse_listing(json.loads(proc.stdout))
    except (ValueError, KeyError, TypeError) as e:  # json.JSONDecodeError is a ValueError
        raise SystemExit(f"error: `{exe} list --json` gave no usable listing: {e}") from None


def registry() -> Registry:
    """Scenes, formulations, kernels and integrators of the built `sph`."""
    return _listing(sph_executable())


def available_scenes() -> dict[str, SceneInfo]:
    """Every scene the built `sph` knows, by name."""
    return registry().scenes


def formulation_names() -> list[str]:
    """Every registered formulation, in the solver's order: a spec's default."""
    return registry().formulation_names()


def scene_info(name: str) -> SceneInfo | None:
    return available_scenes().get(name)


def missing_scene_message(name: str) -> str:
    known = ", ".join(sorted(available_scenes())) or "none"
    return (f"scene '{name}' is not in `sph list --json` (not built into this sph yet?); "
            f"known scenes: {known}")


def numeric_parameters(resolved_toml: str) -> dict[str, float]:
    """The numbers of a resolved scene.toml, dotted keys for tables (`monitor.max_speed`)."""
    return {k: float(v) for k, v in resolved_parameters(resolved_toml).items()
            if isinstance(v, (int, float)) and not isinstance(v, bool)}


def resolved_parameters(resolved_toml: str) -> dict:
    """Every value of a resolved scene.toml, dotted keys (`output.frame_interval`)."""
    flat: dict = {}

    def walk(table: dict, prefix: str) -> None:
        for key, value in table.items():
            if isinstance(value, dict):
                walk(value, f"{prefix}{key}.")
            else:
                flat[prefix + key] = value

    walk(tomllib.loads(resolved_toml), "")
    return flat
