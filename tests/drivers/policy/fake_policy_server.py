#!/usr/bin/python3
"""A local policy server that speaks the openpi websocket protocol, for tests and the benchmark.

It follows openpi's src/openpi/serving/websocket_policy_server.py with Debian 12's
python3-websockets (10.4, the legacy websockets.serve API) and python3-msgpack, and
openpi_client/msgpack_numpy.py's array encoding (no numpy: arrays are decoded by hand).

  fake_policy_server.py [--port 0] [--horizon 4] [--action-dim 26] [--infer-ms 0]

Prints "PORT <n>" once it listens. The observation's "prompt" picks a behaviour:
  "" or anything else: actions[i][j] = state[0] + i + j / 100 (float32, H x A);
  "error": fails like openpi does, sends the traceback as a text frame, closes 1011;
  "close": drops the connection without a reply;
  "slow:<ms>": sleeps that long before replying;
  "dtypes": replies with "received" {key: {dtype, shape, sum}} for every array it got,
            and "actions" in the dtype and shape asked for by "reply_dtype"/"reply_shape".
"""
import argparse
import asyncio
import http
import struct
import sys
import time
import traceback

import msgpack
import websockets

FORMATS = {"|u1": "B", "|i1": "b", "|b1": "?", "<u2": "H", "<i2": "h", "<u4": "I", "<i4": "i",
           "<u8": "Q", "<i8": "q", "<f4": "f", "<f8": "d"}


class Array:
    """An array as numpy would hold it: dtype, shape, and the raw bytes, decoded on demand
    (like np.frombuffer, receiving a 224x224 image costs no per-element work)."""

    def __init__(self, dtype, shape, values=None, data=None):
        self.dtype, self.shape, self._values, self._data = dtype, tuple(shape), values, data

    @property
    def values(self):
        if self._values is None:
            size = struct.calcsize(FORMATS[self.dtype])
            self._values = list(struct.unpack(
                "<%d%s" % (len(self._data) // size, FORMATS[self.dtype]), self._data))
        return self._values

    @values.setter
    def values(self, v):
        self._values = list(v)


def pack_array(obj):
    if isinstance(obj, Array):
        fmt = "<%d%s" % (len(obj.values), FORMATS[obj.dtype])
        return {b"__ndarray__": True, b"data": struct.pack(fmt, *obj.values),
                b"dtype": obj.dtype, b"shape": obj.shape}
    return obj


def unpack_array(obj):
    if b"__ndarray__" in obj:
        return Array(obj[b"dtype"], obj[b"shape"], data=obj[b"data"])
    return obj


def pack(obj):
    return msgpack.Packer(default=pack_array).pack(obj)


def unpack(data):
    return msgpack.unpackb(data, object_hook=unpack_array)


def health_check(path, request_headers):
    if path == "/healthz":
        return http.HTTPStatus.OK, [], b"OK\n"
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--port", type=int, default=0)
    ap.add_argument("--horizon", type=int, default=4)
    ap.add_argument("--action-dim", type=int, default=26)
    ap.add_argument("--infer-ms", type=float, default=0.0)
    args = ap.parse_args()
    metadata = {"backbone": "fake", "checkpoint_hash": "fake-0001", "action_dim": args.action_dim,
                "action_horizon": args.horizon, "nested": {"list": [1, 2.5, "x"]}}

    async def handler(websocket, path=None):
        await websocket.send(pack(metadata))
        prev_total = None
        while True:
            try:
                start = time.monotonic()
                obs = unpack(await websocket.recv())
                prompt = obs.get("prompt", "")
                t0 = time.monotonic()
                if prompt == "error":
                    raise ValueError("the fake policy was asked to fail")
                if prompt == "close":
                    websocket.transport.abort()  # no close frame: a crashed server
                    return
                if prompt.startswith("slow:"):
                    await asyncio.sleep(float(prompt[5:]) / 1000.0)
                if args.infer_ms > 0:
                    await asyncio.sleep(args.infer_ms / 1000.0)
                reply = {}
                if prompt == "dtypes":
                    reply["received"] = {k: {"dtype": v.dtype, "shape": list(v.shape),
                                             "sum": float(sum(v.values))}
                                         for k, v in obs.items() if isinstance(v, Array)}
                    shape = tuple(obs["reply_shape"].values)
                    n = 1
                    for d in shape:
                        n *= d
                    reply["actions"] = Array(obs["reply_dtype"], shape, [i * 0.5 for i in range(n)])
                    if obs["reply_dtype"][1] in "iu":
                        reply["actions"].values = list(range(n))
                else:
                    base = obs["observation/state"].values[0]
                    reply["actions"] = Array("<f4", (args.horizon, args.action_dim),
                                             [base + i + j / 100.0 for i in range(args.horizon)
                                              for j in range(args.action_dim)])
                reply["server_timing"] = {"infer_ms": (time.monotonic() - t0) * 1000.0}
                if prev_total is not None:
                    reply["server_timing"]["prev_total_ms"] = prev_total * 1000.0
                await websocket.send(pack(reply))
                prev_total = time.monotonic() - start
            except websockets.ConnectionClosed:
                break
            except Exception:
                await websocket.send(traceback.format_exc())
                await websocket.close(code=1011, reason="Internal server error. Traceback included in previous frame.")
                break

    async def run():
        async with websockets.serve(handler, "127.0.0.1", args.port, compression=None,
                                    max_size=None, process_request=health_check) as server:
            port = server.sockets[0].getsockname()[1]
            print("PORT %d" % port, flush=True)
            await asyncio.Future()

    try:
        asyncio.run(run())
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    sys.exit(main())
