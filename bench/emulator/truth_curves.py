#!/usr/bin/env python3
"""The calibration's DEM truth curves, taken from the held-out check store.

    bench/emulator/truth_curves.py CHECK.sqlite OUT_DIR [--json-seed 2]

CHECK.sqlite is what `rheo sweep --design examples/emulator/opalinski-2016-check.toml` wrote: three
parameter sets off the training design's points, at 4, 8 and 16 kPa, DEM seeds 2 and 3. Each
parameter set and seed becomes one truth curve with its points at all three normal stresses
(OUT_DIR/truth-curves.json, what tests/emulator/calibration_dem_test.cpp reads); the 8 kPa run of
each parameter set at --json-seed is written as `rheo simulate --json` wrote it
(OUT_DIR/truth-check-K.json, an input for `rheo calibrate` in the README and
bench/emulator/run_bench.sh).
"""
import argparse
import json
import sqlite3
import sys

KEPT = ("gamma_dot_per_s", "sigma_Pa", "ratio", "ratio_se", "solid_fraction", "solid_fraction_se", "inertial_number")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("store")
    ap.add_argument("out_dir")
    ap.add_argument("--json-seed", type=int, default=2, help="DEM seed of the truth-check-K.json files (default 2)")
    a = ap.parse_args()
    db = sqlite3.connect(f"file:{a.store}?mode=ro", uri=True)
    rows = db.execute(
        "SELECT id, parameters_json, result_json, software_version FROM simulations WHERE kind = 'dem-shear-cell-2d'"
    ).fetchall()
    curves = {}
    for sim_id, par_json, res_json, version in rows:
        par, res = json.loads(par_json), json.loads(res_json)
        seed = par.get("numerics", {}).get("seed")
        sweep = par.get("sweep", {})
        if "point" not in sweep or "free" not in sweep:
            sys.exit(f"{a.store}: simulation {sim_id} was not made by a sweep (no sweep.point, sweep.free)")
        k = sweep["point"]
        c = curves.setdefault((k, seed), {"name": f"check point {k + 1} seed {seed}", "seed": seed,
                                  "parameters": sweep["free"],
                                  "made_by": f"{sweep.get('name', '?')} in {a.store} ({version})", "points": []})
        c["points"] += [{key: p[key] for key in KEPT} for p in res["points"]]
        if seed == a.json_seed and abs(par["cell"]["normal-stress-Pa"] - 8000) < 1e-6:
            with open(f"{a.out_dir}/truth-check-{k + 1}.json", "w") as f:
                json.dump(res, f, indent=1)
                f.write("\n")
    if len({k for k, _ in curves}) != 3:
        sys.exit(f"{a.store}: expected 3 parameter sets, found {len({k for k, _ in curves})}")
    out = [curves[k] for k in sorted(curves)]
    for c in out:
        c["points"].sort(key=lambda p: (p["sigma_Pa"], p["gamma_dot_per_s"]))
    with open(f"{a.out_dir}/truth-curves.json", "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    for c in out:
        print(f"{c['name']}: {c['parameters']}, {len(c['points'])} points")
    return 0


if __name__ == "__main__":
    sys.exit(main())
