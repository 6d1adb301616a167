#!/usr/bin/env python3
# Plots the CSV of benchmarks/field_dense_vs_sparse: memory (at rest and transient peak) and time
# against the bounding-grid resolution N, log-log, one line per method, one panel per model.
#   python3 benchmarks/plot_field.py field_dense_vs_sparse.csv [-o field]  -> field_memory.png/.svg,
#                                                                           field_time.png/.svg
# SPDX-License-Identifier: AGPL-3.0-or-later
import argparse
import csv
import collections

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def load(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            for k in ("N", "threads", "active_voxels", "rest_bytes", "peak_bytes"):
                r[k] = int(float(r[k] or 0))
            for k in ("solve_seconds", "total_seconds", "max_err_voxels", "mean_err_voxels"):
                r[k] = float(r[k]) if r[k] not in ("", "nan") else float("nan")
            rows.append(r)
    return rows


def label(r):
    return r["method"] + ("" if r["method"] in ("dense", "meshToLevelSet") else " %dt" % r["threads"])


def panel(rows, key, ylabel, out, skipped_key=None):
    models = list(dict.fromkeys(r["model"] for r in rows))
    fig, axes = plt.subplots(1, len(models), figsize=(4.2 * len(models), 3.8), squeeze=False)
    for ax, m in zip(axes[0], models):
        series = collections.OrderedDict()
        for r in rows:
            if r["model"] != m:
                continue
            skipped = r["note"].startswith("skipped")
            if skipped and not skipped_key:
                continue
            y = r[skipped_key] if skipped and skipped_key else r[key]
            if y and y > 0:
                series.setdefault(label(r) + (" (estimate)" if skipped else ""), []).append((r["N"], y))
        for name, pts in series.items():
            pts.sort()
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-" if "estimate" not in name else "x--",
                      label=name, base=2)
        ax.set_title(m)
        ax.set_xlabel("bounding grid N (N³ equivalent)")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig("%s.%s" % (out, ext), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("-o", "--out", default="field")
    a = ap.parse_args()
    rows = load(a.csv)
    for r in rows:
        r["mem"] = max(r["rest_bytes"], r["peak_bytes"]) / 2**20
        r["rest_mib"] = r["rest_bytes"] / 2**20
    panel(rows, "mem", "peak memory (MiB)", a.out + "_memory", skipped_key="rest_mib")
    panel(rows, "total_seconds", "time (s)", a.out + "_time")
    print("wrote %s_memory.{png,svg}, %s_time.{png,svg}" % (a.out, a.out))


if __name__ == "__main__":
    main()
