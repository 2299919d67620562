"""Figures for bench/ros_latency.sh (docs/benchmarks.md, "ROS 1 live node"). Needs Debian's
python3-rosbag (/usr/bin/python3); message classes come from the definitions stored in the bag.

    /usr/bin/python3 bench/ros_latency.py interval BAG TOPIC
        median interval (s) between TOPIC's messages in BAG (the simulated input)
    /usr/bin/python3 bench/ros_latency.py offline PROFILE.json
        frames/s and per-frame time of `lintel run --profile` (its .profile.json)
    /usr/bin/python3 bench/ros_latency.py live RECORDED.bag --input-topic TOPIC --played N
            --node-log NODE.txt [--offline OFFLINE.jsonl] [--name NAME] [--rate R]
        latency per frame from a `rosbag record` of the input topic and /lintel/results

Latency of a frame = the recorder's receive time of the Results for that input message minus
the recorder's receive time of the input message itself. Both are stamped by the same recorder
process (rosbag record stores its own receive time, wall clock here, as the message's bag
time), so the transport from the player to the recorder, which the node's copy also pays,
roughly cancels; what is left is the node's receive, pairing, queueing, graph, conversion and
publication, plus the Results' hop to the recorder (small: a few hundred bytes). A Results is
matched to its input by its `source` field ("<topic>@<sec>.<nsec>", the input's exact stamp);
its header.stamp is checked to be within 1 us of the input's (it goes through a double).
"""
import argparse
import json
import math
import re
import statistics
import sys

import rosbag


def stamp_text(stamp):
    return "%d.%09d" % (stamp.secs, stamp.nsecs)


def percentile(sorted_values, q):
    """Nearest-rank percentile of an ascending list."""
    rank = max(1, math.ceil(q / 100.0 * len(sorted_values)))
    return sorted_values[rank - 1]


def cmd_interval(args):
    with rosbag.Bag(args.bag) as bag:
        times = [t.to_sec() for _, _, t in bag.read_messages(topics=[args.topic], raw=True)]
    if len(times) < 2:
        sys.exit("%s: fewer than 2 messages on %s" % (args.bag, args.topic))
    print("%.6f" % statistics.median(b - a for a, b in zip(times, times[1:])))


def cmd_offline(args):
    with open(args.profile) as f:
        p = json.load(f)
    frames = p["frames"]
    wall = p["wall_s"]
    nodes_ms = sum(n["mean_ms"] for n in p["nodes"])
    print("frames %d wall_s %.3f frames_per_s %.2f wall_ms_per_frame %.1f sum_node_mean_ms %.1f"
          % (frames, wall, frames / wall, 1000.0 * wall / frames, nodes_ms))


def node_counts(log_path):
    """From the node's stderr: the stream's closing line ('N frames (F failed), U unpaired ...,
    D frames dropped while busy') and the run's ('... published P Results ...')."""
    text = open(log_path, errors="replace").read()
    m = None
    for m in re.finditer(r"lintel: (\d+) frames \((\d+) failed\), (\d+) unpaired[^\n]*", text):
        pass
    published = re.findall(r"published (\d+) Results", text)
    published = int(published[-1]) if published else None
    if m is None:
        return None, None, None, published, ""
    dropped = re.search(r"(\d+) frames dropped while busy", m.group(0))
    return (int(m.group(1)), int(dropped.group(1)) if dropped else 0, int(m.group(3)),
            published, m.group(0))


