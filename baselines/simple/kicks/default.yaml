# yaml-language-server: $schema=../../../schema/kicks.schema.json
profiles:
  walk_kick_front: {distance: 1.5,  time: 250ms}
  dribble:         {distance: 0.25, time: 500ms}
strategies:
  simple:
    kicks: [walk_kick_front]
    default_kick: dribble
