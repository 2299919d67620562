"""ctest ros_publish.rviz_and_launch_files: ros/lintel.rviz and ros/lintel_replay.launch parse and
agree with the code (docs/ros.md "RViz"). No master, no RViz: roslaunch only resolves the launch
file (--nodes, --args), which also checks that it finds the lintel program through the build's
package folder.
  python3 check_rviz_launch.py SOURCE_DIR ROS_PACKAGE_PATH LINTEL_PROGRAM
"""
import os
import re
import subprocess
import sys
import tempfile

import yaml

source, package_path, lintel = sys.argv[1:4]
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


# RViz: the displays and topics docs/ros.md promises; the marker namespaces the code draws.
rviz = yaml.safe_load(open(os.path.join(source, "ros/lintel.rviz")))
manager = rviz["Visualization Manager"]
displays = {d["Class"]: d for d in manager["Displays"]}
check(manager["Global Options"]["Fixed Frame"] == "odom", "Fixed Frame is not odom")
for cls in ("rviz/MarkerArray", "rviz/PointCloud2", "rviz/Image", "rviz/TF"):
    check(cls in displays, f"no {cls} display")
check(displays["rviz/MarkerArray"]["Marker Topic"] == "/lintel/markers", "markers topic")
check(displays["rviz/PointCloud2"]["Topic"] == "/points", "cloud topic")
check(displays["rviz/Image"]["Image Topic"] == "/camera/color/image_raw", "image topic")
header = open(os.path.join(source, "ros/markers.hpp")).read()
drawn = set(re.findall(r'inline constexpr const char\* k\w+ = "(\w+)";', header))
check(len(drawn) >= 5, f"namespaces not found in ros/markers.hpp: {drawn}")
listed = set(displays["rviz/MarkerArray"]["Namespaces"])
check(listed == drawn, f"RViz namespaces {sorted(listed)} != drawn {sorted(drawn)}")

# roslaunch: the nodes, and each one's command line.
launch = os.path.join(source, "ros/lintel_replay.launch")
with tempfile.TemporaryDirectory() as home:
    env = dict(os.environ, ROS_HOME=home, ROS_LOG_DIR=home,
               ROS_PACKAGE_PATH=package_path + os.pathsep + os.environ.get("ROS_PACKAGE_PATH", ""))
    argv = [launch, "bag:=/data/run.bag", "pipeline:=/data/laser.yaml"]

    def roslaunch(*options):
        run = subprocess.run(["roslaunch", *options, *argv], env=env, capture_output=True,
                             text=True, timeout=60)
        check(run.returncode == 0, f"roslaunch {' '.join(options)}: {run.stderr.strip()}")
        return run.stdout

    nodes = roslaunch("--nodes").split()
    check(nodes == ["/play", "/lintel", "/rviz"], f"nodes {nodes}")
    play = roslaunch("--args", "/play")
    check("/usr/lib/rosbag/play --clock" in play and "/data/run.bag" in play, f"play: {play}")
    started = roslaunch("--args", "/lintel")
    check(os.path.join(package_path, "lintel", "lintel") + " ros /data/laser.yaml" in started,
          f"lintel: {started}")
    check(os.path.realpath(os.path.join(package_path, "lintel", "lintel"))
          == os.path.realpath(lintel), "the package's lintel link is not the lintel program")
    check(nodes == ["/play", "/lintel", "/rviz"], f"nodes {nodes}")
    argv.append("rviz:=false")
    check(roslaunch("--nodes").split() == ["/play", "/lintel"], "rviz:=false still starts RViz")

for failure in failures:
    print("FAIL:", failure)
if failures:
    sys.exit(1)
print("ok: lintel.rviz and lintel_replay.launch")
