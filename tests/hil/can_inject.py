#!/usr/bin/env python3
"""Drives the flight computer's CAN socket through bus-off and recovery on a vcan (which has no
real bus errors) by injecting controller error frames:
   can_inject.py IFACE STEP_HZ BUSOFF_AT_S RESTART_AFTER_S
Bus-off comes at BUSOFF_AT_S of flight time, counted in the flight computer's command frames
(0x100, one per step at STEP_HZ), so it lands at the same point of the flight whatever the
clock: in lockstep a flight of simulated seconds can take more or less wall time than that.
The restart comes RESTART_AFTER_S of wall time later: with the bus off no command frames flow,
and a real controller's restart timer runs on wall time too.
Error frames carry CAN_ERR_FLAG in the identifier (linux/can/error.h); the flight computer's
socket subscribes to them and its bus-state machine follows."""
import socket
import struct
import sys
import time

CAN_ERR_FLAG = 0x20000000
CAN_ERR_BUSOFF = 0x00000040
CAN_ERR_RESTARTED = 0x00000100
COMMAND_ID = 0x100
CAN_SFF_MASK = 0x7FF


def send_error(s, kind, bits):
    s.send(struct.pack("=IB3x8s", CAN_ERR_FLAG | bits, 8, bytes(8)))
    print(f"injected {kind}", flush=True)


def main():
    iface = sys.argv[1]
    step_hz, busoff_at, restart_after = (float(a) for a in sys.argv[2:5])
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    # Only the command frames reach this socket: the kernel drops the rest before Python sees them.
    s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER,
                 struct.pack("=II", COMMAND_ID, socket.CAN_EFF_FLAG | socket.CAN_RTR_FLAG | CAN_SFF_MASK))
    s.bind((iface,))
    s.settimeout(60.0)
    frames_due = round(busoff_at * step_hz)
    print(f"listening: bus-off after {frames_due} command frames, restart {restart_after} s later",
          flush=True)
    seen = 0
    try:
        for seen in range(1, frames_due + 1):
            s.recv(16)
    except socket.timeout:
        raise SystemExit(f"can_inject: no command frame on {iface} for 60 s after {seen - 1} of "
                         f"{frames_due}: the flight computer stopped or never started")
    print(f"{frames_due} command frames seen", flush=True)
    send_error(s, "busoff", CAN_ERR_BUSOFF)
    time.sleep(restart_after)
    send_error(s, "restart", CAN_ERR_RESTARTED)


if __name__ == "__main__":
    main()
