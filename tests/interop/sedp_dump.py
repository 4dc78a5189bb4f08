#!/usr/bin/env python3
"""What each DDS endpoint announces in discovery (SEDP) on lo, as it crosses the wire.

A measuring aid for docs/topics.md ("Joining from another DDS"), not run by ctest: a reader's
API fills in defaults for what a remote left out, the wire does not. Needs root (a raw socket).
Run it beside a cell, then start a reader of another participant (e.g. vigor_cyclone_echo):
every Fast DDS participant sends its endpoints to a newcomer.

  python3 tests/interop/sedp_dump.py [SECONDS]

Prints one JSON object per distinct announcement: vendor (010f eProsima, 0110 Eclipse), writer
or reader, topic, type, and the QoS parameters present; "absent" for one not sent.
"""
import json
import socket
import struct
import sys
import time

SEDP_PUBLICATIONS, SEDP_SUBSCRIPTIONS = "000003c2", "000004c2"
PID_SENTINEL = 0x0001


def parameters(buf, off, little):
    """The parameter list at `off` as {pid: bytes}."""
    fmt = "<HH" if little else ">HH"
    out = {}
    while off + 4 <= len(buf):
        pid, length = struct.unpack_from(fmt, buf, off)
        off += 4
        if pid == PID_SENTINEL:
            break
        out[pid & 0x3FFF] = buf[off:off + length]
        off += length
    return out


def describe(p, little):
    u32 = "<I" if little else ">I"

    def string(v):
        n = struct.unpack_from(u32, v, 0)[0]
        return v[4:4 + n - 1].decode(errors="replace")

    out = {"topic": string(p[0x0005]), "type": string(p[0x0007])}
    if 0x001A in p:
        out["reliability"] = {1: "best_effort", 2: "reliable"}.get(
            struct.unpack_from(u32, p[0x001A], 0)[0], "?")
    else:
        out["reliability"] = "absent"
    if 0x001D in p:
        out["durability"] = ["volatile", "transient_local", "transient", "persistent"][
            struct.unpack_from(u32, p[0x001D], 0)[0]]
    else:
        out["durability"] = "absent"
    if 0x0023 in p:
        sec, frac = struct.unpack_from("<iI" if little else ">iI", p[0x0023], 0)
        out["deadline_s"] = None if sec == 0x7FFFFFFF else sec + frac / 2**32
    if 0x0040 in p:
        kind, depth = struct.unpack_from("<Ii" if little else ">Ii", p[0x0040], 0)
        out["history"] = "keep_all" if kind == 1 else "keep_last %d" % depth
    else:
        out["history"] = "absent"
    if 0x0073 in p:
        v = p[0x0073]
        n = struct.unpack_from(u32, v, 0)[0]
        names = {0: "XCDR1", 1: "XML", 2: "XCDR2"}
        out["data_representation"] = [
            names.get(struct.unpack_from("<h" if little else ">h", v, 4 + 2 * i)[0], "?")
            for i in range(n)]
    else:
        out["data_representation"] = "absent"
    out["type_information"] = "present" if 0x0075 in p else "absent"
    return out


def endpoints(rtps):
    """The SEDP announcements in one RTPS message."""
    vendor = rtps[6:8].hex()
    off = 20
    while off + 4 <= len(rtps):
        sid, flags = rtps[off], rtps[off + 1]
        length = struct.unpack_from("<H" if flags & 1 else ">H", rtps, off + 2)[0]
        body = off + 4
        if sid == 0x15 and flags & 0x04:  # DATA with a serialized payload
            little = flags & 1
            to_inline = struct.unpack_from("<H" if little else ">H", rtps, body + 2)[0]
            writer = rtps[body + 8:body + 12].hex()
            payload = body + 4 + to_inline
            if flags & 0x02:  # inline QoS first
                p = payload
                while p + 4 <= len(rtps):
                    pid, pl = struct.unpack_from("<HH" if little else ">HH", rtps, p)
                    p += 4 + pl
                    if pid == PID_SENTINEL:
                        break
                payload = p
            if writer in (SEDP_PUBLICATIONS, SEDP_SUBSCRIPTIONS):
                encapsulation = rtps[payload:payload + 2]
                pl_little = encapsulation == b"\x00\x03"
                p = parameters(rtps, payload + 4, pl_little)
                if 0x0005 in p and 0x0007 in p:
                    d = describe(p, pl_little)
                    d["kind"] = "writer" if writer == SEDP_PUBLICATIONS else "reader"
                    d["vendor"] = vendor
                    yield d
        if length == 0:
            break
        off = body + length


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
    s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
    # lo also carries the cell's data (joint states at 250 Hz, images): room for its bursts.
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
    s.bind(("lo", 0))
    s.settimeout(0.2)
    seen = set()
    until = time.time() + seconds
    while time.time() < until:
        try:
            pkt = s.recv(70000)
        except socket.timeout:
            continue
        # lo's frames: a 14-byte (zero) Ethernet header, IPv4, UDP.
        if len(pkt) < 42 or pkt[12:14] != b"\x08\x00" or pkt[23] != 17:
            continue
        udp = 14 + (pkt[14] & 0x0F) * 4
        rtps = pkt[udp + 8:]
        if rtps[:4] != b"RTPS":
            continue
        for d in endpoints(rtps):
            line = json.dumps(d, sort_keys=True)
            if line not in seen:
                seen.add(line)
                print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
