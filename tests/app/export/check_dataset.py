#!/usr/bin/env python3
"""Reads an exported dataset the way its trainer's loader does and prints a JSON summary.

Independent of the studio's code: Debian's h5py (ACT, robomimic) and zarr (Diffusion Policy's
ReplayBuffer layout), and the LeRobot folder's JSON files (its Parquet tables are read by DuckDB
from the C++ test). Usage: check_dataset.py FORMAT PATH
"""
import json
import os
import sys


def act(path):
    import h5py
    import numpy as np
    names = sorted(n for n in os.listdir(path) if n.startswith("episode_") and n.endswith(".hdf5"))
    episodes = []
    for name in names:
        with h5py.File(os.path.join(path, name), "r") as root:
            # tonyzhaozh/act utils.py EpisodicDataset: attrs sim, /action, qpos, images/<cam>
            sim = bool(root.attrs["sim"])
            action = root["/action"]
            qpos = root["/observations/qpos"]
            image = root["/observations/images/wrist"]
            episodes.append({
                "name": name, "sim": sim, "action_shape": list(action.shape),
                "qpos_shape": list(qpos.shape), "image_shape": list(image.shape),
                "image_dtype": str(image.dtype), "qpos_dtype": str(qpos.dtype),
                "action_first": [float(x) for x in action[0]],
                "qpos_first": [float(x) for x in qpos[0]],
                "finite": bool(np.isfinite(action[()]).all()),
            })
    return {"episodes": episodes}


def robomimic(path):
    import h5py
    with h5py.File(os.path.join(path, "demos.hdf5"), "r") as f:
        data = f["data"]
        demos = sorted(data.keys(), key=lambda k: int(k.split("_")[1]))
        out = {"total": int(data.attrs["total"]), "env_args": json.loads(data.attrs["env_args"]),
               "demos": [], "masks": {}}
        for d in demos:
            g = data[d]
            out["demos"].append({
                "name": d, "num_samples": int(g.attrs["num_samples"]),
                "actions": list(g["actions"].shape), "image": list(g["obs/wrist_image"].shape),
                "state": list(g["obs/exo_encoders"].shape),
                "next_state": list(g["next_obs/exo_encoders"].shape),
                "dones_last": int(g["dones"][-1]), "reward_last": float(g["rewards"][-1])})
        for split in f["mask"].keys():
            out["masks"][split] = sorted(x.decode() for x in f["mask"][split][:])
    return out


def zarr_buffer(path):
    import hashlib
    import zarr
    root = zarr.open(path, mode="r")  # what ReplayBuffer.copy_from_path opens
    ends = [int(x) for x in root["meta"]["episode_ends"][:]]
    data = root["data"]
    # One digest per episode over every array's rows (what ReplayBuffer.get_episode slices),
    # without the timestamp: the same source episode gives the same digest in any dataset.
    digests = []
    for begin, end in zip([0] + ends[:-1], ends):
        h = hashlib.sha256()
        for key in sorted(k for k in data.keys() if k != "timestamp"):
            h.update(key.encode())
            h.update(data[key][begin:end].tobytes())
        digests.append(h.hexdigest())
    return {"episode_ends": ends, "episode_sha256": digests,
            "arrays": {k: {"shape": list(data[k].shape), "dtype": str(data[k].dtype),
                           "chunks": list(data[k].chunks)} for k in data.keys()},
            "action_first": [float(x) for x in data["action"][0]],
            "image_mean": float(data["camera0_rgb"][0].mean())}


def lerobot(path):
    with open(os.path.join(path, "meta", "info.json")) as f:
        info = json.load(f)
    with open(os.path.join(path, "meta", "stats.json")) as f:
        stats = json.load(f)
    data_file = info["data_path"].format(chunk_index=0, file_index=0)
    video_file = info["video_path"].format(video_key="observation.images.wrist", chunk_index=0,
                                           file_index=0)
    return {"info": info, "stats_keys": sorted(stats.keys()),
            "data_exists": os.path.isfile(os.path.join(path, data_file)),
            "video_exists": os.path.isfile(os.path.join(path, video_file)),
            "data_file": os.path.join(path, data_file),
            "video_file": os.path.join(path, video_file)}


def main():
    fmt, path = sys.argv[1], sys.argv[2]
    try:
        out = {"act": act, "robomimic": robomimic, "zarr": zarr_buffer, "lerobot": lerobot}[fmt](path)
    except ImportError as e:
        print(json.dumps({"error": f"{e}: apt-get install python3-h5py python3-zarr"}))
        return 3
    with open(os.path.join(path, "manifest.json")) as f:
        out["manifest"] = json.load(f)
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
