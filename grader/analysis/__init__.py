"""Measurements from recordings (numpy only): waveforms, legs, avoidance, course, locomotion."""
