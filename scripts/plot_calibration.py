#!/usr/bin/python3
"""Plots of a `seedumi calibrate all --json` report (docs/RESULTS.md).

Usage: scripts/plot_calibration.py REPORT.json OUT_DIR [--unseen REPORT2.json]
Writes overall.png (P-, P+, polynomial: free vs contact RMSE), per_object.png,
joints.png (per-joint contact RMSE heatmap), rounds.png (P+ per replay-and-refine round)
and losses.png (f0, g and Eq. 1 loss curves). Human side blue, robot side orange elsewhere;
here the three mappings get three fixed colours.
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {"p_minus": "#7f7f7f", "p_plus": "#ff7f0e", "polynomial": "#1f77b4"}
LABELS = {"p_minus": "P− (babbling only)", "p_plus": "P+ (fine-tuned)", "polynomial": "per-joint polynomial"}
NAMES = ["p_minus", "p_plus", "polynomial"]


def overall(r, out):
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    x = np.arange(2)
    for i, n in enumerate(NAMES):
        m = r["mappings"][n]
        v = [m["free_rmse_rad"] * 1e3, m["contact_rmse_rad"] * 1e3]
        bars = ax.bar(x + (i - 1) * 0.27, v, 0.27, color=COLOURS[n], label=LABELS[n])
        ax.bar_label(bars, fmt="%.1f", fontsize=8)
    ax.set_xticks(x, ["free space", "contact"])
    ax.set_ylabel("encoder-tracking RMSE (mrad)")
    ax.set_title("Held-out grasps: robot-side vs human-side encoders")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "overall.png", dpi=110)


def per_object(r, out):
    objects = r["objects"]
    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    x = np.arange(len(objects))
    for i, n in enumerate(NAMES):
        per = r["mappings"][n]["per_object"]
        v = [per[o]["contact_rmse_rad"] * 1e3 if o in per else 0 for o in objects]
        ax.bar(x + (i - 1) * 0.27, v, 0.27, color=COLOURS[n], label=LABELS[n])
    unseen = set(r.get("unseen_objects", []))
    ax.set_xticks(x, [o + (" (unseen)" if o in unseen else "") for o in objects], fontsize=8)
    ax.set_ylabel("contact RMSE (mrad)")
    ax.set_title("Contact-phase tracking per object")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "per_object.png", dpi=110)


def joints(r, out):
    names = r["joint_names"]
    data = np.array([r["mappings"][n]["joint_contact_rmse_rad"] for n in NAMES]) * 1e3
    fig, ax = plt.subplots(figsize=(9.0, 2.6))
    im = ax.imshow(data, aspect="auto", cmap="viridis")
    ax.set_yticks(range(3), [LABELS[n] for n in NAMES], fontsize=8)
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize=7)
    for i in range(data.shape[0]):
        for j in range(data.shape[1]):
            ax.text(j, i, f"{data[i, j]:.0f}", ha="center", va="center", fontsize=6,
                    color="white" if data[i, j] < data.max() * 0.6 else "black")
    fig.colorbar(im, ax=ax, label="contact RMSE (mrad)")
    ax.set_title("Per-joint contact-phase RMSE")
    fig.tight_layout()
    fig.savefig(out / "joints.png", dpi=110)


def rounds(r, out):
    rs = [x for x in r["rounds"] if "p_plus" in x]
    if not rs:
        return
    fig, ax = plt.subplots(figsize=(5.0, 3.2))
    k = [x["round"] for x in rs]
    ax.plot(k, [x["p_plus"]["free_rmse_rad"] * 1e3 for x in rs], "o-", color="#2ca02c", label="P+ free")
    ax.plot(k, [x["p_plus"]["contact_rmse_rad"] * 1e3 for x in rs], "o-", color=COLOURS["p_plus"], label="P+ contact")
    pm = r["mappings"]["p_minus"]
    ax.axhline(pm["contact_rmse_rad"] * 1e3, ls="--", color=COLOURS["p_minus"], label="P− contact")
    ax.axhline(pm["contact_rmse_rad"] * 0.5e3, ls=":", color="black", label="goal: ½ P− contact")
    ax.set_xticks(k)
    ax.set_xlabel("replay-and-refine round")
    ax.set_ylabel("held-out RMSE (mrad)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "rounds.png", dpi=110)


def losses(r, out):
    fig, axes = plt.subplots(1, 3, figsize=(10.0, 3.0))
    axes[0].semilogy(range(1, len(r["f0_loss"]) + 1), r["f0_loss"], color="#7f7f7f")
    axes[0].set_title("f_θ0 validation loss")
    for x in r["rounds"]:
        axes[1].semilogy(range(1, len(x["g_loss"]) + 1), x["g_loss"], label=f"round {x['round']}")
        axes[2].plot(range(1, len(x["finetune_loss"]) + 1), x["finetune_loss"], label=f"round {x['round']}")
    axes[1].set_title("g_φ validation loss")
    axes[2].set_title("Eq. 1 loss (fine-tuning)")
    for a in axes:
        a.set_xlabel("epoch")
    axes[1].legend(fontsize=8)
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "losses.png", dpi=110)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    r = json.load(open(sys.argv[1]))
    out = Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    for f in (overall, per_object, joints, rounds, losses):
        f(r, out)
    print("wrote", ", ".join(sorted(p.name for p in out.glob("*.png"))), "to", out)


if __name__ == "__main__":
    main()
