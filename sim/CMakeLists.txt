# Simulator library (lintel_sim): filled in by the simulator work.
