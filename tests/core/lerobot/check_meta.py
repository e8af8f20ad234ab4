#!/usr/bin/env python3
"""Independent check of a LeRobot v3.0 dataset's meta/info.json and meta/stats.json
for tests/core/test_lerobot_writer.cpp, with only the standard library (Debian's
/usr/bin/python3). Checks what lerobot/datasets/{utils,dataset_metadata,
compute_stats}.py read and validate, formats the path templates the way LeRobot
does (str.format), and prints one JSON object: {"errors": [...], "info": ...,
"stats": ...}. Exit status 1 when an error was found.

Usage: python3 check_meta.py DATASET_ROOT
"""
import json
import os
import sys

STAT_KEYS = ["min", "max", "mean", "std", "count", "q01", "q10", "q50", "q90", "q99"]
INFO_KEYS = ["codebase_version", "robot_type", "total_episodes", "total_frames", "total_tasks",
             "chunks_size", "data_files_size_in_mb", "video_files_size_in_mb", "fps", "splits",
             "data_path", "video_path", "features"]
DEFAULTS = {"timestamp": "float32", "frame_index": "int64", "episode_index": "int64",
            "index": "int64", "task_index": "int64"}


def shape_of(value):
    shape = []
    while isinstance(value, list):
        shape.append(len(value))
        value = value[0] if value else None
    return shape


def main():
    root = sys.argv[1]
    errors = []
    with open(os.path.join(root, "meta", "info.json")) as f:
        info = json.load(f)
    with open(os.path.join(root, "meta", "stats.json")) as f:
        stats = json.load(f)

    for key in INFO_KEYS:
        if key not in info:
            errors.append(f"info.json lacks {key}")
    if info.get("codebase_version") != "v3.0":
        errors.append(f"codebase_version is {info.get('codebase_version')!r}")
    if info.get("data_path") != "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet":
        errors.append(f"data_path is {info.get('data_path')!r}")
    if info.get("video_path") != "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4":
        errors.append(f"video_path is {info.get('video_path')!r}")
    if info.get("splits") != {"train": f"0:{info.get('total_episodes')}"}:
        errors.append(f"splits is {info.get('splits')!r}")
    if not isinstance(info.get("fps"), int):
        errors.append("fps is not an int")

    features = info.get("features", {})
    for key, dtype in DEFAULTS.items():
        ft = features.get(key)
        if ft is None or ft.get("dtype") != dtype or ft.get("shape") != [1]:
            errors.append(f"default feature {key} is {ft!r}")
    for key, ft in features.items():
        if "/" in key:
            errors.append(f"feature {key} contains '/'")
        for field in ("dtype", "shape", "names"):
            if field not in ft:
                errors.append(f"feature {key} lacks {field}")
        if ft.get("dtype") == "video":
            if ft.get("names") != ["height", "width", "channels"] or len(ft.get("shape", [])) != 3:
                errors.append(f"video feature {key}: names/shape {ft.get('names')} {ft.get('shape')}")
            vinfo = ft.get("info", {})
            for field in ("video.height", "video.width", "video.codec", "video.pix_fmt",
                          "video.is_depth_map", "video.fps", "video.channels", "has_audio"):
                if field not in vinfo:
                    errors.append(f"video feature {key} info lacks {field}")
            path = os.path.join(root, info["video_path"].format(video_key=key, chunk_index=0, file_index=0))
            if not os.path.isfile(path):
                errors.append(f"missing {path}")
        elif ft.get("dtype") == "float32" and key not in DEFAULTS:
            if not isinstance(ft.get("names"), list) or [len(ft["names"])] != ft.get("shape"):
                errors.append(f"feature {key}: names do not match shape {ft.get('shape')}")

    data_file = os.path.join(root, info["data_path"].format(chunk_index=0, file_index=0))
    if not os.path.isfile(data_file):
        errors.append(f"missing {data_file}")
    for rel in ("meta/tasks.parquet", "meta/episodes/chunk-000/file-000.parquet"):
        if not os.path.isfile(os.path.join(root, rel)):
            errors.append(f"missing {rel}")

    # compute_stats._assert_type_and_shape, and the shapes LeRobot writes.
    for key, ft in features.items():
        if key not in stats:
            errors.append(f"stats.json lacks {key}")
            continue
        st = stats[key]
        if sorted(st) != sorted(STAT_KEYS):
            errors.append(f"stats of {key} have keys {sorted(st)}")
        for name, value in st.items():
            shape = shape_of(value)
            if name == "count":
                if shape != [1] or not isinstance(value[0], int):
                    errors.append(f"stats {key}/count is {value!r}")
            elif ft["dtype"] in ("video", "image"):
                if shape != [3, 1, 1]:
                    errors.append(f"stats {key}/{name} has shape {shape}")
                elif not all(0.0 <= v[0][0] <= 1.0 for v in value):
                    errors.append(f"stats {key}/{name} outside [0, 1]: {value}")
            elif shape != ft["shape"]:
                errors.append(f"stats {key}/{name} has shape {shape}, feature {ft['shape']}")

    print(json.dumps({"errors": errors, "info": info, "stats": stats}))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
