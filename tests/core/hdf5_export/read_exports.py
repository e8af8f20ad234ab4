"""Reads the studio's ACT and robomimic HDF5 exports the way the training
loaders do (h5py + numpy only, no torch) and prints what it saw as JSON, for
tests/core/test_act_robomimic_writers.cpp to compare against what it wrote.

  read_exports.py act <episode.hdf5> <cam,cam,...> <start_ts>
  read_exports.py robomimic <file.hdf5>

The access patterns follow tonyzhaozh/act and MarkFzp/act-plus-plus utils.py
(EpisodicDataset.__getitem__, get_norm_stats) and robomimic's
utils/dataset.py (SequenceDataset) and utils/file_utils.py
(get_env_metadata_from_dataset).
"""
import json
import sys

try:
    import h5py
    import numpy as np
except ImportError as error:  # the C++ test turns this into a failure with a hint
    print(f"missing module: {error.name}", file=sys.stderr)
    sys.exit(3)


def plain(value):
    """A JSON-able copy of an attribute or array value."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "S":
            return [v.decode("utf-8") for v in value.tolist()]
        return value.tolist()
    if isinstance(value, (bytes, np.bytes_)):
        return bytes(value).decode("utf-8")
    if isinstance(value, np.generic):
        return value.item()
    return value


def describe_attrs(obj):
    return {
        name: {"value": plain(value), "pytype": type(value).__name__}
        for name, value in obj.attrs.items()
    }


def describe_file(f, with_values=True):
    """Every group's attributes and every dataset's shape, dtype, chunks, values."""
    out = {"attrs": {"/": describe_attrs(f)}, "datasets": {}}

    def visit(name, obj):
        path = "/" + name
        if isinstance(obj, h5py.Dataset):
            entry = {
                "shape": list(obj.shape),
                "dtype": str(obj.dtype),
                "chunks": list(obj.chunks) if obj.chunks else None,
                "attrs": describe_attrs(obj),
            }
            if with_values:
                entry["values"] = plain(obj[()])
            out["datasets"][path] = entry
        else:
            out["attrs"][path] = describe_attrs(obj)

    f.visititems(visit)
    return out


def read_act(path, camera_names, start_ts):
    with h5py.File(path, "r") as root:
        out = describe_file(root)
        # EpisodicDataset.__getitem__ (ACT; act-plus-plus adds compress).
        is_sim = root.attrs["sim"]
        compressed = root.attrs.get("compress", False)
        original_action_shape = root["/action"].shape
        episode_len = original_action_shape[0]
        qpos = root["/observations/qpos"][start_ts]
        qvel = root["/observations/qvel"][start_ts]
        image_dict = dict()
        for cam_name in camera_names:
            image_dict[cam_name] = root[f"/observations/images/{cam_name}"][start_ts]
        if is_sim:
            action = root["/action"][start_ts:]
            action_len = episode_len - start_ts
        else:
            action = root["/action"][max(0, start_ts - 1):]
            action_len = episode_len - max(0, start_ts - 1)
        padded_action = np.zeros(original_action_shape, dtype=np.float32)
        padded_action[:action_len] = action
        loader = {
            "is_sim_truthy": bool(is_sim),
            "is_sim_pytype": type(is_sim).__name__,
            "compressed_truthy": bool(compressed),
            "original_action_shape": list(original_action_shape),
            "qpos": qpos.astype(np.float64).tolist(),
            "qpos_dtype": str(qpos.dtype),
            "qvel": qvel.astype(np.float64).tolist(),
            "action_len": int(action_len),
            "first_action": padded_action[0].astype(np.float64).tolist(),
            "images": {},
        }
        if compressed:
            # act-plus-plus hands the padded row to cv2.imdecode; the lengths
            # come from /compress_len (n_cam, T), in camera order.
            compress_len = root["/compress_len"][()]
            loader["compress_len_shape"] = list(compress_len.shape)
            for cam_id, cam_name in enumerate(camera_names):
                row = image_dict[cam_name]
                length = int(compress_len[cam_id, start_ts])
                loader["images"][cam_name] = {
                    "shape": list(row.shape),
                    "dtype": str(row.dtype),
                    "jpeg": row[:length].tolist(),
                    "padding_is_zero": bool(np.all(row[length:] == 0)),
                }
        else:
            all_cam_images = np.stack([image_dict[c] for c in camera_names], axis=0)
            loader["stacked_images_shape"] = list(all_cam_images.shape)
            for cam_name in camera_names:
                image = image_dict[cam_name]
                loader["images"][cam_name] = {
                    "shape": list(image.shape),
                    "dtype": str(image.dtype),
                    "values": image.reshape(-1).tolist(),
                }
        out["loader"] = loader
    return out


def read_robomimic(path):
    # SequenceDataset.hdf5_file opens it like this.
    with h5py.File(path, "r", swmr=True, libver="latest") as f:
        out = describe_file(f)
        data_attrs = f["data"].attrs
        env_args = data_attrs["env_args"]
        loader = {
            "total": int(data_attrs["total"]),
            "total_pytype": type(data_attrs["total"]).__name__,
            "env_args_pytype": type(env_args).__name__,
            "env_meta": json.loads(env_args),  # get_env_metadata_from_dataset
        }
        # load_demo_info: all demos, sorted by the number after "demo_".
        demos = list(f["data"].keys())
        inds = np.argsort([int(elem[5:]) for elem in demos])
        demos = [demos[i] for i in inds]
        loader["demos"] = demos
        loader["num_samples"] = {
            ep: int(f["data/{}".format(ep)].attrs["num_samples"]) for ep in demos
        }
        masks = {}
        if "mask" in f:
            for split in f["mask"].keys():
                masks[split] = [
                    elem.decode("utf-8") for elem in np.array(f["mask/{}".format(split)][:])
                ]
        loader["masks"] = masks
        # load_dataset_in_memory casts dataset keys to float32.
        loader["actions_as_float32_shape"] = {
            ep: list(f["data/{}/actions".format(ep)][()].astype("float32").shape) for ep in demos
        }
        out["loader"] = loader
    return out


def main():
    mode = sys.argv[1]
    if mode == "act":
        cameras = [c for c in sys.argv[3].split(",") if c]
        result = read_act(sys.argv[2], cameras, int(sys.argv[4]))
    elif mode == "robomimic":
        result = read_robomimic(sys.argv[2])
    else:
        raise SystemExit(f"unknown mode {mode}")
    json.dump(result, sys.stdout)


if __name__ == "__main__":
    main()
