# fleet_dock's bravo (scenarios/fleet_dock.yaml): the pier's north face, then the rendezvous.
# From its start (-5, 40) to (50, 36) at the surface, clear of the rock at (15, 40) (its top 5 m
# deep), dive to 3 m, along the north face (x = 44) heading west with the wall 6 m to port (the
# mooring piles at x = 46.5 stay 3.5 m off) as far as (50, 14), before the wall turns; surface,
# then to its place at the rendezvous (52, 42), 6 m east of alpha's: it says so to alpha and
# waits for alpha's word, as alpha does. Its position goes to the surface station every 15 s,
# 7.5 s after alpha's (two reports at once would collide at the surface station).
mission: fleet_bravo
avoid_distance_m: 2.0
report: {to: surface, period_s: 15, offset_s: 7.5}   # between alpha's (TDMA)
tasks:
  approach: {kind: goto, x_m: 50, y_m: 36, depth_m: 0, speed_mps: 1.0, tolerance_m: 1.5, timeout_s: 100}
  dive: {kind: dive, depth_m: 3, timeout_s: 40}
  north_face:
    kind: circumnavigate
    side: port
    standoff_m: 6
    depth_m: 3
    speed_mps: 0.8
    x_m: 50
    y_m: 14
    tolerance_m: 2.5
    timeout_s: 100
  up: {kind: surface, timeout_s: 40}
  to_rendezvous: {kind: goto, x_m: 52, y_m: 42, depth_m: 0, speed_mps: 1.0, tolerance_m: 1.5, timeout_s: 80}
  arrived: {kind: send, to: alpha, text: "bravo at rendezvous"}
  wait_alpha:
    kind: wait_message
    from: alpha
    text: "at rendezvous"
    timeout_s: 20
    on: {timeout: arrived}
