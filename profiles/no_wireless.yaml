# yaml-language-server: $schema=../schema/profile.schema.json
# Built on eindhoven: the same hall with the router down (as against SPQR in 2013).
description: Eindhoven with no team communication
base: eindhoven
overrides:
  sim/default.yaml:
    wireless: {enabled: false}
