# yaml-language-server: $schema=../schema/venues.schema.json
# A clean venue: the field, the hall floor and plain walls; nothing orange in sight.
description: Clean hall - nothing around the field
