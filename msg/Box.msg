# An image box in the results schema (docs/formats.md "Results": boxes[]). Pixels.
string class_name              # "door" | "handle" (the JSON field `class`)
float64 x0                     # left
float64 y0                     # top
float64 x1                     # right
float64 y1                     # bottom
float64 score                  # detection confidence, higher is more confident
