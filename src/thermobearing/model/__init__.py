"""The physics: parameters, thermal fit clearance, Hertzian contact, kinematics, the compiled
dynamics of the paper's eqs 1-16, the simulation driver and the bearing catalogue."""
