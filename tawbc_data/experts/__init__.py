"""Expert policies (model-based pi_l and pi_s, blind baselines) in the student's action space."""
