#!/usr/bin/python3
"""Plots for the report of `semnav run` / `semnav sweep` (docs/experiments.md "Report").

Usage: /usr/bin/python3 scripts/report_plots.py OUT/metrics.json OUT/plots

Reads metrics.json (its "runs", "tables" and "sweep" sections) and the run and drive folders it
names, writes PNG files into the plots folder and plots.json:
  {"files": [{"name", "title", "file"}], "errors": [{"name", "error"}]}
Each plot is made on its own: one that fails is listed in "errors" and the others are still
made, so the report never loses its tables or the other plots. Needs Debian's
python3-matplotlib and python3-numpy (call /usr/bin/python3, not a pyenv python).

Plots: top-down trajectories (truth from the drive's mav0/state_groundtruth_estimate0, the runs'
trajectory.csv without and with the gate), position error over distance travelled, error CDFs,
the gate's decisions per true class (eval.json gate.by_true_class), a sample frame beside its
ground-truth and noisy label masks (CamVid palette), and the sweep curves (error and gate
precision/recall against the label-error rate, per policy: mean ± std over seeds and drives,
the min-max band, and each run as a dot).
"""

import json
import os
import sqlite3
import sys
import traceback

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Label index order of nav/core/semantic_class.h (0..11; 255 = void) and the SegNet/CamVid
# palette (NOTES.md); RoadMarking, the paper's 12th class, in white.
CLASSES = ["Sky", "Building", "Pole", "RoadMarking", "Road", "Pavement", "Tree", "SignSymbol",
           "Fence", "Vehicle", "Pedestrian", "Bike"]
PALETTE = np.array([[128, 128, 128], [128, 0, 0], [192, 192, 128], [255, 255, 255],
                    [128, 64, 128], [60, 40, 222], [128, 128, 0], [192, 128, 128],
                    [64, 64, 128], [64, 0, 128], [64, 64, 0], [0, 128, 192]], dtype=np.uint8)
SIDE_STYLE = {"without": ("tab:red", "without selection"), "with": ("tab:blue", "with selection")}


def read_euroc(path):
    """(t_ns, positions Nx3) of a EuRoC state CSV (timestamp, p_x, p_y, p_z, ...)."""
    data = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    return data[:, 0].astype(np.int64), data[:, 1:4]


def position_errors(run_dir, drive_dir):
    """(distance travelled [m], position error [m]) of a run against its drive's truth."""
    t_truth, p_truth = read_euroc(os.path.join(drive_dir, "mav0", "state_groundtruth_estimate0", "data.csv"))
    t_est, p_est = read_euroc(os.path.join(run_dir, "trajectory.csv"))
    index = np.clip(np.searchsorted(t_truth, t_est), 0, len(t_truth) - 1)
    err = np.linalg.norm(p_est - p_truth[index], axis=1)
    steps = np.linalg.norm(np.diff(p_truth, axis=0), axis=1)
    dist = np.concatenate([[0.0], np.cumsum(steps)])[index]
    return dist - dist[0], err


def label_rgb(path):
    img = plt.imread(path)
    labels = np.rint(img * 255).astype(np.int32) if img.dtype != np.uint8 else img.astype(np.int32)
    if labels.ndim == 3:
        labels = labels[:, :, 0]
    rgb = np.zeros(labels.shape + (3,), dtype=np.uint8)
    valid = labels < len(CLASSES)
    rgb[valid] = PALETTE[labels[valid]]
    return rgb


def ok_runs(metrics, kind=None):
    return [r for r in metrics.get("runs", []) if r.get("ok") and (kind is None or r["kind"] == kind)]


