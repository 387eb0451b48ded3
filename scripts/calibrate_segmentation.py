#!/usr/bin/python3
"""Calibrates the confusion rows of a segmentation-noise preset against a drive.

The noise model (sim/segmentation, docs/segmentation_noise.md) makes exactly
(1 - recall_c) of the pixels of every class c wrong; which pixels are wrong does not depend on
the confusion rows, only the class they take does. Over a drive, the wrong pixels of class c
are therefore

    M[c][j] = B[c][j] + D[c] * R[c][j]                                                  (1)

with B the errors whose class is set by the geometry (boundary bleed takes the class across
the edge), D[c] the number of errors whose class is drawn from the confusion row R[c]
(whole-instance, per-pixel and blob errors), both independent of R. Two `semnav eval seg`
runs with one-hot rows (every error of c drawn as class k1(c), then as k2(c) != k1(c)) give B
and D exactly; (1) then predicts the expected confusion matrix, hence global accuracy, class
average and mean IoU, of any rows R without another pass over the drive.

Calibration: the rows are R[c][j] proportional to P[c][j] * f[j] ** gamma, P the preset's
plausible confusions (its current rows: which classes c is mistaken for), f[j] the pixel
share of class j in the drive, gamma >= 0 one number per preset. gamma = 0 keeps P; a larger
gamma moves the errors of c towards the frequent classes it is confused with (a network
trained on an unbalanced street mix leans to the frequent class), so that few errors of the
large classes land on the rare ones, whose IoU they would destroy. gamma is chosen on a grid
so that the largest deviation of the expected mean IoU from the target (the paper's) over the
given drives is smallest; f is pooled over them. The global accuracy is
sum_c recall_c N_c / N whatever the rows.

Usage (from the repository root):
  scripts/calibrate_segmentation.py --semnav build/eval/cli/semnav --preset segnet \
      --drive /tmp/drives/winter_morning /tmp/drives/spring_morning --stride 10 \
      --mean-iou 0.6015 [--check DRIVE ...]
The prior P is the rows of --preset: run on an already calibrated preset, the fit returns
gamma of about 0 (the rows stay) while the drive still meets the target.
Prints the measured B/D model check, gamma, the calibrated rows as YAML and the expected
metrics; with --write FILE writes the preset with the new rows (comments are not kept).
Only Debian python3 (python3-numpy, python3-yaml).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import yaml

CLASSES = ["Sky", "Building", "Pole", "RoadMarking", "Road", "Pavement", "Tree", "SignSymbol",
           "Fence", "Vehicle", "Pedestrian", "Bike"]
K = len(CLASSES)


def load_preset(name_or_path):
    path = name_or_path if name_or_path.endswith(".yaml") else os.path.join(
        "configs", "noise", name_or_path + ".yaml")
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


def rows_of(preset):
    """The preset's confusion rows as a K x K array normalised per row (uniform if empty)."""
    r = np.zeros((K, K))
    for c, row in (preset.get("confusion") or {}).items():
        for j, w in row.items():
            r[CLASSES.index(c), CLASSES.index(j)] = float(w)
    for c in range(K):
        r[c, c] = 0.0
        s = r[c].sum()
        r[c] = r[c] / s if s > 0 else np.where(np.arange(K) == c, 0.0, 1.0 / (K - 1))
    return r


def with_rows(preset, rows, recall=None):
    p = dict(preset)
    p["confusion"] = {CLASSES[c]: {CLASSES[j]: round(float(rows[c, j]), 4)
                                   for j in range(K) if rows[c, j] > 0} for c in range(K)}
    if recall is not None:
        p["class_recall"] = {CLASSES[c]: round(float(recall[c]), 4) for c in range(K)}
    return p


def eval_seg(semnav, drive, stride, preset, seed=None):
    """Runs `semnav eval seg` with a preset dict; returns (confusion K x K, json)."""
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        yaml.safe_dump(preset, f, sort_keys=False)
        path = f.name
    try:
        cmd = [semnav, "eval", "seg", drive, "--noise", path, "--stride", str(stride), "--json"]
        if seed is not None:
            cmd += ["--seed", str(seed)]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(path)
    j = json.loads(out)
    m = np.array([[float(v) for v in j["confusion"][c][:K]] for c in CLASSES])
    return m, j


def metrics(m):
    """SegNet's metrics of a confusion matrix (sim/segmentation/metrics.h)."""
    n = m.sum(axis=1)
    tp = np.diag(m)
    fp = m.sum(axis=0) - tp
    present = n > 0
    acc = np.where(present, tp / np.maximum(n, 1), np.nan)
    seen = present | (fp > 0)
    iou = np.where(seen, tp / np.maximum(n + fp, 1), np.nan)
    return {"global": tp.sum() / n.sum(), "class_average": np.nanmean(acc[present]),
            "mean_iou": np.nanmean(iou[seen]), "class_accuracy": acc, "class_iou": iou}


