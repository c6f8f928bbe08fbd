"""Fault diagnosis of measured or simulated vibration: evidence for each fault family at the
kinematic frequencies of a bearing whose rings may both turn, and a verdict with its reasons."""
