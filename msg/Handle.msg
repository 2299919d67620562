# A door handle in the results schema (docs/formats.md "Results": handles[], doors[].handle).
# Coordinates in the frame of the Results message that holds it (header.frame_id).
geometry_msgs/Point position   # m
geometry_msgs/Vector3 axis     # unit vector along the lever or the knob axis
float64 score                  # detection confidence, higher is more confident
string cue                     # "intensity" | "geometry" | "" (the detector does not say)
int32 points                   # points the handle was fitted to (0: not given)
bool has_orientation           # false: `orientation` is not measured (identity)
geometry_msgs/Quaternion orientation  # handle frame -> results frame; x along the lever