def plot_trajectories(metrics, out):
    runs = ok_runs(metrics)
    if not runs:
        raise RuntimeError("no finished runs")
    drives = sorted({(r["drive"], r["drive_dir"]) for r in runs})
    fig, axes = plt.subplots(1, len(drives), figsize=(6 * len(drives), 5.5), squeeze=False)
    for ax, (drive, drive_dir) in zip(axes[0], drives):
        _, truth = read_euroc(os.path.join(drive_dir, "mav0", "state_groundtruth_estimate0", "data.csv"))
        ax.plot(truth[:, 0], truth[:, 1], "k-", lw=2, label="truth")
        for r in runs:
            if r["drive"] != drive:
                continue
            _, est = read_euroc(os.path.join(r["run_dir"], "trajectory.csv"))
            color, name = SIDE_STYLE.get(r["side"], ("tab:green", r["side"]))
            ls = "-" if r["kind"] == "odometry" else "--"
            ax.plot(est[:, 0], est[:, 1], ls, color=color, lw=1,
                    label=f"{r['kind']} {name} ({r['gate']}, seed {r['seed']})")
        ax.set_title(drive)
        ax.set_xlabel("x east [m]")
        ax.set_ylabel("y north [m]")
        ax.axis("equal")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_errors(metrics, out_distance, out_cdf):
    """One panel per run kind (odometry errors are metres, localization errors centimetres),
    colour by side (without / with selection), line style by drive."""
    runs = ok_runs(metrics)
    if not runs:
        raise RuntimeError("no finished runs")
    kinds = sorted({r["kind"] for r in runs})
    drives = sorted({r["drive"] for r in runs})
    styles = ["-", ":", "-.", "--"]
    fig_d, axes_d = plt.subplots(1, len(kinds), figsize=(6.5 * len(kinds), 4.5), squeeze=False)
    fig_c, axes_c = plt.subplots(1, len(kinds), figsize=(5.5 * len(kinds), 4.5), squeeze=False)
    for ax_d, ax_c, kind in zip(axes_d[0], axes_c[0], kinds):
        for r in (r for r in runs if r["kind"] == kind):
            dist, err = position_errors(r["run_dir"], r["drive_dir"])
            color, name = SIDE_STYLE.get(r["side"], ("tab:green", r["side"]))
            ls = styles[drives.index(r["drive"]) % len(styles)]
            label = f"{r['drive']} {name}"
            ax_d.plot(dist, err, ls, color=color, lw=1.2, label=label, alpha=0.85)
            e = np.sort(err)
            ax_c.plot(e, np.arange(1, len(e) + 1) / len(e), ls, color=color, lw=1.2, label=label, alpha=0.85)
        ax_d.set_title(kind)
        ax_d.set_xlabel("distance travelled [m]")
        ax_d.set_ylabel("position error [m]")
        ax_c.set_title(kind)
        ax_c.set_xlabel("position error [m]")
        ax_c.set_ylabel("fraction of poses")
        for ax in (ax_d, ax_c):
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
    for fig, out in ((fig_d, out_distance), (fig_c, out_cdf)):
        fig.tight_layout()
        fig.savefig(out, dpi=90)
        plt.close(fig)


