"""Learning curves as an SVG (no plotting library needed): dev mAP@0.5 and door AP per epoch of
one or more runs' history.csv.

  /usr/bin/python3 -m learn.plot docs/images/detector_learning_curve.svg \
      real=runs/real/history.csv synthetic=runs/synth/history.csv
"""

from __future__ import annotations

import csv
import sys

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]


def read(path):
    rows = []
    with open(path) as f:
        for row in csv.DictReader(f):
            if row.get("dev_map50"):
                rows.append((int(row["epoch"]), float(row["dev_map50"]), float(row["ap_door"]),
                             float(row["ap_handle"])))
    return rows


def svg(runs, width=640, height=360, margin=50):
    max_epoch = max(r[0] for _, rows in runs for r in rows)
    top = max(0.1, max(max(r[1], r[2]) for _, rows in runs for r in rows) * 1.1)
    x = lambda e: margin + (width - 2 * margin) * e / max_epoch
    y = lambda v: height - margin - (height - 2 * margin) * v / top
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<line x1="{margin}" y1="{height - margin}" x2="{width - margin}" '
           f'y2="{height - margin}" stroke="black"/>',
           f'<line x1="{margin}" y1="{margin}" x2="{margin}" y2="{height - margin}" stroke="black"/>',
           f'<text x="{width / 2}" y="{height - 12}" text-anchor="middle">epoch</text>',
           f'<text x="14" y="{height / 2}" transform="rotate(-90 14 {height / 2})" '
           f'text-anchor="middle">DoorDetect dev AP@0.5</text>']
    steps = 5
    for i in range(steps + 1):
        v = top * i / steps
        out.append(f'<text x="{margin - 6}" y="{y(v) + 4}" text-anchor="end">{v:.2f}</text>')
        out.append(f'<line x1="{margin}" y1="{y(v)}" x2="{width - margin}" y2="{y(v)}" '
                   f'stroke="#ddd"/>')
    for e in range(0, max_epoch + 1, max(1, max_epoch // 8)):
        out.append(f'<text x="{x(e)}" y="{height - margin + 16}" text-anchor="middle">{e}</text>')
    legend_y = margin
    for k, (name, rows) in enumerate(runs):
        colour = COLOURS[k % len(COLOURS)]
        for column, dash, label in ((1, "", "mAP (4 classes)"), (2, "6,4", "door AP")):
            points = " ".join(f"{x(r[0]):.1f},{y(r[column]):.1f}" for r in rows)
            out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="2" '
                       f'stroke-dasharray="{dash}" points="{points}"/>')
            out.append(f'<line x1="{width - margin - 190}" y1="{legend_y}" '
                       f'x2="{width - margin - 160}" y2="{legend_y}" stroke="{colour}" '
                       f'stroke-width="2" stroke-dasharray="{dash}"/>')
            out.append(f'<text x="{width - margin - 154}" y="{legend_y + 4}">{name}: {label}'
                       f'</text>')
            legend_y += 16
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    runs = []
    for spec in argv[1:]:
        name, _, path = spec.partition("=")
        runs.append((name, read(path)))
    with open(argv[0], "w") as f:
        f.write(svg(runs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
