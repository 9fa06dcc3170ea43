#!/usr/bin/env python3
"""Writes the seed corpus of drive_bus_fuzzer (tests/fuzz/corpus/drive_bus/): a few operation
sequences in the input format of tests/fuzz/drive_bus_fuzzer.cpp, from a real start-up to faults,
so that the fuzzer begins with the protocol's sequences and mutates them.
Run from anywhere: tests/fuzz/make_drive_bus_seeds.py (rewrites the files it owns, nothing else)."""
import pathlib
import struct

# The kinds of enum Op in drive_bus_fuzzer.cpp, in order.
(FRAME_TO_MASTER, FRAME_TO_DRIVE, ADVANCE_SMALL, ADVANCE, ADVANCE_LARGE, BEGIN_CYCLE, POLL,
 START_CONFIGURATION, START_ENABLING, SEND_TORQUES, START_NODES, BROADCAST_NMT, BUS_EVENT,
 ARM_TPDO_TIMEOUT, DRIVE_BOOT, DRIVE_LATCH, DRIVE_TICK, DRIVE_TPDO1, DRIVE_FAULT, ROUTE, ROUTE_ONE,
 CYCLE) = range(22)


def op(kind, arg=0, *operands):
    return bytes([kind | (arg << 5)]) + b"".join(operands)


def header(masters=2, drives=2, duplicate=False, scaling=0, timeouts=0, misc=0x09, start_us=0):
    """misc 0x09: one fault reset, duplicate feedback at 3 frames (the defaults)."""
    topology = (masters - 1) | ((drives - 1) << 2) | (0x10 if duplicate else 0) | (scaling << 5)
    return bytes([topology, timeouts, misc]) + struct.pack("<I", start_us) + b"\x00"


def torques(*codes):
    return bytes(codes)


def frame(cob_id, data):
    return struct.pack("<HB", cob_id, len(data)) + bytes(data)


def startup(drives=2):
    """Boot, SDO configuration, NMT start, CiA 402 enabling: what minorctl-ctrl does."""
    s = b"".join(op(DRIVE_BOOT, d) for d in range(drives))
    s += op(ROUTE) + op(START_CONFIGURATION) + op(ROUTE) + op(START_NODES) + op(ROUTE)
    s += op(START_ENABLING) + op(ARM_TPDO_TIMEOUT)
    return s


ZERO = 64  # torque code of 0 N m; code c is (c - 64) * 1.5 N m below 0x80
NAN, INF, NEG_INF = 0x80, 0x81, 0x82

seeds = {
    # Start-up, then cycles that enable both drives and command a torque.
    "startup_cycles": header() + startup() + b"".join(op(CYCLE, 0, torques(ZERO + 10, ZERO - 10)) for _ in range(6)),
    # The same across the u32 wrap of the clock.
    "startup_wrap": header(start_us=0xFFFF_F000) + startup()
    + b"".join(op(CYCLE, 0, torques(ZERO + 20, ZERO)) for _ in range(6)),
    # NaN and infinite torques, saturation against a 1 mN m rated torque.
    "special_torques": header(scaling=3) + startup()
    + b"".join(op(CYCLE, 0, torques(c, INF)) for c in (ZERO, NAN, NEG_INF, INF, ZERO)),
    # A drive fault in operation, its EMCY, then a fault reset and re-enabling.
    "fault_reset": header() + startup() + b"".join(op(CYCLE, 0, torques(ZERO + 5, ZERO + 5)) for _ in range(5))
    + op(DRIVE_FAULT, 0, struct.pack("<H", 0x2310)) + op(ROUTE)
    + op(START_ENABLING) + b"".join(op(CYCLE, 0, torques(ZERO + 5, ZERO + 5)) for _ in range(6)),
    # RPDO1s stop: the drive's RPDO timeout faults it; the master's TPDO1 timeout too.
    "rpdo_timeout": header() + startup() + b"".join(op(CYCLE, 0, torques(ZERO + 5, ZERO)) for _ in range(5))
    + op(ADVANCE, 0, struct.pack("<H", 30_000)) + op(DRIVE_TICK, 0) + op(DRIVE_TICK, 1) + op(ROUTE) + op(POLL, 1),
    # Silence: the heartbeat timeout after configuration.
    "heartbeat_lost": header(drives=1, masters=1) + startup(1)
    + op(ADVANCE_LARGE, 0, struct.pack("<I", 300_000)) + op(POLL, 0),
    # A second drive with node-id 1 boots after the start-up: duplicate feedback.
    "duplicate_node": header(drives=2, masters=1, duplicate=True) + startup(1)
    + op(DRIVE_BOOT, 1) + op(START_NODES) + op(ROUTE) + b"".join(op(CYCLE, 0, torques(ZERO)) for _ in range(6)),
    # Hand-made frames: an RPDO1 that enables at once, an NMT reset, an SDO write of 0x6040.
    "raw_frames": header(drives=1, masters=1) + op(DRIVE_BOOT, 0)
    + op(FRAME_TO_DRIVE, 0, frame(0x000, [0x01, 0x01]))
    + op(FRAME_TO_DRIVE, 0, frame(0x201, [0x0F, 0x00, 0x10, 0x00])) + op(DRIVE_LATCH, 0)
    + op(FRAME_TO_DRIVE, 0, frame(0x601, [0x2B, 0x40, 0x60, 0x00, 0x06, 0x00, 0x00, 0x00]))
    + op(FRAME_TO_MASTER, 0, frame(0x701, [0x00])) + op(FRAME_TO_MASTER, 0, frame(0x081, [0x10, 0x23, 0x01, 0, 0, 0, 0, 0]))
    + op(FRAME_TO_DRIVE, 0, frame(0x000, [0x81, 0x00])) + op(ROUTE),
    # An SDO read in operation must not re-arm the RPDO timeout (it did: simulated_drive_test.cpp).
    "sdo_read_in_operation": header(drives=1, masters=1) + startup(1)
    + b"".join(op(CYCLE, 0, torques(ZERO + 6)) for _ in range(6)) + op(ADVANCE, 0, struct.pack("<H", 15_000))
    + op(FRAME_TO_DRIVE, 0, frame(0x601, [0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0]))
    + op(ADVANCE, 0, struct.pack("<H", 10_000)) + op(DRIVE_TICK, 0),
    # Lost, repeated and reordered frames during the start-up.
    "lossy_startup": header() + op(DRIVE_BOOT, 0) + op(DRIVE_BOOT, 1) + op(ROUTE) + op(START_CONFIGURATION)
    + op(ROUTE_ONE, 3) + op(ROUTE_ONE, 2) + op(ROUTE_ONE, 1) + op(ROUTE) + op(ADVANCE, 0, struct.pack("<H", 60_000))
    + op(POLL, 0) + op(ROUTE),
}

out = pathlib.Path(__file__).resolve().parent / "corpus" / "drive_bus"
out.mkdir(parents=True, exist_ok=True)
for name, data in seeds.items():
    (out / name).write_bytes(data)
    print(f"{out / name}: {len(data)} bytes")
