# Evaluation tests.