def cmd_live(args):
    inputs = {}  # source text -> (receive time, stamp)
    rate_factor = float(args.rate) if args.rate != "?" else None
    results = []  # (receive time, source, stamp, frame number, error)
    with rosbag.Bag(args.bag) as bag:
        for topic, msg, t in bag.read_messages(topics=[args.input_topic, args.results_topic]):
            if topic == args.input_topic:
                inputs[args.input_topic + "@" + stamp_text(msg.header.stamp)] = (
                    t.to_sec(), msg.header.stamp.to_sec())
            else:
                results.append((t.to_sec(), msg.source, msg.header.stamp.to_sec(), msg.frame,
                                msg.error))
    offline = {}
    if args.offline:
        with open(args.offline) as f:
            for line in f:
                r = json.loads(line)
                offline[r["source"]] = r["frame"]

    latencies_ms, unmatched, stamp_off, failed, renumbered = [], 0, 0, 0, []
    for received, source, stamp, frame, error in results:
        if source not in inputs:
            unmatched += 1
            continue
        in_received, in_stamp = inputs[source]
        if abs(stamp - in_stamp) > 1e-6:
            stamp_off += 1
        if error:
            failed += 1
        if offline and offline.get(source, frame) != frame:
            renumbered.append((source, frame, offline[source]))
        latencies_ms.append(1000.0 * (received - in_received))
    latencies_ms.sort()

    in_times = sorted(t for t, _ in inputs.values())
    rate = (len(in_times) - 1) / (in_times[-1] - in_times[0]) if len(in_times) > 1 else 0.0
    handed, dropped, unpaired, published, line = node_counts(args.node_log)
    print("%s: input %d msgs played, %d received by the recorder at %.1f Hz (rosbag play -r %s)"
          % (args.name, args.played, len(inputs), rate, args.rate))
    if rate_factor and len(inputs) > 1:
        # How late each input reached the recorder against the player's schedule (its
        # earliest message taken as on time): the spread of the input's own transport.
        stamp0 = min(s for _, s in inputs.values())
        offsets = sorted(t - (s - stamp0) / rate_factor for t, s in inputs.values())
        late = [1000.0 * (o - offsets[0]) for o in offsets]
        print("  input at the recorder, late against the player's schedule: median %.1f ms, "
              "max %.1f ms" % (statistics.median(late), late[-1]))
    print("  node's closing line: %s" % (line or "(none found in %s)" % args.node_log))
    print("  node says it published %s Results; recorded %d (%d failed frames, %d without a "
          "recorded input, %d with a header stamp > 1 us off the input's)"
          % ("?" if published is None else published, len(results), failed, unmatched,
             stamp_off))
    if latencies_ms:
        print("  latency ms: median %.1f  p95 %.1f  max %.1f  min %.1f  (n = %d)"
              % (statistics.median(latencies_ms), percentile(latencies_ms, 95),
                 latencies_ms[-1], latencies_ms[0], len(latencies_ms)))
    if offline:
        print("  frame numbers differing from `lintel run` on the bag: %d of %d"
              % (len(renumbered), len(latencies_ms)))
        for source, live, off in renumbered[:3]:
            print("    %s: live frame %d, offline frame %d" % (source, live, off))
    show = lambda v: "?" if v is None else str(v)
    figures = ("%.1f | %.1f | %.1f" % (statistics.median(latencies_ms),
                                       percentile(latencies_ms, 95), latencies_ms[-1])
               if latencies_ms else "- | - | -")
    print("ROW | %s | %s | %.1f | %s | %s | %s | %s | %d / %d | %s |"
          % (args.name, args.rate, rate, show(handed), show(dropped), show(unpaired),
             show(published),
             len(results), args.played, figures))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("interval")
    p.add_argument("bag")
    p.add_argument("topic")
    p.set_defaults(run=cmd_interval)
    p = sub.add_parser("offline")
    p.add_argument("profile")
    p.set_defaults(run=cmd_offline)
    p = sub.add_parser("live")
    p.add_argument("bag")
    p.add_argument("--input-topic", required=True)
    p.add_argument("--results-topic", default="/lintel/results")
    p.add_argument("--played", type=int, required=True, help="input messages rosbag play sent")
    p.add_argument("--node-log", required=True, help="the node's stderr (its closing line)")
    p.add_argument("--offline", help="lintel run's JSON Lines on the same bag: check frame numbers")
    p.add_argument("--name", default="live")
    p.add_argument("--rate", default="?", help="rosbag play -r, for the printout")
    p.set_defaults(run=cmd_live)
    args = parser.parse_args()
    args.run(args)


if __name__ == "__main__":
    main()
