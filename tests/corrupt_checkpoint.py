#!/usr/bin/env python3
"""Damage a Gyre checkpoint rank file the ways a disk, a copy or a person can.

  corrupt_checkpoint.py FILE set NAME INDEX VALUE   one stored value, checksum made valid
  corrupt_checkpoint.py FILE count NAME VALUE       an entry's count, checksum made valid
  corrupt_checkpoint.py FILE flip OFFSET            one byte inverted, checksum left
  corrupt_checkpoint.py FILE truncate BYTES         the last BYTES bytes cut off
"""
import struct
import sys

MAGIC = b"GYRE-CHECKPOINT-2\0"


def fnv1a(data):
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def entries(payload):
    """(name, offset of the count, offset of the values, count) of each entry."""
    (n,) = struct.unpack_from("<Q", payload, 0)
    pos, out = 8, []
    for _ in range(n):
        (length,) = struct.unpack_from("<Q", payload, pos)
        name = payload[pos + 8 : pos + 8 + length].decode()
        pos += 8 + length
        (count,) = struct.unpack_from("<Q", payload, pos)
        out.append((name, pos, pos + 8, count))
        pos += 8 + 8 * count
    return out


def main():
    path, mode = sys.argv[1], sys.argv[2]
    data = bytearray(open(path, "rb").read())
    if mode == "flip":
        data[int(sys.argv[3])] ^= 0xFF
    elif mode == "truncate":
        del data[len(data) - int(sys.argv[3]) :]
    else:
        assert data.startswith(MAGIC), "not a version-2 checkpoint"
        payload = bytearray(data[len(MAGIC) : -8])
        found = {name: (c, v, n) for name, c, v, n in entries(bytes(payload))}
        name = sys.argv[3]
        count_at, values_at, count = found[name]
        if mode == "set":
            index = int(sys.argv[4])
            assert index < count
            struct.pack_into("<d", payload, values_at + 8 * index, float(sys.argv[5]))
        elif mode == "count":
            struct.pack_into("<Q", payload, count_at, int(sys.argv[4]))
        else:
            sys.exit("unknown mode " + mode)
        data = bytearray(MAGIC) + payload + struct.pack("<Q", fnv1a(payload))
    open(path, "wb").write(bytes(data))


if __name__ == "__main__":
    main()
