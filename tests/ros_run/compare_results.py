"""Compares two lintel results files (JSON Lines) field by field: the same frames, the same
doors, doorways, handles and boxes, numbers equal to 1e-6. `t` and `source` are not compared
(a bag names its frames by topic and stamp), nor the keys given with --ignore (fields
lintel_msgs/Results does not carry: track, attributes, cloud). Exit 0 when equal, 1 with the
first difference.
    python3 compare_results.py A.jsonl B.jsonl [--min-detections N] [--ignore KEY,KEY]"""
import json
import sys


IGNORED = {"t", "source"}


def differ(a, b, path):
    if isinstance(a, dict) and isinstance(b, dict):
        keys = (set(a) | set(b)) - IGNORED
        for k in sorted(keys):
            if k not in a or k not in b:
                return f"{path}.{k}: only in {'first' if k in a else 'second'}"
            d = differ(a[k], b[k], f"{path}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            if path == "results":  # name the frames one side lacks
                frames = [{r.get("frame") for r in side} for side in (a, b)]
                return (f"{path}: {len(a)} vs {len(b)} frames; only in the first: "
                        f"{sorted(frames[0] - frames[1])}, only in the second: "
                        f"{sorted(frames[1] - frames[0])}")
            return f"{path}: {len(a)} vs {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            d = differ(x, y, f"{path}[{i}]")
            if d:
                return d
        return None
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return None if abs(a - b) <= 1e-6 else f"{path}: {a} vs {b}"
    return None if a == b else f"{path}: {a!r} vs {b!r}"


def main():
    args = sys.argv[1:]
    minimum = 0
    if "--ignore" in args:
        i = args.index("--ignore")
        IGNORED.update(args[i + 1].split(","))
        del args[i:i + 2]
    if "--min-detections" in args:
        i = args.index("--min-detections")
        minimum = int(args[i + 1])
        del args[i:i + 2]
    first, second = ([json.loads(line) for line in open(p)] for p in args)
    d = differ(first, second, "results")
    if d:
        print(f"{args[0]} and {args[1]} differ: {d}")
        return 1
    found = sum(len(r.get(k, [])) for r in first for k in ("doors", "doorways", "handles", "boxes"))
    if found < minimum:
        print(f"{args[0]}: {found} detections, fewer than {minimum}: the comparison proves little")
        return 1
    print(f"equal: {len(first)} frames, {found} detections")
    return 0


if __name__ == "__main__":
    sys.exit(main())
