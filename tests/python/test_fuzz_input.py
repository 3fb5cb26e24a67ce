"""Fuzzing the input layer: random TOML files and `--set` values, valid keys
with hostile values and hostile keys, driven through `sph run --dry-run`.
Whatever comes in, sph never crashes: exit code 0 (then stdout is the resolved
scene.toml) or 2 with exactly one `sph: error:` line on stderr.

Property-based (Hypothesis), derandomized (the same examples on every run) and
bounded: 2 x 150 examples (SPH_FUZZ_EXAMPLES), each one `sph run --dry-run`.
"""

import json
import math
import os
import subprocess
import tomllib
from functools import lru_cache

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import sph_path

EXAMPLES = int(os.environ.get("SPH_FUZZ_EXAMPLES", "150"))  # the sanitizer build runs fewer
SETTINGS = settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@lru_cache(maxsize=None)
def catalogue():
    out = subprocess.run([sph_path(), "list", "--json"], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def scene_names():
    return [s["name"] for s in catalogue()["scenes"]]


def keys():
    return sorted({p["key"] for s in catalogue()["scenes"] for p in s["parameters"]})


def choices():
    return sorted({c for s in catalogue()["scenes"] for p in s["parameters"] for c in p.get("choices", [])})


# Values a key may meet. Integers stay small (a dry run builds the case's
# particles; the memory refusal of huge resolutions is test_faults.py's), but
# include the extremes of 64 bits.
numbers = st.one_of(
    st.integers(min_value=-3, max_value=48),
    st.sampled_from([0, -1, 2**31, 2**53 + 1, 2**63 - 1, -(2**63)]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=1e-3, max_value=10.0),
)
texts = st.text(alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
                max_size=30)
values = st.one_of(numbers, st.booleans(), texts, st.deferred(lambda: st.sampled_from(choices())),
                   st.lists(numbers, max_size=3), st.lists(texts, max_size=2),
                   st.lists(st.lists(st.integers(0, 3), max_size=2), max_size=2))
hostile_keys = st.one_of(texts.filter(lambda k: k.strip() != ""),
                         st.builds(lambda a, b: f"{a}.{b}", texts, texts))
any_key = st.one_of(st.deferred(lambda: st.sampled_from(keys())), hostile_keys)


def toml_key(key: str) -> str:
    bare = all(c.isascii() and (c.isalnum() or c in "_-") for c in key) and key != ""
    return key if bare else json.dumps(key, ensure_ascii=False)


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)  # a valid TOML basic string
    return "[" + ", ".join(toml_value(x) for x in v) + "]"


def toml_document(entries: dict) -> str:
    # Dotted keys as TOML dotted keys (output.frame_interval = ...), parts quoted as needed.
    return "".join(".".join(toml_key(part) for part in k.split(".")) + " = " + toml_value(v) + "\n"
                   for k, v in entries.items())


def check(argv):
    """The property: exit 0 with a resolved scene, or exit 2 with one error line."""
    proc = subprocess.run([sph_path(), "run", *argv, "--dry-run"], capture_output=True, timeout=60)
    stderr = proc.stderr.decode("utf-8", "replace")
    assert proc.returncode in (0, 2), (argv, proc.returncode, stderr[-2000:])
    if proc.returncode == 2:
        lines = stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("sph: error: "), (argv, stderr[:2000])
        assert len(lines[0]) < 2000
    else:
        assert stderr == ""
        resolved = tomllib.loads(proc.stdout.decode())
        assert resolved["scene"] in scene_names()


@SETTINGS
@given(scene=st.one_of(st.deferred(lambda: st.sampled_from(scene_names())), texts),
       entries=st.dictionaries(any_key, values, max_size=5),
       garbage=st.one_of(st.none(), st.text(max_size=60), st.binary(max_size=60)),
       named=st.booleans())
def test_random_toml_files_never_crash_a_dry_run(tmp_path_factory, scene, entries, garbage, named):
    path = tmp_path_factory.mktemp("fuzz") / "scene.toml"
    if isinstance(garbage, bytes):
        path.write_bytes(garbage)
    elif garbage is not None:
        path.write_text(garbage)
    else:
        document = ("" if named else f"scene = {toml_value(scene)}\n") + toml_document(entries)
        path.write_text(document)
    check([str(path)] + (["--scene", scene] if named and scene else []))


@SETTINGS
@given(scene=st.deferred(lambda: st.sampled_from(scene_names())),
       sets=st.lists(st.tuples(any_key, st.one_of(texts, values.map(toml_value))), max_size=4),
       raw=st.lists(texts, max_size=2))
def test_random_set_values_never_crash_a_dry_run(scene, sets, raw):
    argv = ["--scene", scene]
    for key, value in sets:
        argv += ["--set", f"{key}={value}"]
    for text in raw:  # without '=', or anything else
        argv += ["--set", text]
    check(argv)
