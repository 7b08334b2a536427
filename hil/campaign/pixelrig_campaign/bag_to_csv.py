"""Run by Debian's python (it has rosbag): one topic of a bag as CSV, the simulated stamp
first. Only the fields the report plots: /cage/status (target, measured, error, health).
usage: bag_to_csv.py BAG TOPIC OUT.csv"""
import csv
import sys

import rosbag


def main(bag_path, topic, out_path):
    with rosbag.Bag(bag_path) as bag, open(out_path, "w", newline="") as f:
        w = csv.writer(f)
        first = None
        w.writerow(["time_s", "error_x_t", "error_y_t", "error_z_t", "target_x_t", "target_y_t", "target_z_t",
                    "health"])
        for _, m, _ in bag.read_messages(topics=[topic]):
            t = m.header.stamp.to_sec()
            first = t if first is None else first
            w.writerow([f"{t - first:.3f}"] + [repr(x) for x in m.error_t] + [repr(x) for x in m.target_field_t]
                       + [m.health])


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