def measure_model(semnav, drive, stride, preset):
    """B (geometry-set errors), D (drawn errors per class) and the diagonal, from two runs."""
    big1 = CLASSES.index("Building")
    big2 = CLASSES.index("Road")
    k1 = [big1 if c != big1 else CLASSES.index("Sky") for c in range(K)]
    k2 = [big2 if c != big2 else CLASSES.index("Pavement") for c in range(K)]
    one_hot = lambda k: np.eye(K)[k]
    ma, _ = eval_seg(semnav, drive, stride, with_rows(preset, one_hot(k1)))
    mb, _ = eval_seg(semnav, drive, stride, with_rows(preset, one_hot(k2)))
    b = ma.copy()
    d = np.zeros(K)
    for c in range(K):
        b[c, k1[c]] = mb[c, k1[c]]
        d[c] = ma[c, k1[c]] - mb[c, k1[c]]
        check = mb[c, k2[c]] - ma[c, k2[c]]
        if abs(check - d[c]) > 0.5:
            sys.exit(f"model (1) violated for {CLASSES[c]}: {d[c]} vs {check}")
    np.fill_diagonal(b, 0.0)
    return np.diag(ma).copy(), b, d


def expected(diag, b, d, rows):
    m = b + d[:, None] * rows
    np.fill_diagonal(m, diag)
    return m


def family(prior, share, gamma):
    r = prior * np.power(np.maximum(share, 1e-12), gamma)[None, :]
    return r / r.sum(axis=1, keepdims=True)


def fit_gamma(models, prior, share, target):
    """gamma in [0, 4] whose rounded rows minimise the largest deviation of the expected mean
    IoU from the target over the drives (`models`: (diag, B, D) per drive; grid of 0.005)."""
    def worst(g):
        rows = rounded_rows(family(prior, share, g))
        return max(abs(metrics(expected(*m, rows))["mean_iou"] - target) for m in models)
    return min(np.arange(0.0, 4.0, 0.005), key=worst)


def rounded_rows(rows, floor=0.01):
    """Rows rounded to 2 decimals, entries below `floor` dropped, renormalised."""
    r = np.where(rows >= floor, np.round(rows, 2), 0.0)
    return r / r.sum(axis=1, keepdims=True)


def show(label, m):
    print(f"{label}: global {100 * m['global']:.2f}, class average {100 * m['class_average']:.2f}, "
          f"mean IoU {100 * m['mean_iou']:.2f}")
    print("   " + " ".join(f"{c[:6]:>6}" for c in CLASSES))
    print("acc" + " ".join(f"{100 * v:6.1f}" for v in m["class_accuracy"]))
    print("iou" + " ".join(f"{100 * v:6.1f}" for v in m["class_iou"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--semnav", required=True)
    ap.add_argument("--preset", required=True, help="name in configs/noise or a YAML file")
    ap.add_argument("--drive", required=True, nargs="+",
                    help="drives to calibrate on (the largest deviation over them is minimised)")
    ap.add_argument("--stride", type=int, default=10)
    ap.add_argument("--mean-iou", type=float, required=True, help="target mean IoU [0, 1]")
    ap.add_argument("--gamma", type=float, help="use this gamma instead of fitting it")
    ap.add_argument("--check", nargs="*", default=[], help="more drives (stride 5) to report")
    ap.add_argument("--write", help="write the calibrated preset here")
    a = ap.parse_args()

    preset = load_preset(a.preset)
    prior = rows_of(preset)
    models, pixels = [], np.zeros(K)
    for drive in a.drive:
        diag, b, d = measure_model(a.semnav, drive, a.stride, preset)
        n = diag + b.sum(axis=1) + d
        models.append((diag, b, d))
        pixels += n
        print(f"{drive}: class share %: " + ", ".join(
            f"{c} {100 * s:.2f}" for c, s in zip(CLASSES, n / n.sum())))
        print("drawn share of errors %: " + ", ".join(
            f"{c} {100 * d[i] / max(1.0, n[i] - diag[i]):.0f}" for i, c in enumerate(CLASSES)))
        show("model (1), current rows", metrics(expected(diag, b, d, prior)))
    share = pixels / pixels.sum()  # pooled over the drives

    gamma = a.gamma if a.gamma is not None else fit_gamma(models, prior, share, a.mean_iou)
    rows = rounded_rows(family(prior, share, gamma))
    print(f"gamma = {gamma:.3f}")
    calibrated = with_rows(preset, rows)
    for drive, (diag, b, d) in zip(a.drive, models):
        n = diag + b.sum(axis=1) + d
        show(f"{drive}: model (1), calibrated rows", metrics(expected(diag, b, d, rows)))
        # What ExpectedConfusion (sim/segmentation) gives for this mix: every error drawn.
        show("all errors drawn (ExpectedConfusion), calibrated rows",
             metrics(expected(diag, np.zeros((K, K)), n - diag, rows)))
        m_new, _ = eval_seg(a.semnav, drive, a.stride, calibrated)
        show(f"measured {drive}, calibrated rows", metrics(m_new))
    for drive in a.check:
        m_check, _ = eval_seg(a.semnav, drive, 5, calibrated)
        show(f"measured {drive} (stride 5), calibrated rows", metrics(m_check))
    print("confusion:")
    for c in range(K):
        print(f"  {CLASSES[c]}: {{" + ", ".join(
            f"{CLASSES[j]}: {rows[c, j]:.2f}" for j in np.argsort(-rows[c]) if rows[c, j] > 0) + "}")
    if a.write:
        with open(a.write, "w", encoding="utf-8") as f:
            yaml.safe_dump(calibrated, f, sort_keys=False)


if __name__ == "__main__":
    main()
