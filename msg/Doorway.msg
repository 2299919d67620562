# An open doorway in the results schema (docs/formats.md "Results": doorways[]).
# Coordinates in the frame of the Results message that holds it (header.frame_id).
geometry_msgs/Point center     # m, on the floor
geometry_msgs/Vector3 normal   # unit normal of the opening
float64 width                  # m, clear width
float64 score                  # detection confidence, higher is more confident
