#!/usr/bin/python3
"""Plays the plant's part of the stepped protocol for cage_node's node-level test.

Runs with Debian's /usr/bin/python3 (rospy); cantools and python-can come from the
project venv's site-packages, pixelrig_msgs from msgs/ (the test sets PYTHONPATH).

  plant_stepper.py OUT.json --steps N [--dt 0.05] [--channel vcan0] [--pause-at K --pause-s S]

For k = 0..N-1: publishes /plant/state(k) (stamp k dt, field_body_t a field turning at
1 deg/s), then waits for the cage's StepAck(k, participant 2) on the bus, recording the
Magnetometer frames that arrived before it. --pause-at: before step K, S seconds of wall
time with no step, as a plant waiting for fsw (the cage's keep-alive). The PlantState class is built from the .msg
text by genpy.dynamic, so nothing has to be generated for Python. Writes a JSON summary.
"""
import argparse
import json
import math
import sys
import time
from pathlib import Path

import can
import genpy.dynamic
import rospy

from pixelrig_msgs import codec

ROOT = Path(__file__).resolve().parents[2]
HEADER = "uint32 seq\ntime stamp\nstring frame_id\n"


def plant_state_class():
    text = (ROOT / "msgs" / "ros" / "msg" / "PlantState.msg").read_text()
    definition = text + "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n" + HEADER
    return genpy.dynamic.generate_dynamic("pixelrig_msgs/PlantState", definition)["pixelrig_msgs/PlantState"]


def target(t):
    a = math.radians(1.0) * t
    b = (20e-6, -10e-6, 35e-6)
    return [b[0] * math.cos(a) - b[1] * math.sin(a), b[0] * math.sin(a) + b[1] * math.cos(a), b[2]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--dt", type=float, default=0.05)
    ap.add_argument("--channel", default="vcan0")
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--pause-at", type=int, default=-1)
    ap.add_argument("--pause-s", type=float, default=0.0)
    args = ap.parse_args()
    bus = can.Bus(interface="socketcan", channel=args.channel)
    PlantState = plant_state_class()
    rospy.init_node("plant_stepper", anonymous=True, disable_signals=True)
    pub = rospy.Publisher("/plant/state", PlantState, queue_size=10, tcp_nodelay=True)
    deadline = time.monotonic() + 120
    while pub.get_num_connections() == 0:
        if time.monotonic() > deadline:
            print("no subscriber on /plant/state", file=sys.stderr)
            return 3
        time.sleep(0.1)
    print("ready", flush=True)
    steps = []
    for k in range(args.steps):
        if k == args.pause_at:
            time.sleep(args.pause_s)
        m = PlantState()
        m.header.stamp = rospy.Time.from_sec(k * args.dt)
        m.step = k
        m.mission = "cubedealps"
        m.q_ib_wxyz = [1.0, 0.0, 0.0, 0.0]
        m.field_body_t = target(k * args.dt)
        pub.publish(m)
        record = {"step": k, "target_t": m.field_body_t, "magnetometer_nt": [], "ack": None}
        end = time.monotonic() + args.timeout
        while record["ack"] is None:
            frame = bus.recv(max(0.0, end - time.monotonic()))
            if frame is None:
                break
            if frame.arbitration_id == 0x102:
                _, d = codec.decode(0x102, frame.data)
                record["magnetometer_nt"].append([d["field_x_nt"], d["field_y_nt"], d["field_z_nt"], d["counter"]])
            elif frame.arbitration_id == 0x011:
                _, d = codec.decode(0x011, frame.data)
                if int(d["participant"]) == 2:
                    record["ack"] = {"step": int(d["step"]), "overrun": int(d["overrun"]),
                                     "cycle_time_us": d["cycle_time_us"]}
        steps.append(record)
        if record["ack"] is None:
            break
    Path(args.out).write_text(json.dumps({"steps": steps}))
    bus.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
