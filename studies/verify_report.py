"""Markdown tables of a `sph verify` run (sph writes CSV and JSON only).

    build/release/solver/app/sph verify --suite quick --out results/verify
    /usr/bin/python3 -m studies verify-report --verify results/verify

Writes `verify.md` (every check: value, bound, result) next to `verify.json`,
and, when the `operators` case ran, `operators/operators.md`: interface error
against the density ratio, errors against the particle perturbation, observed
orders (predicted in brackets), the error model against the observation, the
lattice floor and the shear layer across a viscosity jump.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from studies.common import study_parser
from studies.errors import InputError
from studies.tables import write_atomically as write_text_atomically

OPERATORS = ["divergence", "gradient", "pressure_gradient", "pressure_gradient_background", "laplacian"]
PAPER_FIRST = ["monaghan", "colagrossi_landrini"]


def _g(v: float, digits: int = 5) -> str:
    """C's %.{digits}g: how sph prints its checks."""
    return f"{v:.{digits}g}"


def verify_markdown(report: dict) -> str:
    lines = ["| case | check | value | bound | result |", "|---|---|---|---|---|"]
    for case in report["cases"]:
        for c in case["checks"]:
            lines.append(f"| {case['case']} | {c['name']} | {_g(c['value'])} | {c['relation']} {_g(c['bound'])} | "
                         f"{'pass' if c['passed'] else '**FAIL**'} |")
    return "\n".join(lines) + "\n"


def _read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _ordered_formulations(rows: list[dict]) -> list[str]:
    seen = list(dict.fromkeys(r["formulation"] for r in rows))
    return [f for f in PAPER_FIRST if f in seen] + [f for f in seen if f not in PAPER_FIRST]


def _error_cell(row: dict | None) -> str:
    if row is None:
        return "–"
    if float(row["l2"]) <= float(row["rounding"]):
        return "0 (round-off)"
    return f"{float(row['l2']):.3e}"


def _number(v: float) -> str:
    return "–" if math.isnan(v) else f"{v:.3g}"


