# A door leaf in the results schema (docs/formats.md "Results": doors[]).
# Coordinates in the frame of the Results message that holds it (header.frame_id).
int8 UNKNOWN = -1
int8 NO = 0
int8 YES = 1
geometry_msgs/Point center     # m, centre of the leaf
geometry_msgs/Vector3 normal   # unit normal of the leaf
float64 width                  # m
float64 height                 # m
geometry_msgs/Point[] corners  # 4 corners of the leaf, or empty when unknown
string state                   # "closed" | "ajar" | "open"
float64 angle_deg              # opening angle, degrees
float64 score                  # detection confidence, higher is more confident
bool has_handle                # false: no handle found; `handle` is all zeros
Handle handle
int8 width_seen                # YES / NO: both side edges in view; UNKNOWN: not said
int8 height_seen               # YES / NO: top and bottom in view; UNKNOWN: not said
string track_status            # fusion.door_tracker: init|updated|predicted|suspended|lost; "" none
