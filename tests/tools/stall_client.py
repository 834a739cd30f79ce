#!/usr/bin/env python3
"""A stalled live-view client: connects with the Foxglove subprotocol, subscribes to channel
ids 1..N, then never reads again. Its receive buffer is shrunk (SO_RCVBUF before connect)
so the server's unsent bytes grow within seconds instead of after the kernel's megabytes.
A raw socket on purpose: no client library lets a caller stop reading.

    stall_client.py PORT SECONDS [CHANNELS=7]
Exit 0 after SECONDS; prints nothing (the server's counters tell whether it was dropped).
"""
import base64
import json
import os
import socket
import struct
import sys
import time


def masked_text_frame(text: str) -> bytes:
    payload = text.encode()
    mask = os.urandom(4)
    if len(payload) < 126:
        header = bytes([0x81, 0x80 | len(payload)])
    else:
        header = bytes([0x81, 0x80 | 126]) + struct.pack(">H", len(payload))
    return header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload))


def main() -> int:
    port, seconds = int(sys.argv[1]), float(sys.argv[2])
    channels = int(sys.argv[3]) if len(sys.argv) > 3 else 7
    sock = socket.socket()
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)
    sock.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    sock.sendall(("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                  f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
                  "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n").encode())
    response = sock.recv(4096)
    if b" 101 " not in response.split(b"\r\n", 1)[0]:
        print(f"stall_client: handshake refused: {response[:80]!r}", file=sys.stderr)
        return 1
    subscriptions = [{"id": i, "channelId": i + 1} for i in range(channels)]
    sock.sendall(masked_text_frame(json.dumps({"op": "subscribe", "subscriptions": subscriptions})))
    time.sleep(seconds)  # the stall itself: hold the connection, read nothing
    return 0


if __name__ == "__main__":
    sys.exit(main())
