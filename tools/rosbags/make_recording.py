#!/usr/bin/env python3
"""One recording of the simulated robot written four ways, by a tool independent of the
engine: the Python `rosbags` package (pinned in requirements.txt) writes a ROS 2 bag in
MCAP storage and one in SQLite3 storage; this script writes the same scans as a CARMEN log
and as the grade's scan CSV.

    tools/rosbags/run.sh            # venv under target/, then this script

Input: the first SCANS rows of tests/data/scans_lidar.csv (written by
`cargo run --release -p inloop-lab --example grade_data`). Output: tests/recording/.

The recording is what a ROS 2 robot would record: LaserScan fields are float32, so the
beam geometry and the ranges are rounded to float32 once, here, and every output carries
those values; a reading at the sensor's maximum (the simulator's "no return") is REP 117's
+inf in the bag and the CSV, and the maximum-range code in the CARMEN log, as a SICK
records it. Poses: /tf carries map -> odom (identity) and odom -> base_link (the logged
pose) at each scan's stamp, /tf_static base_link -> base_scan (identity), /amcl_pose
the same pose as a PoseWithCovarianceStamped and /pose as a PoseStamped. The CSV's theta is the yaw of the
quaternion the bag holds, atan2(2(wz + xy), 1 - 2(y^2 + z^2)), so all four hold one pose.
"""
import csv
import math
import struct
import sys
from pathlib import Path

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "tests/data/scans_lidar.csv"
MAP_PGM = ROOT / "tests/data/apartment.pgm"
OUT = ROOT / "tests/recording"
SCANS = 300
T0 = 100  # s, the first scan's stamp
STEP_NS = 100_000_000  # 10 Hz


def f32(v):
    return struct.unpack("<f", struct.pack("<f", v))[0]


def yaw_of(z, w):
    x = y = 0.0
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def read_rows():
    lines = [l for l in SOURCE.read_text().splitlines() if l and not l.startswith("#")]
    reader = csv.reader(lines)
    header = next(reader)
    col = {name: i for i, name in enumerate(header)}
    first_range = col["r0"]
    rows = []
    for r in list(reader)[:SCANS]:
        rows.append(
            {
                "x": float(r[col["x"]]),
                "y": float(r[col["y"]]),
                "theta": float(r[col["theta"]]),
                "angle_min": f32(float(r[col["angle_min"]])),
                "angle_increment": f32(float(r[col["angle_increment"]])),
                "range_min": f32(float(r[col["range_min"]])),
                "range_max": f32(float(r[col["range_max"]])),
                "ranges": [f32(float(v)) for v in r[first_range:]],
            }
        )
    return rows


def read_pgm(path):
    data = path.read_bytes()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end : end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    width, height = int(fields[1]), int(fields[2])
    pixels = data[pos : pos + width * height]
    return width, height, pixels


def stamp_of(k):
    ns = k * STEP_NS
    return T0 + ns // 1_000_000_000, ns % 1_000_000_000


