"""Team-level decisions: utilities, role allocation, ideal positions, radio, global model. Imports no MuJoCo."""
