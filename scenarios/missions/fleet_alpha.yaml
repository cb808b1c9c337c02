# fleet_dock's alpha (scenarios/fleet_dock.yaml): the pier's south face, then the rendezvous.
# From its start (0, 0) to (35, 10) at the surface, dive to 3 m, along the south face (x = 39)
# with the wall 4 m to port as far as (35, 33), surface, then to its place at the rendezvous
# (46, 42): it says so to bravo and waits until bravo has said the same (the message may have
# come already: a wait_message task ends on any such packet since the mission began; if none
# comes within 20 s it says it again). Its position goes to the surface station every 15 s.
mission: fleet_alpha
avoid_distance_m: 2.0
report: {to: surface, period_s: 15}
tasks:
  approach: {kind: goto, x_m: 35, y_m: 10, depth_m: 0, speed_mps: 1.0, tolerance_m: 1.5, timeout_s: 90}
  dive: {kind: dive, depth_m: 3, timeout_s: 40}
  south_face:
    kind: circumnavigate
    side: port
    standoff_m: 4
    depth_m: 3
    speed_mps: 0.8
    x_m: 35
    y_m: 33
    tolerance_m: 1.5
    timeout_s: 90
  up: {kind: surface, timeout_s: 40}
  to_rendezvous: {kind: goto, x_m: 46, y_m: 42, depth_m: 0, speed_mps: 1.0, tolerance_m: 1.5, timeout_s: 60}
  arrived: {kind: send, to: bravo, text: "alpha at rendezvous"}
  wait_bravo:
    kind: wait_message
    from: bravo
    text: "at rendezvous"
    timeout_s: 20
    on: {timeout: arrived}
