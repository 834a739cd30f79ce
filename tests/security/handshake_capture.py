#!/usr/bin/env python3
"""Prints the PKI-DH handshake tokens seen on loopback UDP for SECONDS seconds.

  handshake_capture.py SECONDS

Handshake messages (DDS:Auth:PKI-DH:1.0+Req / +Reply / +Final) travel in the clear on the
builtin ParticipantStatelessMessage topic, so the key-agreement choice (c.kagree_algo) and
the public values (dh1, dh2) can be read off the wire. Needs root (AF_PACKET). One line per
(step, vendor, algorithm); a message the sender fragmented (Cyclone, with RSA identities)
shows its step only, its properties are in later fragments. docs/security.md has a run."""
import socket, struct, sys, time

def cdr_string_after(buf, key):
    """Value of the binary property `key`: name (CDR string) then octet sequence."""
    i = buf.find(key + b"\0")
    if i < 4:
        return None
    j = i + len(key) + 1
    j = (j + 3) & ~3
    # endianness: a property name's length precedes it; try both
    for fmt in ("<I", ">I"):
        (n,) = struct.unpack_from(fmt, buf, i - 4)
        if n == len(key) + 1:
            (vlen,) = struct.unpack_from(fmt, buf, j)
            return buf[j + 4:j + 4 + vlen]
    return None

def main():
    seconds = float(sys.argv[1])
    s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
    s.bind(("lo", 0))
    s.settimeout(0.2)
    end = time.time() + seconds
    seen = set()
    while time.time() < end:
        try:
            frame = s.recv(65535)
        except socket.timeout:
            continue
        if b"DDS:Auth:PKI-DH:1.0+" not in frame:
            continue
        ip = frame[14:]
        ihl = (ip[0] & 0x0F) * 4
        sport, dport = struct.unpack_from(">HH", ip, ihl)
        payload = ip[ihl + 8:]
        vendor = payload[6:8].hex() if payload[:4] == b"RTPS" else "?"
        # A Cyclone request also carries its +AuthReq token: name the handshake step first.
        kind = next(("DDS:Auth:PKI-DH:1.0+" + k for k in ("Req", "Reply", "Final", "AuthReq")
                     if b"DDS:Auth:PKI-DH:1.0+" + k.encode() + b"\0" in payload), "?")
        kagree = cdr_string_after(payload, b"c.kagree_algo")
        line = [f"{kind:28s} vendor {vendor} {sport}->{dport}"]
        if kagree:
            name = kagree.rstrip(b"\0").decode()
            line.append(f"c.kagree_algo={name}")
        for key in (b"dh1", b"dh2"):
            v = cdr_string_after(payload, key)
            if v is not None:
                line.append(f"{key.decode()}[{len(v)}]={v[:8].hex()}..{v[-4:].hex()}")
        text = " ".join(line)
        sig = (kind, vendor, kagree)
        if sig not in seen:
            seen.add(sig)
            print(text, flush=True)

main()
