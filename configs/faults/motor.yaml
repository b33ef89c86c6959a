# One rotor at 80 % of its commanded thrust from 8 s of sim time on (in the mission).
faults:
  motor:
    index: 1
    thrust_factor: 0.8
    at_s: 8
