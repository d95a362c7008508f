#!/usr/bin/env python3
"""Injects controller error frames on a vcan (which has no real bus errors) at given times:
   can_inject.py IFACE (busoff|restart|passive) T [(busoff|restart|passive) T ...]
T counts from the first command frame (0x100) seen on the bus, so a slow start of the flight
computer (seconds in the UML guest) cannot make the injection miss its socket.
Error frames carry CAN_ERR_FLAG in the identifier (linux/can/error.h); the flight computer's
socket subscribes to them and its bus-state machine follows."""
import socket
import struct
import sys
import time

CAN_ERR_FLAG = 0x20000000
CAN_ERR_CRTL = 0x00000004
CAN_ERR_BUSOFF = 0x00000040
CAN_ERR_RESTARTED = 0x00000100
CAN_ERR_CRTL_TX_PASSIVE = 0x20

FRAMES = {
    "busoff": (CAN_ERR_FLAG | CAN_ERR_BUSOFF, bytes(8)),
    "restart": (CAN_ERR_FLAG | CAN_ERR_RESTARTED, bytes(8)),
    "passive": (CAN_ERR_FLAG | CAN_ERR_CRTL, bytes([0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 140, 0])),
}


def main():
    iface = sys.argv[1]
    plan = [(sys.argv[i], float(sys.argv[i + 1])) for i in range(2, len(sys.argv), 2)]
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind((iface,))
    s.settimeout(60.0)
    while True:
        can_id = struct.unpack("=I", s.recv(16)[:4])[0]
        if can_id == 0x100:
            break
    start = time.monotonic()
    print("first command frame seen", flush=True)
    for kind, at in plan:
        delay = at - (time.monotonic() - start)
        if delay > 0:
            time.sleep(delay)
        can_id, data = FRAMES[kind]
        s.send(struct.pack("=IB3x8s", can_id, 8, data))
        print(f"injected {kind} at {time.monotonic() - start:.3f} s", flush=True)


if __name__ == "__main__":
    main()
