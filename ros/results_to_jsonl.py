"""Writes the lintel_msgs/Results messages of a bag (`rosbag record /lintel/results`, or a bag
io.rosbag_sink wrote) as lintel results JSON Lines (docs/formats.md, "Results"), so a live run
can be scored by `lintel eval` or compared with an offline run. Needs Debian's python3-rosbag;
the message classes come from the definitions stored in the bag.
    /usr/bin/python3 ros/results_to_jsonl.py RECORDING.bag OUT.jsonl [--topic /lintel/results]"""
import argparse
import json
import sys

import rosbag


def xyz(p):
    return [p.x, p.y, p.z]


def handle(h):
    out = {"position": xyz(h.position), "axis": xyz(h.axis), "score": h.score}
    if h.cue:
        out["cue"] = h.cue
    if h.points:
        out["points"] = h.points
    if h.has_orientation:
        q = h.orientation
        out["orientation"] = [q.x, q.y, q.z, q.w]
    return out


def door(d):
    out = {"center": xyz(d.center), "normal": xyz(d.normal), "width": d.width,
           "height": d.height, "corners": [xyz(c) for c in d.corners], "state": d.state,
           "angle_deg": d.angle_deg, "score": d.score,
           "handle": handle(d.handle) if d.has_handle else None}
    for name in ("width_seen", "height_seen"):
        value = getattr(d, name)
        if value >= 0:
            out[name] = bool(value)
    return out


def line(msg):
    out = {"frame": msg.frame, "t": msg.header.stamp.to_sec(), "source": msg.source,
           "frame_id": msg.frame_id}
    if msg.error:
        out["error"] = msg.error
        return out
    out["doors"] = [door(d) for d in msg.doors]
    out["doorways"] = [{"center": xyz(w.center), "normal": xyz(w.normal), "width": w.width,
                        "score": w.score} for w in msg.doorways]
    out["handles"] = [handle(h) for h in msg.handles]
    out["boxes"] = [{"class": b.class_name, "xyxy": [b.x0, b.y0, b.x1, b.y1], "score": b.score}
                    for b in msg.boxes]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag")
    parser.add_argument("out")
    parser.add_argument("--topic", default="/lintel/results")
    args = parser.parse_args()
    lines = []
    with rosbag.Bag(args.bag) as bag:
        for _, msg, _ in bag.read_messages(topics=[args.topic]):
            lines.append(json.dumps(line(msg)))
    if not lines:
        print(f"{args.bag}: no messages on {args.topic}", file=sys.stderr)
        return 1
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{len(lines)} results written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
