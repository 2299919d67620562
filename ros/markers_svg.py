#!/usr/bin/python3
"""Draws the visualization_msgs/MarkerArray of one frame, read from a bag, as an SVG top view
(docs/ros.md "Markers"): x forward is up the page, y left is left. LINE_STRIP -> polyline,
ARROW -> line with a head, SPHERE -> disc, TEXT_VIEW_FACING -> text; colours from the markers.
Only Debian's python3-rosbag and python3-visualization-msgs are needed.
  ros/markers_svg.py BAG OUT.svg [--topic /lintel/markers] [--index 0]
"""
import argparse
import math

import rosbag

PX_PER_M = 120.0
MARGIN_PX = 40.0


def colour(marker):
    c = marker.color
    return "rgb({:.0f},{:.0f},{:.0f})".format(255 * c.r, 255 * c.g, 255 * c.b)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag")
    parser.add_argument("out")
    parser.add_argument("--topic", default="/lintel/markers")
    parser.add_argument("--index", type=int, default=0, help="which MarkerArray on the topic")
    args = parser.parse_args()
    with rosbag.Bag(args.bag) as bag:
        arrays = [m for _, m, _ in bag.read_messages(topics=[args.topic])]
    if len(arrays) <= args.index:
        raise SystemExit(f"{args.bag}: {len(arrays)} MarkerArray on {args.topic}")
    markers = [m for m in arrays[args.index].markers if m.action == 0]  # ADD; skip DELETEALL

    def points(marker):
        if marker.points:
            return [(p.x, p.y) for p in marker.points]
        return [(marker.pose.position.x, marker.pose.position.y)]

    xs = [x for m in markers for x, _ in points(m)] + [0.0]
    ys = [y for m in markers for _, y in points(m)] + [0.0]
    x_max, x_min = max(xs) + 0.5, min(xs) - 0.5
    y_max, y_min = max(ys) + 0.5, min(ys) - 0.5
    width = (y_max - y_min) * PX_PER_M + 2 * MARGIN_PX
    height = (x_max - x_min) * PX_PER_M + 2 * MARGIN_PX

    def to_px(x, y):
        return (MARGIN_PX + (y_max - y) * PX_PER_M, MARGIN_PX + (x_max - x) * PX_PER_M)

    frame_id = markers[0].header.frame_id if markers else ""
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
           f'font-family="sans-serif" font-size="13">',
           f'<rect width="100%" height="100%" fill="#303030"/>']
    # A 1 m grid and the frame's origin (base_link or the world frame).
    for gx in range(math.floor(x_min), math.ceil(x_max) + 1):
        a, b = to_px(gx, y_min), to_px(gx, y_max)
        out.append(f'<line x1="{a[0]:.1f}" y1="{a[1]:.1f}" x2="{b[0]:.1f}" y2="{b[1]:.1f}" '
                   'stroke="#4a4a4a"/>')
    for gy in range(math.floor(y_min), math.ceil(y_max) + 1):
        a, b = to_px(x_min, gy), to_px(x_max, gy)
        out.append(f'<line x1="{a[0]:.1f}" y1="{a[1]:.1f}" x2="{b[0]:.1f}" y2="{b[1]:.1f}" '
                   'stroke="#4a4a4a"/>')
    ox, oy = to_px(0, 0)
    fx, fy = to_px(0.5, 0)
    lx, ly = to_px(0, 0.5)
    out.append(f'<line x1="{ox:.1f}" y1="{oy:.1f}" x2="{fx:.1f}" y2="{fy:.1f}" stroke="#e04040" '
               'stroke-width="3"/>')
    out.append(f'<line x1="{ox:.1f}" y1="{oy:.1f}" x2="{lx:.1f}" y2="{ly:.1f}" stroke="#40c040" '
               'stroke-width="3"/>')
    out.append(f'<text x="{ox + 6:.1f}" y="{oy + 16:.1f}" fill="#cccccc">{frame_id}</text>')
    for m in markers:
        stroke = colour(m)
        if m.type == 4:  # LINE_STRIP
            pts = " ".join("{:.1f},{:.1f}".format(*to_px(x, y)) for x, y in points(m))
            w = max(2.0, m.scale.x * PX_PER_M)
            out.append(f'<polyline points="{pts}" fill="none" stroke="{stroke}" '
                       f'stroke-width="{w:.1f}" stroke-linejoin="round" stroke-linecap="round"/>')
        elif m.type == 0:  # ARROW from points[0] to points[1]
            (x0, y0), (x1, y1) = points(m)
            a, b = to_px(x0, y0), to_px(x1, y1)
            out.append(f'<line x1="{a[0]:.1f}" y1="{a[1]:.1f}" x2="{b[0]:.1f}" y2="{b[1]:.1f}" '
                       f'stroke="{stroke}" stroke-width="2"/>')
            angle = math.atan2(b[1] - a[1], b[0] - a[0])
            head = [(b[0] - 9 * math.cos(angle + s), b[1] - 9 * math.sin(angle + s))
                    for s in (0.45, -0.45)]
            out.append('<polygon points="{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}" fill="{}"/>'
                       .format(b[0], b[1], *head[0], *head[1], stroke))
        elif m.type == 2:  # SPHERE
            cx, cy = to_px(m.pose.position.x, m.pose.position.y)
            r = max(4.0, 0.5 * m.scale.x * PX_PER_M)
            out.append(f'<circle cx="{cx:.1f}" cy="{cy:.1f}" r="{r:.1f}" fill="{stroke}"/>')
        elif m.type == 9:  # TEXT_VIEW_FACING
            tx, ty = to_px(m.pose.position.x, m.pose.position.y)
            out.append(f'<text x="{tx + 8:.1f}" y="{ty - 8:.1f}" fill="{stroke}">{m.text}</text>')
    out.append("</svg>")
    with open(args.out, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")
    print(f"{args.out}: {len(markers)} markers in {frame_id}")


if __name__ == "__main__":
    main()
