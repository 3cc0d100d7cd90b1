"""Closing the loop: misfit of the calibrated model against every measurement, candidate
effects the model lacks, and their attribution (DESIGN section 6)."""
