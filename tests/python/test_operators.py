"""The `operators` verification case: its files, and the plotting script that reads them."""

import csv
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_operators_case_writes_its_files_and_passes(sph, tmp_path):
    out = tmp_path / "verify"
    sph("verify", "--case", "operators", "--out", out, "--threads", "1")
    folder = out / "operators"
    report = json.loads((out / "verify.json").read_text())
    case = next(c for c in report["cases"] if c["case"] == "operators")
    assert case["passed"]
    assert case["details"]["suite"] == "quick"
    assert set(case["details"]["files"]) == {"operators.csv", "operators_orders.csv", "summary.json"}
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["passed"] and len(summary["checks"]) == len(case["checks"])

    with open(folder / "operators.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    # Every registered formulation, both regions, all five ratios, four fields, five operators.
    registered = {f["name"] for f in json.loads(sph("list", "--json").stdout)["formulations"]}
    assert {r["formulation"] for r in rows} == registered
    assert {r["region"] for r in rows} == {"bulk", "interface"}
    assert {float(r["density_ratio"]) for r in rows} == {1.0, 0.5, 0.1, 0.01, 0.001}
    assert len({r["field"] for r in rows}) == 4 and len({r["operator"] for r in rows}) == 5
    # sph writes no Markdown; the studies package renders the tables from the CSV and JSON.
    assert not (folder / "operators.md").exists() and not (out / "verify.md").exists()
    subprocess.run([sys.executable, "-m", "studies", "verify-report", "--verify", out], check=True, cwd=ROOT,
                   capture_output=True)
    assert "Observed orders" in (folder / "operators.md").read_text()
    assert "| operators |" in (out / "verify.md").read_text()

    # The plotting script of the docs reads this CSV.
    subprocess.run([sys.executable, "-m", "studies", "operators-plot", "--csv", folder / "operators.csv",
                    "--out", tmp_path / "plots"], check=True, cwd=ROOT)
    assert (tmp_path / "plots" / "operators_error_vs_h.png").stat().st_size > 10_000