def plot_landmark_maps(metrics, out):
    """Top-down landmark maps of the experiment's map steps (SQLite `landmarks` table, ENU x/y),
    coloured by semantic class in the CamVid palette, over the mapping drive's true path."""
    maps = [st for st in metrics.get("steps", [])
            if st.get("kind") == "map" and os.path.exists(os.path.join(st["dir"], "map.sqlite"))]
    if not maps:
        raise RuntimeError("no finished map step")
    fig, axes = plt.subplots(1, len(maps), figsize=(6.5 * len(maps), 6), squeeze=False)
    for ax, st in zip(axes[0], maps):
        db = sqlite3.connect(f"file:{os.path.join(st['dir'], 'map.sqlite')}?mode=ro", uri=True)
        try:
            rows = db.execute("SELECT x, y, semantic_class FROM landmarks").fetchall()
            source = db.execute("SELECT value FROM metadata WHERE key = 'source_drive'").fetchone()
        finally:
            db.close()
        if source:
            truth_csv = os.path.join(source[0], "mav0", "state_groundtruth_estimate0", "data.csv")
            if os.path.exists(truth_csv):
                _, truth = read_euroc(truth_csv)
                ax.plot(truth[:, 0], truth[:, 1], "k-", lw=1, label="mapping drive (truth)")
        for c, name in enumerate(CLASSES):
            pts = np.array([(x, y) for x, y, cls in rows if cls == name], dtype=float)
            if len(pts) == 0:
                continue
            ax.scatter(pts[:, 0], pts[:, 1], s=1.5, color=PALETTE[c] / 255.0, edgecolors="none",
                       label=f"{name} ({len(pts)})")
        ax.set_facecolor("#c4c4c4")  # mid grey: white RoadMarking and grey Sky both show
        ax.set_title(f"{st['label']}: {len(rows)} landmarks")
        ax.set_xlabel("x east [m]")
        ax.set_ylabel("y north [m]")
        ax.axis("equal")
        ax.legend(fontsize=7, markerscale=6, loc="best")
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_gate_confusion(metrics, out):
    rows = []
    for r in ok_runs(metrics):
        with open(r["eval"]) as f:
            ev = json.load(f)
        by_class = ev.get("gate", {}).get("by_true_class", {})
        if by_class and r["side"] == "with":
            rows.append((f"{r['drive']} {r['kind']} ({r['gate']})", by_class))
    if not rows:
        raise RuntimeError("no gated run with per-class gate numbers")
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 3.2 * len(rows)), squeeze=False)
    for ax, (title, by_class) in zip(axes[:, 0], rows):
        names = [c for c in CLASSES if c in by_class]
        acc = np.array([by_class[c].get("accepted", 0) for c in names], dtype=float)
        rej = np.array([by_class[c].get("rejected", 0) for c in names], dtype=float)
        und = np.array([by_class[c].get("undecided", 0) for c in names], dtype=float)
        x = np.arange(len(names))
        ax.bar(x, acc, color="tab:green", label="accepted")
        ax.bar(x, rej, bottom=acc, color="tab:red", label="rejected")
        ax.bar(x, und, bottom=acc + rej, color="tab:gray", label="undecided")
        ax.set_xticks(x)
        ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("tracks (by true class)")
        ax.set_title(title)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_sample_frame(metrics, out):
    # Prefer a drive that exported its noisy labels (mav0/seg0).
    drive_dirs = sorted(metrics.get("drives", {}).values(),
                        key=lambda d: not os.path.isdir(os.path.join(d, "mav0", "seg0")))
    drive_dirs = [d for d in drive_dirs if os.path.isdir(os.path.join(d, "mav0", "cam0", "data"))]
    if not drive_dirs:
        raise RuntimeError("no drive folder with camera frames")
    drive = drive_dirs[0]
    frames = sorted(os.listdir(os.path.join(drive, "mav0", "cam0", "data")),
                    key=lambda n: int(os.path.splitext(n)[0]))
    name = frames[len(frames) // 2]
    image = plt.imread(os.path.join(drive, "mav0", "cam0", "data", name))
    panels = [("camera " + name, image, "gray")]
    gt = os.path.join(drive, "mav0", "labels0", "data", name)
    if os.path.exists(gt):
        panels.append(("ground-truth labels", label_rgb(gt), None))
    noisy = os.path.join(drive, "mav0", "seg0", "data", name)
    if os.path.exists(noisy):
        panels.append(("noisy labels (the drive's segmentation model)", label_rgb(noisy), None))
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4), squeeze=False)
    for ax, (title, img, cmap) in zip(axes[0], panels):
        ax.imshow(img, cmap=cmap)
        ax.set_title(title, fontsize=9)
        ax.axis("off")
    fig.suptitle(os.path.basename(os.path.dirname(drive)), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


# Fixed order and colours of the gate policies in the sweep plots (then any other policy).
POLICY_STYLE = {"off": ("tab:red", "off (no gate)"), "mode": ("tab:blue", "mode"),
                "bayes": ("tab:green", "bayes")}


def plot_sweep(metrics, out):
    sweep = metrics.get("sweep", {})
    curves = sweep.get("curves", {})
    if not curves:
        raise RuntimeError("no sweep curves")
    points = [p for p in sweep.get("points", []) if "error" not in p]
    panels = [("ate_rmse_m", "ATE RMS [m] (lower is better)"), ("drift_pct", "drift [%] (lower is better)"),
              ("gate_precision", "gate precision (higher is better)"),
              ("gate_recall", "gate recall (higher is better)")]
    policies = [p for p in POLICY_STYLE if p in curves] + sorted(p for p in curves if p not in POLICY_STYLE)
    rates = sorted({c["label_error_rate"] for pts in curves.values() for c in pts})
    seeds = sorted({p["seed"] for p in points})
    drives = sorted({p["drive"] for p in points})
    # Policies side by side at each rate, so their bands and seeds do not hide each other.
    step = min(np.diff(rates)) if len(rates) > 1 else 0.1
    offset = {pol: (i - (len(policies) - 1) / 2) * 0.06 * step for i, pol in enumerate(policies)}
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    handles = {}
    for ax, (key, label) in zip(axes.flat, panels):
        drawn = False
        for policy in policies:
            color, name = POLICY_STYLE.get(policy, ("tab:purple", policy))
            pts = [c for c in curves[policy] if isinstance(c.get(key), dict)]
            if not pts:
                continue
            drawn = True
            x = np.array([c["label_error_rate"] for c in pts]) + offset[policy]
            mean = np.array([c[key]["mean"] for c in pts])
            std = np.array([c[key]["std"] if c[key].get("std") is not None else 0.0 for c in pts])
            lo = np.array([c[key]["min"] for c in pts])
            hi = np.array([c[key]["max"] for c in pts])
            ax.fill_between(x, lo, hi, color=color, alpha=0.12, lw=0)
            line = ax.errorbar(x, mean, yerr=std, fmt="o-", color=color, lw=1.5, ms=4, capsize=3)
            handles[policy] = (line, name)
            # Every seed's run as a small dot.
            for p in points:
                if p.get("policy") == policy and isinstance(p.get(key), (int, float)):
                    ax.plot(p["label_error_rate"] + offset[policy], p[key], "o", color=color, ms=3.5, mfc="white",
                            mew=0.8, alpha=0.9, zorder=3)
        if not drawn:
            ax.text(0.5, 0.5, "no values\n(e.g. drift needs >= 100 m of drive)", ha="center", va="center",
                    transform=ax.transAxes, color="gray")
        ax.set_xlim(rates[0] - 0.4 * step, rates[-1] + 0.4 * step)
        ax.set_xticks(rates)
        ax.set_xticklabels([f"{r:g}" for r in rates])
        ax.set_xlabel("label-error rate of the segmentation")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if handles:
        fig.legend([h for h, _ in handles.values()], [n for _, n in handles.values()], title="gate policy",
                   loc="upper center", ncol=len(handles), fontsize=9, title_fontsize=9,
                   bbox_to_anchor=(0.5, 0.965))
    fig.suptitle(f"Sweep over {len(drives)} drive(s) x {len(seeds)} seed(s): mean ± std (bars), "
                 f"min-max (band), each run (dots)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.91))
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: report_plots.py METRICS.json PLOT_DIR\n")
        return 2
    with open(argv[1]) as f:
        metrics = json.load(f)
    out_dir = argv[2]
    os.makedirs(out_dir, exist_ok=True)
    files, errors = [], []

    def make(name, title, fn, *outputs):
        try:
            fn(metrics, *[os.path.join(out_dir, o[0]) for o in outputs])
            for file, t in outputs:
                files.append({"name": os.path.splitext(file)[0], "title": t, "file": file})
        except Exception as e:  # one plot's failure must not stop the others
            errors.append({"name": name, "error": f"{type(e).__name__}: {e}"})
            traceback.print_exc(file=sys.stderr)

    if metrics.get("runs"):
        make("trajectories", "Top-down trajectories", plot_trajectories,
             ("trajectories.png", "Top-down trajectories (truth, without and with selection)"))
        make("errors", "Position error", plot_errors,
             ("error_over_distance.png", "Position error over distance travelled"),
             ("error_cdf.png", "Position error CDF"))
        make("landmark_maps", "Landmark maps", plot_landmark_maps,
             ("landmark_maps.png", "Map landmarks by semantic class (without and with selection)"))
        make("gate_confusion", "Gate decisions per true class", plot_gate_confusion,
             ("gate_confusion.png", "Gate decisions per true class (runs with selection)"))
    if metrics.get("sweep"):
        make("sweep", "Sweep curves", plot_sweep,
             ("sweep_curves.png", "Error and gate precision/recall vs label-error rate per gate policy "
                                  "(mean ± std over seeds, band min-max, dots single runs)"))
    make("sample_frame", "Sample frame", plot_sample_frame,
         ("sample_frame.png", "Sample frame, ground-truth and noisy labels (CamVid palette)"))
    with open(os.path.join(out_dir, "plots.json"), "w") as f:
        json.dump({"files": files, "errors": errors}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
