#!/usr/bin/env python3
"""The bulk-effect table of the moist parts from the curves of run_moist_table.sh: per case and
rate the mean over the seeds of tau/sigma, phi and Z, each with the standard error of that mean
from the seed-to-seed scatter (sd / sqrt(seeds)), the change against the part off at the same
normal stress, and the particle-steps per second of the shear phase (wall clock, loaded machine)."""
import glob, json, math, os, re, statistics, sys

out = sys.argv[1]
cases = {}
for path in sorted(glob.glob(os.path.join(out, "*-seed*.json"))):
    name = re.sub(r"-seed\d+\.json$", "", os.path.basename(path))
    cases.setdefault(name, []).append(json.load(open(path)))

def mean_se(values):
    m = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")
    return m, se

def summary(curves):
    rows = {}
    for rate_index, point in enumerate(curves[0]["points"]):
        rate = point["gamma_dot_per_s"]
        pts = [c["points"][rate_index] for c in curves]
        rows[rate] = {k: mean_se([p[k] for p in pts]) for k in ("ratio", "solid_fraction", "coordination", "inertial_number")}
    return rows

def speed(curves):
    ps = [c["total_steps"] * (c["flow_particles"] + c["wall_particles"]) / c["shear_wall_s"] for c in curves]
    return statistics.median(ps)

reference = {"8000": summary(cases["off"]) if "off" in cases else None,
             "16000": summary(cases["off-16kPa"]) if "off-16kPa" in cases else None}
print("| case | seeds | rate 1/s | τ/σ | Δτ/σ vs off | φ | Δφ | Z | I | particle-steps/s |")
print("|---|---|---|---|---|---|---|---|---|---|")
for name, curves in cases.items():
    sigma = "16000" if "16kPa" in name else "8000"
    rows, ref = summary(curves), reference[sigma]
    for rate, r in rows.items():
        d_ratio = d_phi = ""
        if ref and name not in ("off", "off-16kPa"):
            d_ratio = f"{r['ratio'][0] - ref[rate]['ratio'][0]:+.4f} ± {math.hypot(r['ratio'][1], ref[rate]['ratio'][1]):.4f}"
            d_phi = f"{r['solid_fraction'][0] - ref[rate]['solid_fraction'][0]:+.4f}"
        print(f"| {name} | {len(curves)} | {rate:g} | {r['ratio'][0]:.4f} ± {r['ratio'][1]:.4f} | {d_ratio} | "
              f"{r['solid_fraction'][0]:.4f} ± {r['solid_fraction'][1]:.4f} | {d_phi} | {r['coordination'][0]:.2f} | "
              f"{r['inertial_number'][0]:.4f} | {speed(curves):.3g} |")
