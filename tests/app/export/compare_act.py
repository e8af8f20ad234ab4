#!/usr/bin/env python3
"""Compares ACT datasets written from the same episodes, with h5py as the ACT loader reads them.

Usage: compare_act.py BASE OTHER [OTHER...]. Prints JSON: for each dataset its episode lengths and
how many trailing rows repeat the row before them; for each OTHER against BASE, per episode, the
largest difference of the hand actions (columns 6..), of the wrist actions (0..5), of qpos and of
the images over the frames both have. JPEG episodes (act-plus-plus's `compress` attribute) are
decoded the way act-plus-plus's EpisodicDataset does it: cv2.imdecode(row, 1) on each zero-padded
row of /observations/images/<cam>; /compress_len must be (n_cam, T) and cover each JPEG.
"""
import json
import os
import sys

import h5py
import numpy as np

try:
    import cv2  # act-plus-plus's decoder; only JPEG datasets need it
except ImportError:
    cv2 = None


def images_of(root):
    images = root["/observations/images/wrist"][()]
    if not root.attrs.get("compress", False):
        return images, False
    lens = root["/compress_len"][()]
    assert lens.shape == (1, len(images)), lens.shape
    assert cv2 is not None, "a JPEG ACT dataset needs python3-opencv to decode"
    decoded = []
    for t, row in enumerate(images):
        n = int(lens[0, t])
        assert 0 < n <= row.shape[0] and row[n - 2] == 0xFF and row[n - 1] == 0xD9, (t, n)
        decoded.append(np.array(cv2.imdecode(row, 1)))
    return np.stack(decoded), True


def episodes(path):
    names = sorted((n for n in os.listdir(path) if n.startswith("episode_") and n.endswith(".hdf5")),
                   key=lambda n: int(n[len("episode_"):-len(".hdf5")]))
    out = []
    for name in names:
        with h5py.File(os.path.join(path, name), "r") as root:
            image, compressed = images_of(root)
            out.append({"action": root["/action"][()], "qpos": root["/observations/qpos"][()],
                        "image": image, "compressed": compressed,
                        "bytes": os.path.getsize(os.path.join(path, name))})
    return out


def trailing_repeats(a):
    n = 0
    while n + 1 < len(a) and np.array_equal(a[-1 - n], a[-2 - n]):
        n += 1
    return n


def describe(eps):
    return {"lengths": [len(e["action"]) for e in eps],
            "trailing_repeats": [trailing_repeats(e["action"]) for e in eps],
            "compressed": [e["compressed"] for e in eps], "bytes": [e["bytes"] for e in eps]}


def compare(base, other):
    out = []
    for b, o in zip(base, other):
        n = min(len(b["action"]), len(o["action"]))
        diff = np.abs(b["action"][:n].astype(np.float64) - o["action"][:n].astype(np.float64))
        image_diff = np.abs(b["image"][:n].astype(np.int16) - o["image"][:n].astype(np.int16))
        out.append({"frames": n, "hand_max": float(diff[:, 6:].max()),
                    "hand_mean": float(diff[:, 6:].mean()), "wrist_max": float(diff[:, :6].max()),
                    "qpos_max": float(np.abs(b["qpos"][:n] - o["qpos"][:n]).max()),
                    "image_max": int(image_diff.max()),
                    "image_mean": float(image_diff.mean()),
                    # per channel: a swapped R and B would show as a large red-blue difference
                    "image_channel_mean": [float(image_diff[..., c].mean()) for c in range(3)]})
    return out


def main():
    base = episodes(sys.argv[1])
    result = {"base": describe(base), "others": []}
    for path in sys.argv[2:]:
        other = episodes(path)
        result["others"].append({"path": path, **describe(other), "vs_base": compare(base, other)})
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
