"""Calibration of the model to a rig: spin-law constants (:mod:`.spinlaw`) and open model parameters (:mod:`.parameters`)."""
