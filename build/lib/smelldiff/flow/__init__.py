"""Air flow in rooms: built-in steady Navier-Stokes, OpenFOAM backend, uniform wind, FlowField."""
