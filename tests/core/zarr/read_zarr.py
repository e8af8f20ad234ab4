#!/usr/bin/python3
"""Reads a zarr v2 ReplayBuffer the way diffusion_policy's ReplayBuffer does and
prints one JSON object on stdout, for test_zarr_writer.cpp to compare.

usage: read_zarr.py PATH [full|summary]
  full:    metadata, every value, per-chunk zstd frame checks
  summary: metadata and per-array sums only (for large entry counts)
Exit status 3 (with "error" in the JSON) when zarr or numcodecs is missing.
"""
import json
import os
import sys

try:
    import numcodecs
    import numpy as np
    import zarr
except ImportError as e:
    print(json.dumps({"error": "%s; install Debian's reader with: "
                      "apt-get install -y python3-zarr python3-numcodecs" % e}))
    sys.exit(3)


def zstd_frame_has_content_size(frame):
    # RFC 8878 frame header: magic, then the descriptor byte. The content size
    # is present when Frame_Content_Size_Flag > 0 or Single_Segment_Flag is set.
    if len(frame) < 5 or frame[:4] != b"\x28\xb5\x2f\xfd":
        return False
    descriptor = frame[4]
    return (descriptor >> 6) != 0 or ((descriptor >> 5) & 1) == 1


def describe(store, name, arr, full):
    info = {
        "shape": list(arr.shape),
        "chunks": list(arr.chunks),
        "dtype": arr.dtype.str,
        "compressor": arr.compressor.get_config() if arr.compressor is not None else None,
        "fill_value": arr.fill_value.item() if hasattr(arr.fill_value, "item") else arr.fill_value,
        "order": arr.order,
        "filters": arr.filters,
    }
    values = arr[:]
    if values.dtype.kind in "iu":
        info["sum"] = int(values.astype(np.int64).sum())
    else:
        info["sum"] = float(values.astype(np.float64).sum())
    if full:
        info["values"] = values.ravel().tolist()
        prefix = name + "/"
        chunk_keys = [k for k in store.keys() if k.startswith(prefix) and "/." not in k[len(prefix) - 1:]]
        info["chunk_count"] = len(chunk_keys)
        if arr.compressor is not None and arr.compressor.codec_id == "zstd":
            info["zstd_content_size"] = all(
                zstd_frame_has_content_size(bytes(store[k])) for k in chunk_keys)
    return info, values


def main():
    path = sys.argv[1]
    full = (sys.argv[2] if len(sys.argv) > 2 else "full") == "full"
    # As ReplayBuffer.copy_from_path: zarr.open picks a ZipStore for ".zip".
    group = zarr.open(os.path.expanduser(path), "r")
    store = group.store
    out = {"store": type(store).__name__, "zarr": zarr.__version__,
           "numcodecs": numcodecs.__version__}

    ends_arr = group["meta"]["episode_ends"]
    ends_info, ends = describe(store, "meta/episode_ends", ends_arr, True)
    out["episode_ends"] = ends_info

    # ReplayBuffer.__init__'s own check: every data array covers episode_ends[-1].
    n_steps = int(ends[-1]) if len(ends) else 0
    data = {}
    for key, arr in group["data"].items():
        info, values = describe(store, "data/" + key, arr, full)
        info["covers_episode_ends"] = values[:n_steps].shape[0] == n_steps
        data[key] = info
    out["data"] = data

    # ReplayBuffer.copy_from_store(store=MemoryStore()): raw copy of meta and
    # data without recompression, then reading back from memory.
    memory = zarr.MemoryStore()
    zarr.copy_store(source=store, dest=memory, source_path="/meta", dest_path="/meta")
    zarr.copy_store(source=store, dest=memory, source_path="/data", dest_path="/data")
    copy = zarr.group(store=memory)
    out["memory_copy_equal"] = bool(
        np.array_equal(copy["meta"]["episode_ends"][:], ends) and
        all(np.array_equal(copy["data"][k][:], group["data"][k][:]) for k in group["data"].keys()))

    if isinstance(store, zarr.storage.ZipStore):
        infos = store.zf.infolist()
        out["zip_entries"] = len(infos)
        out["zip_all_stored"] = all(i.compress_type == 0 for i in infos)
        out["zip_crc_ok"] = store.zf.testzip() is None
    print(json.dumps(out))


if __name__ == "__main__":
    main()
