#!/usr/bin/python3
"""Plots of a `seedumi calibrate all --json` report (docs/RESULTS.md).

Usage: scripts/plot_calibration.py REPORT.json OUT_DIR [--unseen REPORT2.json]
Writes overall.png (every mapping in the report: free, contact, hold, moving and
contact-excess RMSE; contact split by the human side's ground truth, hold from the human
encoders), per_object.png (contact and contact-excess per object), joints.png (per-joint
contact-excess heatmap), rounds.png (P+ per replay-and-refine round) and losses.png (f0, g and
Eq. 1 loss curves). Each mapping gets a fixed colour. A report from before the baselines (three
mappings, no hold/excess figures) plots what it has.
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {"p_minus": "#7f7f7f", "p_plus": "#ff7f0e", "polynomial": "#1f77b4",
           "robot_unit_inverse": "#2ca02c", "p_minus_offset": "#9467bd", "polynomial_paired": "#17becf"}
LABELS = {"p_minus": "P− (babbling only)", "p_plus": "P+ (fine-tuned)",
          "polynomial": "polynomial (babbling)", "robot_unit_inverse": "robot unit's inverse (sim oracle)",
          "p_minus_offset": "P− + free-space offset", "polynomial_paired": "polynomial (paired refit)"}
ORDER = list(LABELS)
PHASES = [("free_rmse_rad", "free space"), ("contact_rmse_rad", "contact"), ("hold_rmse_rad", "hold"),
          ("moving_rmse_rad", "moving"), ("contact_excess_rad", "contact excess")]


def names_of(r):
    return [n for n in ORDER if n in r["mappings"]]


def overall(r, out):
    names = names_of(r)
    phases = [p for p in PHASES if p[0] in r["mappings"]["p_minus"]]
    fig, ax = plt.subplots(figsize=(9.0, 3.8))
    x = np.arange(len(phases))
    w = 0.8 / len(names)
    for i, n in enumerate(names):
        m = r["mappings"][n]
        v = [m[k] * 1e3 for k, _ in phases]
        bars = ax.bar(x + (i - (len(names) - 1) / 2) * w, v, w, color=COLOURS[n], label=LABELS[n])
        ax.bar_label(bars, fmt="%.0f", fontsize=6)
    ax.set_xticks(x, [label for _, label in phases])
    ax.set_ylabel("encoder-tracking RMSE (mrad)")
    ax.set_title("Held-out grasps: contact by the human side's ground truth, hold from its encoders",
                 fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out / "overall.png", dpi=110)


def per_object(r, out):
    objects = r["objects"]
    names = names_of(r)
    keys = [k for k in ("contact_rmse_rad", "contact_excess_rad") if k in r["mappings"]["p_minus"]]
    fig, axes = plt.subplots(len(keys), 1, figsize=(8.5, 3.2 * len(keys)), squeeze=False)
    x = np.arange(len(objects))
    w = 0.8 / len(names)
    unseen = set(r.get("unseen_objects", []))
    for ax, key in zip(axes[:, 0], keys):
        for i, n in enumerate(names):
            per = r["mappings"][n]["per_object"]
            v = [per[o][key] * 1e3 if o in per else 0 for o in objects]
            ax.bar(x + (i - (len(names) - 1) / 2) * w, v, w, color=COLOURS[n], label=LABELS[n])
        ax.set_xticks(x, [o + (" (unseen)" if o in unseen else "") for o in objects], fontsize=8)
        ax.set_ylabel(("contact RMSE" if key == "contact_rmse_rad" else "contact excess") + " (mrad)")
    axes[0, 0].set_title("Per object (contact by the human side's ground truth)")
    axes[0, 0].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out / "per_object.png", dpi=110)


def joints(r, out):
    names = names_of(r)
    jn = r["joint_names"]
    key = "joint_contact_excess_rad" if "joint_contact_excess_rad" in r["mappings"]["p_minus"] \
        else "joint_contact_rmse_rad"
    data = np.array([r["mappings"][n][key] for n in names]) * 1e3
    fig, ax = plt.subplots(figsize=(9.0, 0.5 * len(names) + 1.2))
    im = ax.imshow(data, aspect="auto", cmap="viridis")
    ax.set_yticks(range(len(names)), [LABELS[n] for n in names], fontsize=8)
    ax.set_xticks(range(len(jn)), jn, rotation=60, ha="right", fontsize=7)
    for i in range(data.shape[0]):
        for j in range(data.shape[1]):
            ax.text(j, i, f"{data[i, j]:.0f}", ha="center", va="center", fontsize=6,
                    color="white" if data[i, j] < data.max() * 0.6 else "black")
    what = "contact excess" if key == "joint_contact_excess_rad" else "contact RMSE"
    fig.colorbar(im, ax=ax, label=what + " (mrad)")
    ax.set_title("Per-joint " + what)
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
