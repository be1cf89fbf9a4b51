"""Simulation core: the B2+Z1 model, terrain course, sensing, commands, arm IK and the env."""
