# expect: include_cycle.yaml:2:10: error: include cycle
include: include_cycle.yaml
