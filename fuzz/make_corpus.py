#!/usr/bin/python3
"""Writes the seed corpora of fuzz/corpus/<target>/ from tests/fixtures and ../shared/data,
trimmed to a few KB per file. Run from the repository root: /usr/bin/python3 fuzz/make_corpus.py
(the committed corpus was made with it; rerun only to change the seeds)."""
import os
import shutil
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("LIDARCLUST_SHARED_DATA_DIR", os.path.join(ROOT, "..", "shared", "data"))
if not os.path.isdir(SHARED):
    sys.exit(f"{SHARED}: no shared data (set LIDARCLUST_SHARED_DATA_DIR)")
FIX = os.path.join(ROOT, "tests", "fixtures")
OUT = os.path.join(ROOT, "fuzz", "corpus")


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def read(*parts):
    with open(os.path.join(*parts), "rb") as f:
        return f.read()


def head_lines(data, n):
    return b"".join(data.splitlines(keepends=True)[:n])


# config/preset_*.json are `lidarclust config [--preset study]` output after a 0 byte: kept.
KEEP = os.path.join(OUT, "config")
kept = {n: read(KEEP, n) for n in os.listdir(KEEP) if n.startswith("preset_")} \
    if os.path.isdir(KEEP) else {}
shutil.rmtree(OUT, ignore_errors=True)
for n, data in kept.items():
    put("config", n, data)

# KITTI .bin: the first points of real scans; one with a NaN point; an empty file.
scan = read(SHARED, "kitti_object", "velodyne", "000000.bin")
put("kitti_bin", "kitti_object_000000_64pts.bin", scan[: 64 * 16])
put("kitti_bin", "semantickitti_00_000000_16pts.bin",
    read(SHARED, "semantickitti", "00", "velodyne", "000000.bin")[: 16 * 16])
put("kitti_bin", "nan_point.bin", struct.pack("<4f", float("nan"), 1, 2, 3) + scan[:32])
put("kitti_bin", "empty.bin", b"")

# SemanticKITTI .label: uint32 point count, then the labels (real ones, trimmed).
labels = read(SHARED, "semantickitti", "00", "labels", "000000.label")
for n in (1, 64, 300):
    put("semantic_kitti", f"labels_{n}.bin", struct.pack("<I", n) + labels[: 4 * n])
put("semantic_kitti", "count_mismatch.bin", struct.pack("<I", 10) + labels[:36])

# PCD: every fixture (ascii, binary, binary_compressed, organised, CRLF).
for name in sorted(os.listdir(os.path.join(FIX, "io"))):
    if name.endswith(".pcd"):
        put("pcd", name, read(FIX, "io", name))
# PLY: ascii and binary fixtures with faces, the big-endian one (refused).
for name in sorted(os.listdir(os.path.join(FIX, "io"))):
    if name.endswith(".ply"):
        put("ply", name, read(FIX, "io", name))


def xyz_points(n):
    return [struct.unpack_from("<4f", scan, 16 * i) for i in range(n)]


pts = xyz_points(20)
put("ply", "vertex_xyzi_ascii.ply",
    "ply\nformat ascii 1.0\nelement vertex 20\nproperty float x\nproperty float y\n"
    "property float z\nproperty float intensity\nend_header\n" +
    "".join(f"{x!r} {y!r} {z!r} {i!r}\n" for x, y, z, i in pts))
put("ply", "vertex_xyz_rgb_label_binary.ply",
    b"ply\nformat binary_little_endian 1.0\nelement vertex 20\nproperty float x\n"
    b"property float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
    b"property uchar blue\nproperty int label\nproperty list uchar int extra\nend_header\n" +
    b"".join(struct.pack("<3f3Bi", x, y, z, 1, 2, 3, k) + struct.pack("<Bii", 2, 7, 8)
             for k, (x, y, z, _) in enumerate(pts)))

# KITTI calibrations.
for f in ("000000.txt", "000001.txt"):
    put("kitti_object_calib", f, read(SHARED, "kitti_object", "calib", f))
put("kitti_object_calib", "argoverse_000000.txt",
    read(SHARED, "other", "argoverse_kitti_format", "calib", "000000.txt"))
raw = os.path.join(FIX, "calib", "kitti_raw_2011_09_26")
put("kitti_raw_calib", "calib_cam_to_cam.txt", read(raw, "calib_cam_to_cam.txt"))
put("kitti_raw_calib", "calib_velo_to_cam.txt", read(raw, "calib_velo_to_cam.txt"))
put("odometry_calib", "semantickitti_00_calib.txt", read(SHARED, "semantickitti", "00", "calib.txt"))