def write_bag(path, storage, rows, ts):
    LaserScan = ts.types["sensor_msgs/msg/LaserScan"]
    TFMessage = ts.types["tf2_msgs/msg/TFMessage"]
    TransformStamped = ts.types["geometry_msgs/msg/TransformStamped"]
    Transform = ts.types["geometry_msgs/msg/Transform"]
    Vector3 = ts.types["geometry_msgs/msg/Vector3"]
    Quaternion = ts.types["geometry_msgs/msg/Quaternion"]
    Header = ts.types["std_msgs/msg/Header"]
    Time = ts.types["builtin_interfaces/msg/Time"]
    PoseWCS = ts.types["geometry_msgs/msg/PoseWithCovarianceStamped"]
    PoseWC = ts.types["geometry_msgs/msg/PoseWithCovariance"]
    Pose = ts.types["geometry_msgs/msg/Pose"]
    Point = ts.types["geometry_msgs/msg/Point"]
    Grid = ts.types["nav_msgs/msg/OccupancyGrid"]
    MapMeta = ts.types["nav_msgs/msg/MapMetaData"]

    def tf(parent, child, sec, nsec, x, y, qz, qw):
        return TransformStamped(
            header=Header(stamp=Time(sec=sec, nanosec=nsec), frame_id=parent),
            child_frame_id=child,
            transform=Transform(
                translation=Vector3(x=x, y=y, z=0.0),
                rotation=Quaternion(x=0.0, y=0.0, z=qz, w=qw),
            ),
        )

    with Writer(path, version=8, storage_plugin=storage) as w:
        c_static = w.add_connection("/tf_static", TFMessage.__msgtype__, typestore=ts)
        c_map = w.add_connection("/map", Grid.__msgtype__, typestore=ts)
        c_tf = w.add_connection("/tf", TFMessage.__msgtype__, typestore=ts)
        c_pose = w.add_connection("/amcl_pose", PoseWCS.__msgtype__, typestore=ts)
        c_scan = w.add_connection("/scan", LaserScan.__msgtype__, typestore=ts)
        PoseStamped = ts.types["geometry_msgs/msg/PoseStamped"]
        c_pose_stamped = w.add_connection("/pose", PoseStamped.__msgtype__, typestore=ts)
        t_ns = T0 * 1_000_000_000 - 1_000_000
        static = TFMessage(transforms=[tf("base_link", "base_scan", T0, 0, 0.0, 0.0, 0.0, 1.0)])
        w.write(c_static, t_ns, ts.serialize_cdr(static, TFMessage.__msgtype__))
        width, height, pixels = read_pgm(MAP_PGM)
        cells = np.empty(width * height, dtype=np.int8)
        for row in range(height):
            src = pixels[(height - 1 - row) * width : (height - row) * width]
            for col, p in enumerate(src):
                # map_server trinary: dark is occupied, light free, 205 unknown.
                cells[row * width + col] = -1 if p == 205 else (100 if p < 128 else 0)
        grid = Grid(
            header=Header(stamp=Time(sec=T0, nanosec=0), frame_id="map"),
            info=MapMeta(
                map_load_time=Time(sec=T0, nanosec=0),
                resolution=0.05,
                width=width,
                height=height,
                origin=Pose(position=Point(x=0.0, y=0.0, z=0.0), orientation=Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)),
            ),
            data=cells,
        )
        w.write(c_map, t_ns, ts.serialize_cdr(grid, Grid.__msgtype__))
        for k, r in enumerate(rows):
            sec, nsec = stamp_of(k)
            t_ns = sec * 1_000_000_000 + nsec
            qz, qw = math.sin(0.5 * r["theta"]), math.cos(0.5 * r["theta"])
            msg = TFMessage(
                transforms=[
                    tf("map", "odom", sec, nsec, 0.0, 0.0, 0.0, 1.0),
                    tf("odom", "base_link", sec, nsec, r["x"], r["y"], qz, qw),
                ]
            )
            w.write(c_tf, t_ns, ts.serialize_cdr(msg, TFMessage.__msgtype__))
            cov = np.zeros(36, dtype=np.float64)
            pose = PoseWCS(
                header=Header(stamp=Time(sec=sec, nanosec=nsec), frame_id="map"),
                pose=PoseWC(
                    pose=Pose(position=Point(x=r["x"], y=r["y"], z=0.0), orientation=Quaternion(x=0.0, y=0.0, z=qz, w=qw)),
                    covariance=cov,
                ),
            )
            w.write(c_pose, t_ns, ts.serialize_cdr(pose, PoseWCS.__msgtype__))
            stamped = PoseStamped(header=pose.header, pose=pose.pose.pose)
            w.write(c_pose_stamped, t_ns, ts.serialize_cdr(stamped, PoseStamped.__msgtype__))
            n = len(r["ranges"])
            ranges = np.array([math.inf if v >= r["range_max"] else v for v in r["ranges"]], dtype=np.float32)
            scan = LaserScan(
                header=Header(stamp=Time(sec=sec, nanosec=nsec), frame_id="base_scan"),
                angle_min=r["angle_min"],
                angle_max=f32(r["angle_min"] + (n - 1) * r["angle_increment"]),
                angle_increment=r["angle_increment"],
                time_increment=0.0,
                scan_time=0.1,
                range_min=r["range_min"],
                range_max=r["range_max"],
                ranges=ranges,
                intensities=np.zeros(0, dtype=np.float32),
            )
            # Received 5 ms after its stamp, as a driver's scan is.
            w.write(c_scan, t_ns + 5_000_000, ts.serialize_cdr(scan, LaserScan.__msgtype__))


def num(v):
    return "inf" if v == math.inf else repr(v)


def main():
    rows = read_rows()
    ts = get_typestore(Stores.ROS2_HUMBLE)
    OUT.mkdir(parents=True, exist_ok=True)
    for name, storage in [("rec_mcap", StoragePlugin.MCAP), ("rec_sqlite3", StoragePlugin.SQLITE3)]:
        path = OUT / name
        if path.exists():
            for f in path.iterdir():
                f.unlink()
            path.rmdir()
        write_bag(path, storage, rows, ts)
    with open(OUT / "scans.csv", "w") as f:
        f.write("x,y,theta,angle_min,angle_increment,range_min,range_max,ranges\n")
        for r in rows:
            theta = yaw_of(math.sin(0.5 * r["theta"]), math.cos(0.5 * r["theta"]))
            ranges = [math.inf if v >= r["range_max"] else v for v in r["ranges"]]
            cells = [r["x"], r["y"], theta, r["angle_min"], r["angle_increment"], r["range_min"], r["range_max"]] + ranges
            f.write(",".join(num(v) for v in cells) + "\n")
    with open(OUT / "rec.clf", "w") as f:
        f.write("# The simulated robot's recording as a corrected CARMEN log (ROBOTLASER1: the laser's pose).\n")
        f.write("PARAM robot_frontlaser_offset 0.0\n")
        for k, r in enumerate(rows):
            sec, nsec = stamp_of(k)
            t = sec + nsec * 1e-9
            theta = yaw_of(math.sin(0.5 * r["theta"]), math.cos(0.5 * r["theta"]))
            n = len(r["ranges"])
            fov = n * r["angle_increment"]
            head = ["ROBOTLASER1", "0", num(r["angle_min"]), num(fov), num(r["angle_increment"]), num(r["range_max"]), "0.01", "0", str(n)]
            pose = [num(r["x"]), num(r["y"]), num(theta)] * 2
            tail = ["0.0"] * 5 + [f"{t:.6f}", "sim", f"{t:.6f}"]
            f.write(" ".join(head + [num(v) for v in r["ranges"]] + ["0"] + pose + tail) + "\n")
            f.write(f"ODOM {num(r['x'])} {num(r['y'])} {num(theta)} 0 0 0 {t:.6f} sim {t:.6f}\n")
    print(f"wrote {OUT} ({len(rows)} scans)", file=sys.stderr)


if __name__ == "__main__":
    main()