def operators_markdown(rows: list[dict], orders: list[dict], details: dict) -> str:
    md = [f"# operators ({details.get('suite', 'quick')} suite)\n",
          "Wendland C2, errors are absolute (fields of unit amplitude on the unit square); pressure gradient = "
          "-rho_i a_i, Laplacian = rho_i a_i / mu.\n"]
    if not rows:
        return "\n".join(md)
    # Reference level: the fixed-path level closest to dx = 1/40 (the growing path if no fixed one).
    path = "fixed" if any(r["refinement"] == "fixed" for r in rows) else rows[0]["refinement"]
    levels = sorted({float(r["dx"]) for r in rows if r["refinement"] == path})
    ref_dx = min(levels, key=lambda dx: abs(math.log(dx * 40.0)))
    ratios = list(dict.fromkeys(float(r["density_ratio"]) for r in rows))
    perturbations = list(dict.fromkeys(float(r["perturbation"]) for r in rows))
    interfaces = list(dict.fromkeys(r["interface"] for r in rows))
    fields = list(dict.fromkeys(r["field"] for r in rows))
    formulations = _ordered_formulations(rows)
    at_ref = {}
    for r in rows:
        if r["refinement"] == path and float(r["dx"]) == ref_dx:
            at_ref[(float(r["perturbation"]), r["interface"], float(r["density_ratio"]), r["field"], r["operator"],
                    r["formulation"], r["region"])] = r
    h_over_dx = next(float(r["h_over_dx"]) for r in at_ref.values())

    for interface in interfaces:
        md.append(f"\n### Interface L2 error against the density ratio: {interface} interface, regular lattice, "
                  f"dx = 1/{1 / ref_dx:.0f}, h/dx = {h_over_dx:.3g}\n")
        md.append("| operator | field | formulation | bulk (ratio 1)" + "".join(f" | ratio {x:g}" for x in ratios) + " |")
        md.append("|---|---|---|---" + "|---" * len(ratios) + "|")
        for op in OPERATORS:
            for field in fields:
                for f in formulations:
                    bulk = at_ref.get((0.0, interface, ratios[0], field, op, f, "bulk"))
                    if bulk is None:
                        continue
                    cells = [_error_cell(at_ref.get((0.0, interface, x, field, op, f, "interface"))) for x in ratios]
                    md.append(f"| {op} | {field} | {f} | {_error_cell(bulk)} | " + " | ".join(cells) + " |")

    if len(perturbations) > 1:
        ratio = ratios[-1]
        md.append(f"\n### L2 error against the perturbation: straight interface, ratio {ratio:g}, linear and "
                  f"trigonometric fields, dx = 1/{1 / ref_dx:.0f}, h/dx = {h_over_dx:.3g}\n")
        md.append("| operator | field | formulation | region" + "".join(f" | {a:g} dx" for a in perturbations) + " |")
        md.append("|---|---|---|---" + "|---" * len(perturbations) + "|")
        for op in OPERATORS:
            for field in ("linear", "trigonometric"):
                for f in formulations:
                    for region in ("bulk", "interface"):
                        if (0.0, "straight", ratio, field, op, f, region) not in at_ref:
                            continue
                        cells = [_error_cell(at_ref.get((a, "straight", ratio, field, op, f, region)))
                                 for a in perturbations]
                        md.append(f"| {op} | {field} | {f} | {region} | " + " | ".join(cells) + " |")

    trig = [o for o in orders if o["field"] == "trigonometric"]
    if trig:
        columns = sorted({(o["refinement"], float(o["perturbation"])) for o in trig})
        found = {(o["refinement"], float(o["perturbation"]), float(o["density_ratio"]), o["operator"],
                  o["formulation"], o["region"]): o for o in trig if o["interface"] == "straight"}
        md.append("\n### Observed orders in h (least-squares slope of log L2 error against log h), trigonometric "
                  "field, straight interface; predicted in brackets\n")
        md.append("fixed: h/dx = const; growing: h ~ dx^0.5; a: perturbation / dx\n")
        md.append("| operator | formulation | region | ratio" + "".join(f" | {p}, a = {a:g}" for p, a in columns) + " |")
        md.append("|---|---|---|---" + "|---" * len(columns) + "|")
        combos = [("colagrossi_landrini", "bulk")] + [(f, "interface") for f in formulations[::-1]]
        for op in OPERATORS:
            for f, region in combos:
                for ratio in ratios:
                    if region == "bulk" and ratio != ratios[0]:
                        continue  # bulk: one phase
                    cells, any_found = [], False
                    for p, a in columns:
                        o = found.get((p, a, ratio, op, f, region))
                        any_found = any_found or o is not None
                        if o is None:
                            cells.append("–")
                        elif o["exact"] == "1":
                            cells.append("exact")
                        else:
                            cells.append(f"{_number(float(o['order_l2']))} ({_number(float(o['predicted']))})")
                    if any_found:
                        md.append(f"| {op} | {f} | {region} | {ratio:g} | " + " | ".join(cells) + " |")

    model = details.get("model_vs_observed_trigonometric", [])
    if model:
        ops = [op for op in OPERATORS if op != "pressure_gradient_background"]
        md.append("\n### Relative L2 error, trigonometric field, regular lattice, bulk: observed / model (model = "
                  "lattice moment error + continuum smoothing error)\n")
        md.append("| path | dx | h/dx | " + " | ".join(ops) + " |")
        md.append("|---|---|---|" + "---|" * len(ops))
        for path_name in ("fixed", "growing"):
            for dx in sorted({m["dx"] for m in model if m["refinement"] == path_name}, reverse=True):
                entries = {m["operator"]: m for m in model if m["refinement"] == path_name and m["dx"] == dx}
                h = next(iter(entries.values()))["h"]
                cells = [f"{entries[op]['observed']:.4f} / {entries[op]['model']:.4f}" if op in entries else "–"
                         for op in ops]
                md.append(f"| {path_name} | 1/{1 / dx:.0f} | {h / dx:.3g} | " + " | ".join(cells) + " |")

    lattice = details.get("lattice_floor", [])
    if lattice:
        md.append("\n### Lattice floor: relative error of the operators on the infinite square lattice (polynomial "
                  "fields), by h/dx\n")
        md.append("| h/dx | first-derivative operators | Morris Laplacian (incl. eta) |\n|---|---|---|")
        for e in lattice:
            md.append(f"| {e['h_over_dx']:.4g} | {e['first_derivative']:.3e} | {e['laplacian']:.3e} |")

    shear = details.get("shear_layer", [])
    if shear:
        md.append("\n### Laminar viscosity across a viscosity jump: two-layer shear flow, equal nu, regular lattice, "
                  "h/dx = 1.4\n")
        md.append("rho_i |a_i| h / tau in the interface band (exact: 0)\n")
        md.append("| dx | ratio | L2 | max |\n|---|---|---|---|")
        for e in shear:
            md.append(f"| 1/{1 / e['dx']:.0f} | {e['density_ratio']:g} | {e['l2']:.3e} | {e['max']:.3e} |")
    return "\n".join(md) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = study_parser("verify-report", __doc__)
    parser.add_argument("--verify", type=Path, default=Path("results/verify"),
                        help="the --out folder of `sph verify` (holds verify.json)")
    args = parser.parse_args(argv)
    report_path = args.verify / "verify.json"
    try:
        report = json.loads(report_path.read_text())
    except (OSError, ValueError) as e:  # ValueError: not JSON, not UTF-8
        raise InputError(f"--verify: cannot read {report_path}: {getattr(e, 'strerror', None) or e}") from None
    write_text_atomically(args.verify / "verify.md", verify_markdown(report))
    written = [args.verify / "verify.md"]
    for case in report["cases"]:
        if case["case"] != "operators":
            continue
        folder = args.verify / "operators"
        rows = _read_csv(folder / "operators.csv")
        orders = _read_csv(folder / "operators_orders.csv")
        write_text_atomically(folder / "operators.md", operators_markdown(rows, orders, case["details"]))
        written.append(folder / "operators.md")
    for path in written:
        print(f"wrote {path}")
    return 0