# label_2 files (KITTI, the Argoverse conversion), one with a score column.
for f in ("000000.txt", "000001.txt", "000008.txt"):
    put("kitti_label", f, read(SHARED, "kitti_object", "label_2", f))
put("kitti_label", "argoverse_000000.txt",
    head_lines(read(SHARED, "other", "argoverse_kitti_format", "label_2", "000000.txt"), 10))
put("kitti_label", "with_score.txt",
    "Car 0.00 0 -1.57 599.41 156.40 629.75 189.25 2.85 2.63 12.34 0.47 1.49 69.44 -1.56 0.93\n"
    "DontCare -1 -1 -10 0 0 10 10 -1 -1 -1 -1000 -1000 -1000 -10\n")

# Camera YAML: minimal, full (distortion, T_cam_lidar, rms), rectified with a projection.
minimal = "image_size: [640, 480]\ncamera_matrix: [[500, 0, 320], [0, 510, 240], [0, 0, 1]]\n"
put("camera_yaml", "minimal.yaml", minimal)
put("camera_yaml", "full.yaml",
    "# lidarclust camera model\nimage_size: [1242, 375]\n"
    "camera_matrix: [[721.5377, 0, 609.5593], [0, 721.5377, 172.854], [0, 0, 1]]\n"
    "distortion: [-0.3691481, 0.1968681, 0.001353473, 0.0005677587, -0.06770705]\n"
    "T_cam_lidar: [[0, -1, 0, 0.1], [0, 0, -1, -0.2], [1, 0, 0, -0.3], [0, 0, 0, 1]]\n"
    "reprojection_rms_px: 0.25\n")
put("camera_yaml", "rectified.yaml",
    minimal + "distortion: [0, 0, 0, 0]\n"
    "projection_matrix: [[500, 0, 320, 10], [0, 510, 240, 0], [0, 0, 1, 0]]\n")

# Timestamps: KITTI raw, KITTI-360, seconds (odometry times.txt), trimmed to 8 lines.
put("timestamps", "kitti_raw.txt", head_lines(read(
    SHARED, "other", "kitti_raw_2011_09_26_velodyne_ts", "velodyne_points", "timestamps.txt"), 8))
put("timestamps", "kitti360.txt", head_lines(read(
    SHARED, "other", "kitti360_timestamps", "velodyne_points", "timestamps.txt"), 8))
put("timestamps", "seconds.txt", head_lines(read(SHARED, "semantickitti", "00", "times.txt"), 8))

# Detections: first byte even = JSON, odd = CSV.
put("detections", "object.json", b"\x00" + b'{"detections": [{"box": [10, 20, 30, 40.5], '
    b'"class": "car", "score": 0.75, "class_id": 2}, {"box": [0, 0, 5, 5], "class": "person"}]}')
put("detections", "array.json", b"\x00" + b'[{"box": [1, 2, 3, 4], "class": "bus"}]')
put("detections", "columns.csv", b"\x01# made by hand\nclass, score, left, top, right, bottom, "
    b"class_id\ncar, 0.5, 1, 2, 3, 4, 2\n\nperson,0.25,10,20,30,40,0\r\n")
put("detections", "minimal.csv", b"\x01left,top,right,bottom,class\n0,0,1,1,car\n")

# Pipeline configs: first byte even = JSON, odd = YAML.
put("config", "euclidean.yaml", b"\x01cluster: euclidean\neuclidean:\n  tolerance_m: 0.35\n"
    b"  min_points: 5\nvoxel_enabled: true\nroi:\n  box_min_m: [-40, -20, -3]\n")
put("config", "kmeans.json", b"\x00" + b'{"cluster": "kmeans", "kmeans": {"num_clusters": 8, '
    b'"seed": 3}, "ground": "plane", "roi": {"min_z_m": null}}')
put("config", "dbscan.yaml", b"\x01cluster: dbscan\ndbscan:\n  eps_m: 0.5\n  min_points: 4\n"
    b"ground: regionwise\n")
# The inputs of the findings (tests/fixtures/fuzz), so that every smoke run replays them.
FOUND = os.path.join(FIX, "fuzz")
put("timestamps", "finding_year_4022_overflow.txt",
    read(FOUND, "timestamps_year_4022_overflow.txt"))
put("kitti_bin", "finding_empty.bin", read(FOUND, "kitti_bin_empty.bin"))
put("ply", "finding_zero_vertices.ply", read(FOUND, "ply_zero_vertices.ply"))
put("camera_yaml", "finding_list_as_key.yaml", read(FOUND, "camera_yaml_list_as_key.yaml"))
put("config", "finding_yaml_alias_bomb.yaml", b"\x01" + read(FOUND, "config_yaml_alias_bomb.yaml"))
print("corpus written to", OUT, file=sys.stderr)
