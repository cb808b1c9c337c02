# expect: 10 rule
# expect-file: reactive_bad_rule.fll
name: reactive_bad_rule
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rules_dir: .
    behaviors:
      heading: {kind: keep_heading, rules: reactive_bad_rule.fll, heading_deg: 10}
