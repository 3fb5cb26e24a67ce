"""`sph bench --json` and `--profile`: a study can read every figure the table prints."""

import json

import pytest


@pytest.fixture(scope="module")
def document(sph):
    proc = sph("bench", "--particles", 2000, "--threads", 1, 2, "--steps", 5, "--repeats", 1,
               "--json", "--memory")
    return json.loads(proc.stdout)  # the whole of stdout is one JSON document


def test_one_measurement_per_thread_count_with_the_table_figures(document):
    ms = document["measurements"]
    assert [m["threads"] for m in ms] == [1, 2]
    for m in ms:
        # An even 2 x resolution^2 / 2 layered column near the 2000 asked for.
        assert 1500 < m["particles"] < 2500 and m["steps"] == 5 and not m["unstable"]
        assert m["particle_steps_per_second"] == pytest.approx(m["particles"] * 5 / m["wall_seconds"])
        # A uniform lattice at h/dx = 1.5 has 29 points within 2h = 3 dx, fewer at the walls' images' edge.
        assert 20 < m["neighbours"] <= 29


def test_the_profile_accounts_for_the_whole_step(document):
    parts = document["profile_parts"]
    assert parts[:3] == ["rebuild", "sources", "gather"] and parts[-1] == "integrator"
    for m in document["measurements"]:
        p = m["profile_seconds"]
        assert sorted(p) == sorted(parts) and min(p.values()) >= 0.0
        # The parts sum to the time inside step(); the timed loop adds its own bookkeeping
        # (two clock reads per step, well under a microsecond) and nothing else.
        assert sum(p.values()) <= m["wall_seconds"]
        assert sum(p.values()) >= m["wall_seconds"] - 1e-3 - 0.01 * m["wall_seconds"]
        assert p["pair_loop"] > 0.0 and p["gather"] > 0.0 and p["surface_tension"] == 0.0


def test_memory_by_owner_is_reported(document):
    for m in document["measurements"]:
        owners = {u["owner"]: u["bytes_per_particle"] for u in m["memory"]}
        # A particle holds at least position, velocity, density, pressure, mass (56 bytes) and
        # one list entry per neighbour: a byte in the default (compact) list.
        assert owners["particles"] >= 56 and owners["neighbour list"] >= m["neighbours"]


def test_the_index_list_takes_four_bytes_an_entry(sph):
    proc = sph("bench", "--particles", 2000, "--threads", 1, "--steps", 2, "--repeats", 1,
               "--json", "--memory", "--set", "neighbour_list=indices")
    for m in json.loads(proc.stdout)["measurements"]:
        owners = {u["owner"]: u["bytes_per_particle"] for u in m["memory"]}
        assert owners["neighbour list"] >= 4 * m["neighbours"]


def test_the_peak_counts_the_case_not_the_program_code(document):
    for m in document["measurements"]:
        # Made resident before the baseline: the program and its libraries, well over the
        # ~1.5 MB of code a step touches first.
        assert m["program_resident_bytes"] > 2**21
        # So the file-backed pages barely grow during the measurement: without that, the
        # first steps add ~1.5 MB of code pages to the peak; a few data-file pages may come.
        assert 0 <= m["file_backed_growth_bytes"] < 2**18


def test_the_text_table_shows_the_profile(sph):
    out = sph("bench", "--particles", 1000, "--threads", 1, "--steps", 2, "--repeats", 1,
              "--profile").stdout
    assert "ns a particle-step:" in out and "pair_loop" in out


def test_the_scaling_study_tabulates_and_plots_every_size(sph, studies, tmp_path):
    out = tmp_path / "scaling"
    studies("scaling", "--particles", 1000, 2000, "--threads", 1, 2, "--steps", 2, "--repeats", 1,
            "--out", out)
    rows = json.loads((out / "scaling.json").read_text())
    assert sorted(r["threads"] for r in rows) == [1, 1, 2, 2] and all(r["particles"] > 0 for r in rows)
    assert len(json.loads((out / "speedup.json").read_text())) == 2 and (out / "scaling.png").stat().st_size > 0
    assert studies("scaling", "--set", "cfl=0.1", "--out", out, check=False).returncode == 2
