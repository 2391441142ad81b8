"""The HiL server under a flood of foreign datagrams (issue: security and reliability, second pass):
a closed loop of `catenary-rt serve` and `catenary-rt rig` over loopback while another process
sends valid-looking version-2 input frames from its own socket at a fixed rate; the server's
compute time, overruns and frame counts, and the rig's outcome, side by side with the flood off
and on, for each way the server can drop the foreign datagrams.

    python tools/hil_flood.py --seconds 10 --out docs/benchmarks/hil-flood.md

A benchmark, not a test: one session per case on a shared machine (the flooder takes a share of
the two cores too, as a flooding host on the rig's network would not).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import platform
import socket
import struct
import subprocess
import sys
import time
import zlib
from datetime import date
from pathlib import Path

SCENARIO = "en50318-2002-moving"
RATE_HZ = 1000.0

INPUT = struct.Struct("<IHHIIQQQdddI")


def frame(sequence: int) -> bytes:
    body = INPUT.pack(0x4E495443, 2, 0, sequence, 0, 0xF00D, 0xBAD, 0, 150.0, 0.0, 0.0, 0)
    return body + struct.pack("<I", zlib.crc32(body))


def flood(address, rate, seconds, sent):
    """Sends `rate` datagrams a second for `seconds` in 1 ms bursts; counts them in `sent`."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setblocking(False)
    datagram = frame(1)
    per_burst = max(1, int(rate / 1000))
    start = time.perf_counter()
    count = 0
    while (now := time.perf_counter()) - start < seconds:
        due = int((now - start) * rate)
        while count < due:
            for _ in range(min(per_burst, due - count)):
                try:
                    sock.sendto(datagram, address)
                except (BlockingIOError, ConnectionRefusedError):
                    pass  # a full buffer, or the ICMP of a connected server's refusal: sent anyway
                count += 1
        time.sleep(0.0005)
    sent.value = count


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def session(flood_rate: float, seconds: float, drop: str) -> dict:
    rig_address = f"127.0.0.1:{free_port()}"
    server = subprocess.Popen(
        ["catenary-rt", "serve", SCENARIO, "--bind", "127.0.0.1:0", "--rate", str(RATE_HZ), "--duration",
         str(seconds + 8), "--peer", rig_address, "--foreign", drop, "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    line = server.stderr.readline()
    host, port = line.split(" on ")[1].split(" at ")[0].rsplit(":", 1)
    address = (host, int(port))
    sent = multiprocessing.Value("q", 0)
    flooder = None
    if flood_rate:
        flooder = multiprocessing.Process(target=flood, args=(address, flood_rate, seconds + 2, sent))
        flooder.start()
        time.sleep(1.0)  # the flood runs before the rig's first frame and past its last
    rig = subprocess.run(
        ["catenary-rt", "rig", "--connect", f"{host}:{port}", "--bind", rig_address, "--rate", str(RATE_HZ),
         "--duration", str(seconds), "--settle", "2", "--json"],
        capture_output=True, text=True, timeout=seconds + 60,
    )
    if flooder:
        flooder.join()
    server.send_signal(2)
    out, err = server.communicate(timeout=60)
    stats, rig_stats = json.loads(out), json.loads(rig.stdout)
    return {"flood": flood_rate, "drop": drop, "sent": sent.value, "server": stats, "rig": rig_stats,
            "rig_exit": rig.returncode}


def table(rows: list[dict], seconds: float) -> str:
    lines = [
        f"Measured on {date.today().isoformat()} on {cpu_name()}, {os.cpu_count()} cores, Linux {platform.release()} "
        f"({SCENARIO}, {RATE_HZ:g} Hz, {seconds:g} s of rig record per case, `--peer` given; one session each).",
        "",
        "| foreign datagrams | drop | sent | foreign counted | compute p50 / p99 / p99.9 (us) | overruns / periods | rig sigma (N) | rig exit |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s, c = r["server"], r["server"]["compute"]
        sigma = r["rig"].get("contact_statistics", {}).get("standard_deviation_N", float("nan"))
        lines.append(
            f"| {r['flood']:,.0f}/s | {r['drop']} | {r['sent']:,} | {s['frames']['foreign']:,} | "
            f"{c['p50_us']:.0f} / {c['p99_us']:.0f} / {c['p999_us']:.0f} | {s['overruns']} / {s['periods']} | "
            f"{sigma:.2f} | {r['rig_exit']} |"
        )
    return "\n".join(lines) + "\n"


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--flood", type=float, default=100_000.0, help="foreign datagrams per second")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    rows = []
    for drop in ("read", "kernel"):
        for rate in (0.0, args.flood):
            row = session(rate, args.seconds, drop)
            rows.append(row)
            print(table([row], args.seconds).splitlines()[-1], file=sys.stderr, flush=True)
    text = table(rows, args.seconds)
    if args.out:
        args.out.write_text(
            "# HiL server under a flood of foreign datagrams\n\n"
            "Generated by `python tools/hil_flood.py --seconds "
            f"{args.seconds:g} --out {args.out}` (`make bench-flood`). `drop read`: every datagram is read and "
            "its source compared (the server's own count of foreign frames); `drop kernel`: once the session has "
            "its peer the server's socket is connected to it, and the kernel refuses other sources before the "
            "loop sees them (docs/hil-protocol.md, \"Flooding\").\n\n" + text
        )
    print(text)


if __name__ == "__main__":
    main()
