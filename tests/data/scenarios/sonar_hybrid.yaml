# Hybrid mode: the sonar senses the virtual dock from the navigation estimate (nav/state), not
# from the simulator's truth; the test publishes both at different poses.
name: sonar_hybrid
mode: hybrid
seed: 18
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar: {source: virtual, rate_hz: 20}
