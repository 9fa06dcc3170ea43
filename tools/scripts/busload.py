#!/usr/bin/env python3
"""Bus load of the cyclic CANopen traffic of docs/protocol.md (python3 standard library only).

Classic CAN, 11-bit identifiers, a data frame with n data bytes (FACTS.md):
  nominal     47 + 8n bits (including the 3-bit interframe space)
  worst case  47 + 8n + floor((34 + 8n - 1) / 4) bits (maximum bit stuffing)
Per control cycle: 1 SYNC (0 bytes) + J RPDO1 (4 bytes) + J TPDO1 (8 bytes);
plus J heartbeats (1 byte) every producer period (0x1017). TPDO2 (4 bytes) is event-driven
(statusword change) and listed per frame only.

Prints the tables that docs/protocol.md quotes verbatim between its busload markers; the unit
test canopen_docs_tests checks that the document and this output agree.
"""
import argparse
from fractions import Fraction

FRAMES = [  # (name, data bytes)
    ("SYNC", 0),
    ("Heartbeat / boot-up", 1),
    ("RPDO1", 4),
    ("TPDO2", 4),
    ("TPDO1", 8),
    ("SDO / EMCY", 8),
]


def bits_nominal(n):
    return 47 + 8 * n


def bits_worst(n):
    return 47 + 8 * n + (34 + 8 * n - 1) // 4


def percent(bits_per_s, bitrate):
    """Exact percentage, rounded half up to 2 decimals, as text."""
    hundredths = Fraction(bits_per_s * 100 * 100, bitrate)
    rounded = int(hundredths + Fraction(1, 2))
    return f"{rounded // 100}.{rounded % 100:02d} %"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bitrate", type=int, default=1_000_000, help="bit/s (default 1000000)")
    p.add_argument("--joints", type=int, default=3, help="number of drives (default 3)")
    p.add_argument("--rates", type=int, nargs="+", default=[500, 1000], help="cycle rates in Hz")
    p.add_argument("--heartbeat-ms", type=int, default=100, help="producer heartbeat time 0x1017 (ms)")
    a = p.parse_args()

    print("| Frame | Data bytes | Bits nominal | Bits worst case |")
    print("|---|---|---|---|")
    for name, n in FRAMES:
        print(f"| {name} | {n} | {bits_nominal(n)} | {bits_worst(n)} |")
    print()

    j = a.joints
    cyc_nom = bits_nominal(0) + j * bits_nominal(4) + j * bits_nominal(8)
    cyc_worst = bits_worst(0) + j * bits_worst(4) + j * bits_worst(8)
    hb_per_s = Fraction(j * 1000, a.heartbeat_ms)
    hb_nom = hb_per_s * bits_nominal(1)
    hb_worst = hb_per_s * bits_worst(1)
    print(f"{j} joints, {a.bitrate} bit/s, heartbeat every {a.heartbeat_ms} ms per drive; "
          f"per cycle 1 SYNC + {j} RPDO1 + {j} TPDO1.")
    print()
    print("| Cycle rate | Bits per cycle nominal | Bits per cycle worst | Heartbeat bit/s nominal | "
          "Heartbeat bit/s worst | Load nominal | Load worst case | Bus busy per cycle, worst |")
    print("|---|---|---|---|---|---|---|---|")
    for rate in a.rates:
        load_nom = cyc_nom * rate + hb_nom
        load_worst = cyc_worst * rate + hb_worst
        busy_us = Fraction(cyc_worst * 1_000_000, a.bitrate)
        period_us = Fraction(1_000_000, rate)
        print(f"| {rate} Hz | {cyc_nom} | {cyc_worst} | {int(hb_nom)} | {int(hb_worst)} | "
              f"{percent(load_nom, a.bitrate)} | {percent(load_worst, a.bitrate)} | "
              f"{int(busy_us)} us of {int(period_us)} us |")


if __name__ == "__main__":
    main()
