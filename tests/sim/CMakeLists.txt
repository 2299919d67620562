# Simulator tests.
