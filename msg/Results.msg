# One frame of lintel results (docs/formats.md "Results", docs/ros.md "Results message"): the
# JSON Lines record as a ROS message. header.stamp is the frame's time (the input message's
# stamp); header.frame_id the tf frame the coordinates are in (the world frame name when
# frame_id is "world", else the base frame name).
std_msgs/Header header
int64 frame                    # frame number as the input names it
string source                  # input of the frame, e.g. "/points@12.300000000"
string frame_id                # "world" | "base", as in the JSON field `frame_id`
Door[] doors
Doorway[] doorways
Handle[] handles
Box[] boxes
string error                   # not empty: the frame failed (the failure message) and the
                               # arrays are empty, like the JSON failed-frame line
