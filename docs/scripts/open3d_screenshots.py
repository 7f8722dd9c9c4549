"""Screenshots of lidarclust's exports opened in Open3D (the README's "files for other viewers").

Needs `scripts/install-deps.sh --references` (python3-open3d) and `apt-get install xvfb`. Run:
  xvfb-run -s "-screen 0 1280x720x24" /usr/bin/python3 docs/scripts/open3d_screenshots.py \
      lidarclust-out docs/images
Reads clusters.ply and clusters.pcd (colour per cluster) and clusters.json (oriented boxes)
and writes open3d_ply.png and open3d_pcd_boxes.png.
"""
import json
import sys

import numpy as np
import open3d as o3d


def shoot(geometries, path):
    vis = o3d.visualization.Visualizer()
    vis.create_window(width=1280, height=720, visible=False)
    for g in geometries:
        vis.add_geometry(g)
    opt = vis.get_render_option()
    opt.point_size = 1.5
    opt.background_color = np.array([0.08, 0.08, 0.1])
    ctr = vis.get_view_control()
    ctr.set_lookat([12.0, 0.0, 0.0])
    ctr.set_front([-0.6, 0.25, 0.75])
    ctr.set_up([0.0, 0.0, 1.0])
    ctr.set_zoom(0.28)
    vis.poll_events()
    vis.update_renderer()
    vis.capture_screen_image(path, do_render=True)
    vis.destroy_window()


def main(run_dir, out_dir):
    ply = o3d.io.read_point_cloud(f"{run_dir}/clusters.ply")
    pcd = o3d.io.read_point_cloud(f"{run_dir}/clusters.pcd")
    print(f"clusters.ply: {len(ply.points)} points, colours {ply.has_colors()}")
    print(f"clusters.pcd: {len(pcd.points)} points, colours {pcd.has_colors()}")
    shoot([ply], f"{out_dir}/open3d_ply.png")
    boxes = []
    for c in json.load(open(f"{run_dir}/clusters.json"))["clusters"]:
        if c["points"] < 50:
            continue
        obb = c["obb"]
        yaw = obb["yaw_rad"]
        R = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
        box = o3d.geometry.OrientedBoundingBox(obb["center_m"], R, obb["size_m"])
        box.color = (1.0, 1.0, 1.0)
        boxes.append(box)
    print(f"clusters.json: {len(boxes)} boxes of >= 50 points")
    shoot([pcd] + boxes, f"{out_dir}/open3d_pcd_boxes.png")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
