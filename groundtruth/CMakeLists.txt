# Evaluation library (lintel_groundtruth): filled in by the evaluation work.
