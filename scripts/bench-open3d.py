#!/usr/bin/python3
"""Open3D 0.16 (python3-open3d) doing scripts/bench-process's job, for comparison: the
references of an ibr manifest (look_at or pinhole cameras) read with Open3D, turned into one point cloud
(RGBDImage -> PointCloud.create_from_rgbd_image), projected into the display camera with a
z-buffer (numpy: Open3D has no headless point renderer that runs on llvmpipe here) and
written as a PNG with Open3D. Depth comes from 16-bit PNGs in millimetres beside the EXRs
(Open3D does not read EXR), made once, untimed, by --prepare (oiiotool).

usage: bench-open3d.py --prepare SCENE
       bench-open3d.py SCENE CAMERA OUT.png
"""
import json
import math
import os
import subprocess
import sys

import numpy as np


def camera(cam, width, height):
    """(fx, fy, cx, cy, camera_from_world rotation, eye) of an ibr camera (look_at, pinhole
    with OpenCV or OpenGL axes, or the thesis' eyep and P); OpenCV axes: x right, y down, z forward."""
    if "look_at" in cam:
        la = cam["look_at"]
        eye, target, up = (np.array(la[k], float) for k in ("eye", "target", "up"))
        d = target - eye
        du = np.cross(d, up)
        du /= np.linalg.norm(du)
        dv = np.cross(d, du)
        dv /= np.linalg.norm(dv)
        f = width / (2 * math.tan(math.radians(la["fov_deg"]) / 2))
        return f, f, width / 2, height / 2, np.stack([du, dv, np.cross(du, dv)]), eye
    if "P" in cam:  # the thesis form: columns du, dv, vp of P (rows given), any scale
        du, dv, vp = np.array(cam["P"], float).T
        n = np.cross(du, dv)
        n /= np.linalg.norm(n)
        if n @ vp < 0:
            n = -n
        du, dv, vp = du / (n @ vp), dv / (n @ vp), vp / (n @ vp)
        fx, fy = 1 / np.linalg.norm(du), 1 / np.linalg.norm(dv)
        cx, cy = -(vp @ du) * fx * fx, -(vp @ dv) * fy * fy
        return fx, fy, cx, cy, np.stack([du * fx, dv * fy, n]), np.array(cam["eyep"], float)
    ph = cam["pinhole"]
    m = np.array(ph["world_from_camera"], float)
    rot = m[:3, :3]
    if ph.get("axes", "opencv") == "opengl":
        rot = rot @ np.diag([1.0, -1.0, -1.0])
    return ph["fx"], ph["fy"], ph.get("cx", width / 2), ph.get("cy", height / 2), rot.T, m[:3, 3]


def depth_mm_path(base, comp):
    return os.path.join(base, os.path.splitext(comp["depth"])[0] + "_mm.png")


def main():
    if sys.argv[1] == "--prepare":
        scene = json.load(open(sys.argv[2]))
        base = os.path.dirname(sys.argv[2])
        for comp in scene["components"]:
            src = os.path.join(base, comp["depth"])
            # millimetres in 16 bits: oiiotool maps [0, 1] to [0, 65535]
            subprocess.run(["oiiotool", src, "--ch", comp.get("depth_channel", "Z"),
                            "--mulc", str(1000 / 65535), "-d", "uint16", "-o",
                            depth_mm_path(base, comp)], check=True)
        return
    import open3d as o3d

    scene_path, camera_path, out = sys.argv[1:4]
    scene = json.load(open(scene_path))
    base = os.path.dirname(scene_path)
    display = json.load(open(camera_path))
    W, H = display["width"], display["height"]
    cloud = o3d.geometry.PointCloud()
    for comp in scene["components"]:
        color = o3d.io.read_image(os.path.join(base, comp["color"]))
        depth = o3d.io.read_image(depth_mm_path(base, comp))
        w, h = np.asarray(color).shape[1], np.asarray(color).shape[0]
        fx, fy, cx, cy, rot, eye = camera(comp["camera"], w, h)
        rgbd = o3d.geometry.RGBDImage.create_from_color_and_depth(
            color, depth, depth_scale=1000.0, depth_trunc=1e9, convert_rgb_to_intensity=False)
        # Open3D's pixel (u, v) is at u, v; ibr's centers are at i + 0.5
        intrinsic = o3d.camera.PinholeCameraIntrinsic(w, h, fx, fy, cx - 0.5, cy - 0.5)
        extrinsic = np.eye(4)
        extrinsic[:3, :3] = rot
        extrinsic[:3, 3] = -rot @ eye
        cloud += o3d.geometry.PointCloud.create_from_rgbd_image(rgbd, intrinsic, extrinsic)
    fx, fy, cx, cy, rot, eye = camera(display, W, H)
    p = (np.asarray(cloud.points) - eye) @ rot.T
    z = p[:, 2]
    ok = z > 1e-9
    x = np.floor(fx * p[ok, 0] / z[ok] + cx).astype(np.int64)
    y = np.floor(fy * p[ok, 1] / z[ok] + cy).astype(np.int64)
    zc, cols = z[ok], np.asarray(cloud.colors)[ok]
    inside = (x >= 0) & (x < W) & (y >= 0) & (y < H)
    idx, zc, cols = (y * W + x)[inside], zc[inside], cols[inside]
    order = np.argsort(-zc, kind="stable")  # far to near: the nearest is written last
    img = np.zeros((W * H, 3))
    img[idx[order]] = cols[order]
    img = (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8).reshape(H, W, 3)
    o3d.io.write_image(out, o3d.geometry.Image(img))


if __name__ == "__main__":
    main()
