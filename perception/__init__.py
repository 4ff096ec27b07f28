"""The colour-blob ball detector and the step from pixels to a ball estimate. Imports no MuJoCo."""
